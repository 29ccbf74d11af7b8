#include "fit/tolerance_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit/key_selection.h"
#include "fit/still_spans.h"
#include "keyfit/fit/filters.h"
#include "keyfit/fit/signal.h"
#include "keyfit/kinematics.h"
#include "parallel.h"

namespace keyfit {
namespace {

// Channel indices of each group that shares key times.
std::vector<std::vector<int>> key_groups(const Clip& clip, KeySharing sharing) {
  std::vector<std::vector<int>> groups;
  const int channels = clip.channel_count();
  switch (sharing) {
    case KeySharing::channel:
      for (int c = 0; c < channels; ++c) groups.push_back({c});
      break;
    case KeySharing::joint:
      for (const Joint& joint : clip.skeleton.joints) {
        if (joint.channels.empty()) continue;
        std::vector<int> group;
        for (std::size_t i = 0; i < joint.channels.size(); ++i) {
          group.push_back(joint.channel_offset + static_cast<int>(i));
        }
        groups.push_back(std::move(group));
      }
      break;
    case KeySharing::pose: {
      std::vector<int> group(channels);
      for (int c = 0; c < channels; ++c) group[c] = c;
      if (channels > 0) groups.push_back(std::move(group));
      break;
    }
  }
  return groups;
}

// The reach of each joint: the largest rest-pose distance to any joint below it. A rotation
// error of e radians at the joint moves those joints by up to e times the reach.
std::vector<double> joint_reach(const Skeleton& skeleton) {
  const int n = static_cast<int>(skeleton.joints.size());
  std::vector<Eigen::Vector3d> rest(n);
  for (int j = 0; j < n; ++j) {
    const auto& offset = skeleton.joints[j].offset;
    const Eigen::Vector3d local(offset[0], offset[1], offset[2]);
    rest[j] = skeleton.joints[j].parent < 0 ? local : rest[skeleton.joints[j].parent] + local;
  }
  std::vector<double> reach(n, 0.0);
  for (int d = 0; d < n; ++d) {
    for (int a = skeleton.joints[d].parent; a >= 0; a = skeleton.joints[a].parent) {
      reach[a] = std::max(reach[a], (rest[d] - rest[a]).norm());
    }
  }
  return reach;
}

// The largest number of rotating joints on a chain from the root to an end.
int longest_chain(const Skeleton& skeleton) {
  const int n = static_cast<int>(skeleton.joints.size());
  std::vector<int> depth(n, 0);
  int longest = 1;
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    const bool rotates =
        std::any_of(joint.channels.begin(), joint.channels.end(),
                    [](ChannelType t) { return kind_of(t) == ChannelKind::rotation; });
    depth[j] = (joint.parent >= 0 ? depth[joint.parent] : 0) + (rotates ? 1 : 0);
    longest = std::max(longest, depth[j]);
  }
  return longest;
}

// Per joint, the largest world-space distance over all frames between the two clips.
std::vector<double> joint_errors(const Clip& a, const Clip& b) {
  const int joints = static_cast<int>(a.skeleton.joints.size());
  std::vector<double> worst(joints, 0.0);
  std::vector<double> values_a;
  std::vector<double> values_b;
  std::vector<Eigen::Vector3d> world_a;
  std::vector<Eigen::Vector3d> world_b;
  for (int f = 0; f < a.frame_count; ++f) {
    gather_frame(a, f, values_a);
    gather_frame(b, f, values_b);
    joint_positions(a.skeleton, values_a, world_a);
    joint_positions(b.skeleton, values_b, world_b);
    for (int j = 0; j < joints; ++j)
      worst[j] = std::max(worst[j], (world_a[j] - world_b[j]).norm());
  }
  return worst;
}

}  // namespace

Result<ToleranceFit> reduce_to_tolerance(const Clip& clip, const ReduceSettings& options) {
  if (Status valid = options.validate(); !valid) return valid.error();
  ToleranceFit result;
  result.target = clip;
  Clip& target = result.target;
  const int channels = target.channel_count();
  const int frames = target.frame_count;
  result.channels.resize(channels);

  // The data the curves must stay close to.
  // The jitter is the input's (after despiking), so that an automatic tolerance with a
  // low-pass is the same as without: filtered data would show almost none.
  std::vector<double> input_jitter(channels);
  for (int c = 0; c < channels; ++c) {
    std::span<double> values = target.channel(c);
    if (options.prefilter.despike) result.channels[c].despiked = despike(values);
    input_jitter[c] = estimate_jitter(values);
    if (options.prefilter.lowpass_hz) {
      Result<std::vector<double>> filtered =
          butterworth_lowpass(values, *options.prefilter.lowpass_hz, 1.0 / target.frame_time,
                              options.prefilter.lowpass_order);
      if (!filtered) return filtered.error();
      std::copy(filtered->begin(), filtered->end(), values.begin());
    }
  }

  // Tolerances: the user's, or a multiple of each channel's jitter.
  std::vector<double> tolerance(channels);
  std::vector<unsigned char> noisy(channels, 0);  // automatic tolerance from the jitter
  // Gaussian noise of deviation s reaches about sqrt(2 ln N) s somewhere in N frames; a
  // tolerance below that would spend keys on the largest noise samples.
  const double automatic =
      options.automatic.jitter_factor.value_or(std::sqrt(2 * std::log(std::max(frames, 2))) + 0.5);
  const Kernel slope_kernel = derivative_kernel(gaussian_kernel(2.0));
  std::vector<std::vector<double>> slope_prior(channels);
  for (int c = 0; c < channels; ++c) {
    const auto values = target.channel(c);
    const double jitter = input_jitter[c];
    result.channels[c].jitter = jitter;
    const bool rotation = target.channel_kind(c) == ChannelKind::rotation;
    const std::optional<double>& given =
        rotation ? options.bounds.rotation : options.bounds.translation;
    const double floor =
        rotation ? options.automatic.rotation_floor : options.automatic.translation_floor;
    tolerance[c] = given ? *given : std::max(floor, automatic * jitter);
    noisy[c] = !given && automatic * jitter > floor;
    slope_prior[c] = filter(slope_kernel, values);
  }
  // A joint tolerance splits into channel tolerances by each joint's reach; they are
  // tightened below wherever the measured world-space error is still too large.
  const std::vector<double> reach = joint_reach(target.skeleton);
  const double chain = std::sqrt(static_cast<double>(longest_chain(target.skeleton)));
  if (options.bounds.joint) {
    const double budget = *options.bounds.joint / chain;
    for (int c = 0; c < channels; ++c) {
      const ChannelRef ref = target.channel_ref(c);
      double bound = budget;
      if (kind_of(ref.type) == ChannelKind::rotation) {
        // Three angles at one joint: their errors add up to at most sqrt(3) times one.
        const double radians = budget / std::max(reach[ref.joint], 1e-9) / std::sqrt(3.0);
        bound = radians * 180.0 / std::numbers::pi;
      }
      const bool given = kind_of(ref.type) == ChannelKind::rotation
                             ? options.bounds.rotation.has_value()
                             : options.bounds.translation.has_value();
      tolerance[c] = given ? std::min(tolerance[c], bound) : bound;
    }
  }

  const std::vector<std::vector<int>> groups = key_groups(target, options.keys);
  fit::SelectionOptions selection;
  selection.weighted = options.curve == CurveModel::weighted;
  // A hold is a still span of a quarter second or more.
  selection.min_hold_frames = std::max(8, static_cast<int>(std::lround(0.25 / target.frame_time)));
  // Corners are looked for over 67 ms either side (8 frames at 120 fps): wide enough to see a
  // corner rounded over a few frames, narrow enough that fast smooth motion is not one.
  selection.corner_window =
      std::max(4, static_cast<int>(std::lround(1.0 / 15 / target.frame_time)));
  // Residual means (hold tests) are taken over windows of 75 ms.
  selection.mean_window = std::max(5, static_cast<int>(std::lround(0.075 / target.frame_time)));
  // With an automatic tolerance the aim is the clean motion. Keys and holds are chosen as
  // model selection against the noise (a key stays where it explains more than 6 noise
  // variances per channel), then the curve follows a smoothed estimate of the motion to within
  // half of that estimate's standard error, and never closer than twice the tolerance floors:
  // finer detail of a clean capture is not worth keys. Measured on cmu_131 with 0.5 deg / 0.3
  // units of known noise (bench/filtering.cpp): bands of 0.35, 0.5 and 0.7 standard errors give
  // 0.074-0.076 units and 0.192-0.193 deg RMS against the clean clip, with 7.9%, 7.2% and 6.4%
  // keys; twice the floors keeps 15% of cmu_01_01's samples as keys (the floors kept 18% while
  // keys were still also inserted by Cp against the data).
  const bool automatic_rotation = !options.bounds.rotation && !options.bounds.joint;
  const bool automatic_translation = !options.bounds.translation && !options.bounds.joint;
  if (automatic_rotation && automatic_translation) {
    selection.key_penalty = 6.0;
    selection.estimate_band = 0.5;
  }
  auto targets_of = [&](const std::vector<int>& channels_of_group) {
    std::vector<fit::ChannelTarget> targets;
    for (int c : channels_of_group) {
      const double floor = target.channel_kind(c) == ChannelKind::rotation
                               ? options.automatic.rotation_floor
                               : options.automatic.translation_floor;
      targets.push_back({target.channel(c),
                         tolerance[c],
                         result.channels[c].jitter,
                         slope_prior[c],
                         noisy[c] != 0,
                         2 * floor,
                         {}});
    }
    return targets;
  };
  // With keys per channel and the automatic tolerance (where stillness is a question of
  // telling motion from noise), a channel holds still only where its whole joint looks still: a
  // joint at rest is still in every channel, while one channel's slow drift inside its jitter
  // can look still on its own. (Measured on cmu_131 with 0.5 deg / 0.3 units of noise added:
  // 0.23 -> 0.21 deg and 0.13 -> 0.09 units RMS against the clean clip; a still joint under
  // that noise stays exactly flat over 93% of its frames.)
  std::vector<std::vector<std::array<int, 2>>> joint_still(target.skeleton.joints.size());
  std::vector<int> joint_of(channels, -1);
  const bool joint_holds = options.keys == KeySharing::channel && selection.key_penalty > 0;
  if (joint_holds) {
    const std::vector<std::vector<int>> joints = key_groups(target, KeySharing::joint);
    std::vector<int> joint_index;
    for (std::size_t j = 0; j < target.skeleton.joints.size(); ++j) {
      if (!target.skeleton.joints[j].channels.empty()) joint_index.push_back(static_cast<int>(j));
    }
    parallel_for(static_cast<int>(joints.size()), options.threads, [&](int g) {
      joint_still[joint_index[g]] =
          fit::still_spans(targets_of(joints[g]), frames, selection.min_hold_frames,
                           selection.mean_window, /*loose=*/true);
    });
    for (std::size_t g = 0; g < joints.size(); ++g) {
      for (int c : joints[g]) joint_of[c] = joint_index[g];
    }
  }
  std::vector<fit::GroupFit> fits(groups.size());
  auto fit_groups = [&](const std::vector<int>& which) {
    parallel_for(static_cast<int>(which.size()), options.threads, [&](int i) {
      const std::vector<int>& group = groups[which[i]];
      const std::vector<std::array<int, 2>>* regions =
          joint_holds && noisy[group[0]] ? &joint_still[joint_of[group[0]]] : nullptr;
      fits[which[i]] = fit::fit_group(targets_of(group), frames, selection, regions);
    });
  };
  std::vector<int> all(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) all[g] = static_cast<int>(g);
  fit_groups(all);

  KeyedClip& keyed = result.keyed;
  keyed.skeleton = target.skeleton;
  keyed.frame_time = target.frame_time;
  keyed.frame_count = frames;
  keyed.channels.assign(channels, {});
  auto collect = [&] {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      for (std::size_t i = 0; i < groups[g].size(); ++i) {
        keyed.channels[groups[g][i]].keys = fit::to_keys(fits[g].layout, fits[g].values[i]);
      }
    }
  };
  collect();

  if (options.bounds.joint) {
    // Tighten the channels above every joint that is still too far off, and refit them.
    std::vector<int> group_of(channels);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      for (int c : groups[g]) group_of[c] = static_cast<int>(g);
    }
    for (int round = 0; round < 30; ++round) {
      const std::vector<double> errors = joint_errors(target, sample_keyed_clip(keyed));
      result.max_joint_error = *std::max_element(errors.begin(), errors.end());
      if (result.max_joint_error <= *options.bounds.joint) break;
      std::vector<unsigned char> refit(groups.size(), 0);
      for (std::size_t j = 0; j < errors.size(); ++j) {
        if (errors[j] <= *options.bounds.joint) continue;
        const double factor = std::clamp(0.9 * *options.bounds.joint / errors[j], 0.3, 0.9);
        for (int a = target.skeleton.joints[j].parent; a >= 0;
             a = target.skeleton.joints[a].parent) {
          const Joint& joint = target.skeleton.joints[a];
          for (std::size_t i = 0; i < joint.channels.size(); ++i) {
            const int c = joint.channel_offset + static_cast<int>(i);
            tolerance[c] *= factor;
            refit[group_of[c]] = 1;
          }
        }
      }
      std::vector<int> which;
      for (std::size_t g = 0; g < groups.size(); ++g) {
        if (refit[g]) which.push_back(static_cast<int>(g));
      }
      fit_groups(which);
      collect();
    }
  }

  // The achieved error, measured on the written keys with the curve evaluator.
  std::vector<double> curve(frames);
  for (int c = 0; c < channels; ++c) {
    sample(keyed.channels[c].keys, curve);
    const auto values = target.channel(c);
    double worst = 0;
    for (int f = 0; f < frames; ++f) worst = std::max(worst, std::abs(curve[f] - values[f]));
    result.channels[c].max_error = worst;
    result.channels[c].tolerance = tolerance[c];
  }
  return result;
}

}  // namespace keyfit
