// The prepare and tolerances stages of the default method (tolerance_stages.h).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit/tolerance_stages.h"
#include "keyfit/fit/filters.h"
#include "keyfit/fit/signal.h"

namespace keyfit::fit {

// ---- Prepare: the data the curves must stay close to.

Status prepare(const Clip& clip, ClipFitState& state) {
  const ReduceSettings& options = state.settings;
  ToleranceFit& result = state.result;
  result.target = clip;
  Clip& target = result.target;
  const int channels = target.channel_count();
  result.channels.resize(channels);
  // The jitter is the input's (after despiking), so that an automatic tolerance with a
  // low-pass is the same as without: filtered data would show almost none.
  for (int c = 0; c < channels; ++c) {
    std::span<double> values = target.channel(c);
    if (options.prefilter.despike) result.channels[c].despiked = despike(values);
    result.channels[c].jitter = estimate_jitter(values);
    if (options.prefilter.lowpass_hz) {
      Result<std::vector<double>> filtered =
          butterworth_lowpass(values, *options.prefilter.lowpass_hz, 1.0 / target.frame_time,
                              options.prefilter.lowpass_order);
      if (!filtered) return filtered.error();
      std::copy(filtered->begin(), filtered->end(), values.begin());
    }
  }
  return {};
}

// ---- Tolerances: the user's, a multiple of each channel's jitter, or a joint tolerance's share.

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

namespace {

// The largest number of rotating joints on a chain from the root to an end.
int longest_chain(const Skeleton& skeleton) {
  const int n = static_cast<int>(skeleton.joints.size());
  std::vector<int> depth(n, 0);
  int longest = 1;
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    const bool rotates = joint.has(ChannelKind::rotation);
    depth[j] = (joint.parent >= 0 ? depth[joint.parent] : 0) + (rotates ? 1 : 0);
    longest = std::max(longest, depth[j]);
  }
  return longest;
}

// A joint tolerance splits into channel tolerances by each joint's reach; they are tightened
// later (tighten_joints) wherever the measured world-space error is still too large.
void split_joint_tolerance(ClipFitState& state) {
  const ReduceSettings& options = state.settings;
  const Clip& target = state.result.target;
  const std::vector<double> reach = joint_reach(target.skeleton);
  const double chain = std::sqrt(static_cast<double>(longest_chain(target.skeleton)));
  const double budget = *options.bounds.joint / chain;
  state.joint_budget = budget;
  for (int c = 0; c < target.channel_count(); ++c) {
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
    state.tolerance[c] = given ? std::min(state.tolerance[c], bound) : bound;
  }
}

}  // namespace

void set_tolerances(ClipFitState& state) {
  const ReduceSettings& options = state.settings;
  const Clip& target = state.result.target;
  const int channels = target.channel_count();
  state.tolerance.resize(channels);
  state.noisy.assign(channels, 0);
  state.slope_prior.resize(channels);
  const double automatic = options.automatic.jitter_factor_at(target.frame_count);
  state.jitter_factor = automatic;
  const Kernel slope_kernel = derivative_kernel(gaussian_kernel(2.0));
  for (int c = 0; c < channels; ++c) {
    const double jitter = state.result.channels[c].jitter;
    const bool rotation = target.channel_kind(c) == ChannelKind::rotation;
    const std::optional<double>& given =
        rotation ? options.bounds.rotation : options.bounds.translation;
    const double floor =
        rotation ? options.automatic.rotation_floor : options.automatic.translation_floor;
    state.tolerance[c] = given ? *given : std::max(floor, automatic * jitter);
    state.noisy[c] = !given && automatic * jitter > floor;
    state.slope_prior[c] = filter(slope_kernel, target.channel(c));
  }
  if (options.bounds.joint) split_joint_tolerance(state);
}

}  // namespace keyfit::fit
