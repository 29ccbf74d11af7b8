#include "keyfit/reduce.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fit/tolerance_fit.h"
#include "keyfit/metrics.h"
#include "keyfit/rotation.h"

namespace keyfit {
namespace {

// The keys, the target and what only the method knows (jitter, tolerance, its own figures).
Result<Reduction> run_method(const Clip& unwrapped, const ReduceSettings& settings) {
  Reduction reduction;
  reduction.channels.resize(unwrapped.channel_count());
  if (settings.method == Method::paper) {
    PaperOptions options = settings.paper;
    options.threads = settings.threads;
    PaperClipFit fit = reduce_paper(unwrapped, options);
    reduction.keyed = std::move(fit.keyed);
    reduction.target = unwrapped;
    for (std::size_t c = 0; c < fit.channels.size(); ++c) {
      const PaperChannelFit& channel = fit.channels[c];
      reduction.channels[c].jitter = channel.jitter;
      reduction.channels[c].initial_keys = channel.initial_keys;
      reduction.channels[c].iterations = channel.iterations;
    }
    return reduction;
  }
  Result<ToleranceFit> fit = reduce_to_tolerance(unwrapped, settings);
  if (!fit) return fit.error();
  reduction.keyed = std::move(fit->keyed);
  reduction.target = std::move(fit->target);
  for (std::size_t c = 0; c < fit->channels.size(); ++c) {
    reduction.channels[c].jitter = fit->channels[c].jitter;
    reduction.channels[c].tolerance = fit->channels[c].tolerance;
    reduction.channels[c].despiked = fit->channels[c].despiked;
  }
  return reduction;
}

void add_to(KindFigures& kind, const ChannelFigures& channel, int frames) {
  ++kind.channels;
  kind.keys += channel.keys;
  kind.samples += frames;
  kind.max = std::max(kind.max, channel.max);
}

// Per channel and per kind, from the curves sampled at every frame.
void measure_channels(const Clip& fitted, Reduction& reduction) {
  const Clip& target = reduction.target;
  const ClipError error = clip_error(target, fitted);
  double squares = 0;  // over all channels; the kinds' come from clip_error
  for (int c = 0; c < target.channel_count(); ++c) {
    ChannelFigures& figures = reduction.channels[c];
    const ChannelRef ref = target.channel_ref(c);
    figures.joint = ref.joint;
    figures.type = ref.type;
    figures.kind = kind_of(ref.type);
    figures.keys = static_cast<int>(reduction.keyed.channels[c].keys.size());
    figures.rms = error.channels[c].rms;
    figures.max = error.channels[c].max;
    figures.max_frame = error.channels[c].max_frame;
    const bool rotation = figures.kind == ChannelKind::rotation;
    add_to(rotation ? reduction.rotation : reduction.translation, figures, target.frame_count);
    add_to(reduction.total, figures, target.frame_count);
    squares += figures.rms * figures.rms * target.frame_count;
    reduction.despiked += figures.despiked;
    reduction.initial_keys += figures.initial_keys;
    reduction.max_iterations = std::max(reduction.max_iterations, figures.iterations);
    reduction.mean_iterations += figures.iterations;
  }
  // The kinds' RMS as clip_error gives them (the same sums, so the same digits).
  reduction.translation.rms = error.translation.rms;
  reduction.rotation.rms = error.rotation.rms;
  if (reduction.total.samples > 0) {
    reduction.total.rms = std::sqrt(squares / static_cast<double>(reduction.total.samples));
  }
  if (!reduction.channels.empty()) {
    reduction.mean_iterations /= static_cast<double>(reduction.channels.size());
  }
}

// World-space position error of every joint over every frame.
void measure_joints(const Clip& fitted, Reduction& reduction) {
  reduction.joints = joint_errors(reduction.target, fitted);
  for (const JointError& joint : reduction.joints) {
    reduction.max_joint_error = std::max(reduction.max_joint_error, joint.max);
  }
}

}  // namespace

Result<Reduction> reduce(const Clip& clip, const ReduceSettings& settings) {
  if (Status valid = settings.validate(); !valid) return valid.error();
  if (Status valid = validate_clip(clip); !valid) return valid.error();
  Clip unwrapped = clip;
  unwrap_rotations(unwrapped);

  const auto start = std::chrono::steady_clock::now();
  Result<Reduction> reduction = run_method(unwrapped, settings);
  if (!reduction) return reduction;
  reduction->seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reduction->settings = settings;
  reduction->settings.paper.threads = settings.threads;

  const Clip fitted = sample_keyed_clip(reduction->keyed);
  measure_channels(fitted, *reduction);
  measure_joints(fitted, *reduction);
  return reduction;
}

}  // namespace keyfit
