// The prepare and tolerances stages of the default method (tolerance_stages.h).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit/tolerance_stages.h"
#include "keyfit/fit/filters.h"
#include "keyfit/fit/signal.h"
#include "keyfit/kinematics.h"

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

// Per joint, the tightest world-space bound on it or below it, as the distance each rotating
// joint of the longest chain may add; unset where no joint there is bounded.
std::vector<ResolvedBound> chain_budgets(const ClipFitState& state) {
  const Skeleton& skeleton = state.result.target.skeleton;
  const double chain = std::sqrt(static_cast<double>(longest_chain(skeleton)));
  std::vector<ResolvedBound> budget(skeleton.joints.size());
  const auto tighten = [](ResolvedBound& into, const ResolvedBound& from) {
    if (from.value && (!into.value || *from.value < *into.value)) into = from;
  };
  // Parents come before their children: from the ends up, each joint passes its own on.
  for (int j = static_cast<int>(skeleton.joints.size()) - 1; j >= 0; --j) {
    const ResolvedBound& own = state.joint_bound[j];
    if (own.value) tighten(budget[j], {*own.value / chain, own.rule});
    if (skeleton.joints[j].parent >= 0) tighten(budget[skeleton.joints[j].parent], budget[j]);
  }
  return budget;
}

// A joint tolerance splits into channel tolerances by each joint's reach; they are tightened
// later (meet_world_bounds) wherever the measured world-space error is still too large. A
// channel whose joint has no bounded joint at or below it keeps its tolerance.
void split_joint_tolerance(ClipFitState& state) {
  const ReduceSettings& options = state.settings;
  const Clip& target = state.result.target;
  const std::vector<double> reach = joint_reach(target.skeleton);
  state.chain_budget = chain_budgets(state);
  if (options.bounds.joint) {
    state.joint_budget =
        *options.bounds.joint / std::sqrt(static_cast<double>(longest_chain(target.skeleton)));
  }
  for (int c = 0; c < target.channel_count(); ++c) {
    const ChannelRef ref = target.channel_ref(c);
    const ResolvedBound& budget = state.chain_budget[ref.joint];
    if (!budget.value) continue;
    double bound = *budget.value;
    if (kind_of(ref.type) == ChannelKind::rotation) {
      // Three angles at one joint: their errors add up to at most sqrt(3) times one.
      // A shell point at distance D moves by D times a joint's own rotation error.
      const double arm = std::max(reach[ref.joint], options.bounds.shell.value_or(0.0));
      const double radians = *budget.value / std::max(arm, 1e-9) / std::sqrt(3.0);
      bound = radians * 180.0 / std::numbers::pi;
    }
    const bool given = state.origin[c].source == ToleranceSource::given;
    if (given && state.tolerance[c] <= bound) continue;
    state.tolerance[c] = bound;
    state.noisy[c] = 0;
    state.origin[c] = {ToleranceSource::joint, budget.rule};
  }
}

}  // namespace

void set_tolerances(ClipFitState& state) {
  const ReduceSettings& options = state.settings;
  const Clip& target = state.result.target;
  const std::vector<Joint>& joints = target.skeleton.joints;
  const int channels = target.channel_count();
  state.tolerance.resize(channels);
  state.noisy.assign(channels, 0);
  state.origin.assign(channels, {});
  state.slope_prior.resize(channels);
  const double automatic = options.automatic.jitter_factor_at(target.frame_count);
  state.jitter_factor = automatic;
  state.rotation_floor = options.automatic.rotation_floor;
  state.translation_floor = options.automatic.translation_floor_for(body_size(target.skeleton));
  state.marker_floor = options.automatic.translation_floor_for(marker_cloud_size(target));
  const Kernel slope_kernel = derivative_kernel(gaussian_kernel(2.0));
  for (int c = 0; c < channels; ++c) {
    const double jitter = state.result.channels[c].jitter;
    const bool rotation = target.channel_kind(c) == ChannelKind::rotation;
    const ResolvedBound given = bound_for(options, joints[target.channel_ref(c).joint].name,
                                          rotation ? &Bounds::rotation : &Bounds::translation);
    const double floor = rotation ? state.rotation_floor : state.translation_floor;
    state.tolerance[c] = given.value ? *given.value : std::max(floor, automatic * jitter);
    state.noisy[c] = !given.value && automatic * jitter > floor;
    state.origin[c] = given.value ? ToleranceOrigin{ToleranceSource::given, given.rule}
                                  : ToleranceOrigin{ToleranceSource::automatic, -1};
    state.slope_prior[c] = filter(slope_kernel, target.channel(c));
  }
  state.joint_bound.clear();
  for (const Joint& joint : joints) {
    state.joint_bound.push_back(bound_for(options, joint.name, &Bounds::joint));
  }
  state.chain_budget.assign(joints.size(), {});
  if (std::any_of(state.joint_bound.begin(), state.joint_bound.end(),
                  [](const ResolvedBound& b) { return b.value.has_value(); })) {
    split_joint_tolerance(state);
  }
  state.first_tolerance = state.tolerance;
}

}  // namespace keyfit::fit
