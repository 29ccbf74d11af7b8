// The joint tightening stage of the default method (tolerance_stages.h).
#include <algorithm>

#include "fit/tolerance_stages.h"
#include "keyfit/metrics.h"

namespace keyfit::fit {
namespace {

// Whether joint j is farther off than its bound (none: never).
bool over_bound(const ClipFitState& state, const std::vector<JointError>& errors, std::size_t j) {
  const std::optional<double>& bound = state.joint_bound[j].value;
  return bound && errors[j].max > *bound;
}

// Tightens the channels of every joint above one whose error is over its bound; gives the
// groups to refit.
std::vector<int> tighten_above(ClipFitState& state, const std::vector<JointError>& errors,
                               const std::vector<int>& group_of) {
  const Skeleton& skeleton = state.result.target.skeleton;
  std::vector<unsigned char> refit(state.groups.size(), 0);
  for (std::size_t j = 0; j < errors.size(); ++j) {
    if (!over_bound(state, errors, j)) continue;
    const double bound = *state.joint_bound[j].value;
    const double factor = std::clamp(kTuning.joint_aim * bound / errors[j].max,
                                     kTuning.joint_min_factor, kTuning.joint_max_factor);
    for (int a = skeleton.joints[j].parent; a >= 0; a = skeleton.joints[a].parent) {
      const Joint& joint = skeleton.joints[a];
      for (std::size_t i = 0; i < joint.channels.size(); ++i) {
        const int c = joint.channel_offset + static_cast<int>(i);
        state.tolerance[c] *= factor;
        refit[group_of[c]] = 1;
      }
    }
  }
  std::vector<int> which;
  for (std::size_t g = 0; g < state.groups.size(); ++g) {
    if (refit[g]) which.push_back(static_cast<int>(g));
  }
  return which;
}

}  // namespace

void tighten_joints(ClipFitState& state) {
  if (std::none_of(state.joint_bound.begin(), state.joint_bound.end(),
                   [](const ResolvedBound& b) { return b.value.has_value(); })) {
    return;
  }
  ToleranceFit& result = state.result;
  std::vector<int> group_of(result.target.channel_count());
  for (std::size_t g = 0; g < state.groups.size(); ++g) {
    for (int c : state.groups[g]) group_of[c] = static_cast<int>(g);
  }
  for (int round = 0; round < kTuning.joint_rounds; ++round) {
    const std::vector<JointError> errors =
        joint_errors(result.target, sample_keyed_clip(result.keyed));
    result.max_joint_error = 0.0;
    for (const JointError& error : errors) {
      result.max_joint_error = std::max(result.max_joint_error, error.max);
    }
    bool over = false;
    for (std::size_t j = 0; j < errors.size(); ++j) over = over || over_bound(state, errors, j);
    if (!over) break;
    refit_groups(state, tighten_above(state, errors, group_of));
  }
}

}  // namespace keyfit::fit
