#include "keyfit/reduce.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fit/tolerance_fit.h"
#include "key_budget.h"
#include "keyfit/metrics.h"
#include "keyfit/rotation.h"
#include "reduce_contacts.h"

namespace keyfit {
namespace {

// The keys, the target and what only the method knows (jitter, tolerance, its own figures).
Result<Reduction> run_method(const Clip& unwrapped, const ReduceSettings& settings) {
  Reduction reduction;
  reduction.channels.resize(unwrapped.channel_count());
  if (settings.method == Method::paper) {
    PaperOptions options = settings.paper;
    options.threads = settings.threads;
    options.progress = settings.progress;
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
  if (fit->quaternion) {
    reduction.quaternion.emplace();
    reduction.quaternion->keys = std::move(fit->quaternion->keys);
    for (std::size_t j = 0; j < reduction.target.skeleton.joints.size(); ++j) {
      const int joint = static_cast<int>(j);
      if (!reduction.quaternion->keys.joints[j].rotation.empty()) {
        reduction.quaternion->rotations.push_back(
            {joint, 0, fit->quaternion->rotation_tolerance[j]});
      }
      if (!reduction.quaternion->keys.joints[j].translation.empty()) {
        reduction.quaternion->translations.push_back(
            {joint, 0, fit->quaternion->translation_tolerance[j]});
      }
    }
  }
  for (std::size_t m = 0; m < fit->markers.size(); ++m) {
    const MarkerToleranceReport& report = fit->markers[m];
    MarkerFigures& figures = reduction.markers.emplace_back();
    figures.marker = static_cast<int>(m);
    figures.jitter = report.jitter;
    figures.tolerance = report.tolerance;
    figures.tolerance_origin = report.origin;
    figures.gaps = report.gaps;
    figures.bridged = report.bridged;
    figures.filled_frames = report.filled_frames;
  }
  for (std::size_t c = 0; c < fit->channels.size(); ++c) {
    reduction.channels[c].jitter = fit->channels[c].jitter;
    reduction.channels[c].tolerance = fit->channels[c].tolerance;
    reduction.channels[c].tolerance_origin = fit->channels[c].origin;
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

// The tracks' figures from their errors; `squares` gathers the kind's sum of squared errors.
void measure_tracks(const std::vector<JointKeys>& keys, const std::vector<ChannelError>& errors,
                    bool rotation, int frames, std::vector<TrackFigures>& tracks, KindFigures& kind,
                    double& squares) {
  for (TrackFigures& track : tracks) {
    const JointKeys& joint = keys[track.joint];
    track.keys = static_cast<int>(rotation ? joint.rotation.size() : joint.translation.size());
    track.rms = errors[track.joint].rms;
    track.max = errors[track.joint].max;
    track.max_frame = errors[track.joint].max_frame;
    ++kind.channels;
    kind.keys += track.keys;
    kind.samples += frames;
    kind.max = std::max(kind.max, track.max);
    squares += track.rms * track.rms * frames;
  }
  if (kind.samples > 0) kind.rms = std::sqrt(squares / static_cast<double>(kind.samples));
}

// The quaternion keys' figures: angles for rotations, components for translations, world
// positions for joints.
void measure_quaternions(const Clip& target, QuaternionReduction& reduction) {
  const QuaternionErrors errors = quaternion_errors(target, reduction.keys);
  const int frames = target.frame_count;
  double squares[2] = {0, 0};
  measure_tracks(reduction.keys.joints, errors.rotations, true, frames, reduction.rotations,
                 reduction.rotation, squares[0]);
  measure_tracks(reduction.keys.joints, errors.translations, false, frames, reduction.translations,
                 reduction.translation, squares[1]);
  for (const KindFigures* kind : {&reduction.rotation, &reduction.translation}) {
    reduction.total.channels += kind->channels;
    reduction.total.keys += kind->keys;
    reduction.total.samples += kind->samples;
  }
  reduction.joints = errors.joints;
  for (const JointError& joint : reduction.joints) {
    reduction.max_joint_error = std::max(reduction.max_joint_error, joint.max);
  }
}

// Each marker's 3D distance from its data at the frames it was seen; the marker kind, and the
// total with it.
void measure_markers(const Clip& fitted, Reduction& reduction) {
  const Clip& target = reduction.target;
  KindFigures& kind = reduction.marker;
  double squares = 0;
  for (MarkerFigures& figures : reduction.markers) {
    const int m = figures.marker;
    figures.keys = reduction.keyed.markers[m].key_count();
    const std::span<const std::uint8_t> seen = target.marker_valid(m);
    double sum = 0;
    for (int f = 0; f < target.frame_count; ++f) {
      if (!seen[f]) continue;
      double d2 = 0;
      for (int axis = 0; axis < 3; ++axis) {
        const double d = fitted.marker_channel(m, axis)[f] - target.marker_channel(m, axis)[f];
        d2 += d * d;
      }
      ++figures.seen;
      sum += d2;
      if (std::sqrt(d2) > figures.max) {
        figures.max = std::sqrt(d2);
        figures.max_frame = f;
      }
    }
    if (figures.seen > 0) figures.rms = std::sqrt(sum / figures.seen);
    ++kind.channels;
    kind.keys += figures.keys;
    kind.samples += figures.seen;
    kind.max = std::max(kind.max, figures.max);
    squares += sum;
  }
  if (kind.samples > 0) kind.rms = std::sqrt(squares / static_cast<double>(kind.samples));
  KindFigures& total = reduction.total;
  const double total_squares = total.rms * total.rms * static_cast<double>(total.samples) + squares;
  total.channels += kind.channels;
  total.keys += kind.keys;
  total.samples += kind.samples;
  total.max = std::max(total.max, kind.max);
  if (total.samples > 0) total.rms = std::sqrt(total_squares / static_cast<double>(total.samples));
}

// World-space position error of every joint over every frame.
void measure_joints(const Clip& fitted, Reduction& reduction) {
  reduction.joints = joint_errors(reduction.target, fitted);
  for (const JointError& joint : reduction.joints) {
    reduction.max_joint_error = std::max(reduction.max_joint_error, joint.max);
  }
}

// One reduction of a validated, unwrapped clip, measured; `contacts` found in it beforehand
// (once, whatever a key budget scales).
Result<Reduction> reduce_unwrapped(const Clip& unwrapped, const ReduceSettings& settings,
                                   const std::optional<ContactPlan>& contacts) {
  ReduceSettings fitting = settings;
  if (contacts && settings.contacts.keep) {
    fitting.contacts.spans = contacts->spans;
    fitting.contacts.tolerance = contacts->tolerance;
  }
  const auto start = std::chrono::steady_clock::now();
  Result<Reduction> reduction = run_method(unwrapped, fitting);
  if (!reduction) return reduction;
  reduction->seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reduction->settings = settings;
  reduction->settings.paper.threads = settings.threads;

  reduction->keyed.length_unit = unwrapped.length_unit;
  const Clip fitted = sample_reduction(*reduction);
  if (settings.forms.euler) {
    measure_channels(fitted, *reduction);
    measure_joints(fitted, *reduction);
  }
  measure_markers(fitted, *reduction);
  if (reduction->quaternion) {
    reduction->quaternion->keys.length_unit = unwrapped.length_unit;
    measure_quaternions(reduction->target, *reduction->quaternion);
  }
  if (contacts) {
    reduction->contacts = measure_contacts(reduction->target, fitted, *contacts, settings);
  }
  return reduction;
}

}  // namespace

Result<Reduction> reduce(const Clip& clip, const ReduceSettings& settings) {
  if (Status valid = settings.validate(); !valid) return valid.error();
  if (Status valid = validate_clip(clip); !valid) return valid.error();
  if (Status valid = check_joint_bounds(settings, clip); !valid) return valid.error();
  if (settings.method == Method::paper && clip.markers.count() > 0) {
    return Error{"the paper's method fits a skeleton's channels; markers need the default method"};
  }
  Clip unwrapped = clip;
  unwrap_rotations(unwrapped);
  // Contacts come from the data as given (unwrapping moves no joint): the fit's target is made
  // inside the method, and its filtering moves joints by far less than the thresholds.
  Result<std::optional<ContactPlan>> contacts = plan_contacts(unwrapped, settings.contacts);
  if (!contacts) return contacts.error();
  if (!settings.budget.active()) return reduce_unwrapped(unwrapped, settings, *contacts);
  return reduce_within_budget(settings, clip.frame_count, [&](const ReduceSettings& scaled) {
    return reduce_unwrapped(unwrapped, scaled, *contacts);
  });
}

Clip sample_reduction(const Reduction& reduction) {
  Clip curves = sample_keyed_clip(reduction.keyed);
  curves.c3d_source = reduction.target.c3d_source;
  return curves;
}

}  // namespace keyfit
