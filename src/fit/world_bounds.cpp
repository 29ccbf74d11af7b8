// The world bounds stage of the default method (tolerance_stages.h): joint positions, shell
// points and ground contacts, measured in world space on the Euler keys' curves and met by
// tightening the channels above whatever is too far off.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "fit/tolerance_stages.h"
#include "keyfit/kinematics.h"

namespace keyfit::fit {
namespace {

// The largest errors of one round, per joint (positions, shell points) and per contact span,
// and per contact the error at each of its frames.
struct WorldErrors {
  std::vector<double> joint;
  std::vector<double> shell;
  std::vector<double> contact;
  std::vector<std::vector<double>> contact_at;
};

// The contacts to keep: the given spans, with keep on, within the clip's joints and frames.
std::vector<ContactSpan> kept_contacts(const ClipFitState& state) {
  const ContactSettings& contacts = state.settings.contacts;
  if (!contacts.keep || !contacts.spans) return {};
  const Clip& target = state.result.target;
  std::vector<ContactSpan> kept;
  for (ContactSpan span : *contacts.spans) {
    span.last = std::min(span.last, target.frame_count - 1);
    const bool joint =
        span.joint >= 0 && span.joint < static_cast<int>(target.skeleton.joints.size());
    if (joint && span.first >= 0 && span.first <= span.last) kept.push_back(span);
  }
  return kept;
}

// The largest distance between the points at `distance` along the three axes of a and b.
double shell_error(const JointTransform& a, const JointTransform& b, double distance) {
  double worst = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d pa = a.position + distance * a.rotation.col(k);
    const Eigen::Vector3d pb = b.position + distance * b.rotation.col(k);
    worst = std::max(worst, (pa - pb).norm());
  }
  return worst;
}

// Whether any joint has a world-space bound (Bounds::joint, the settings' or a rule's).
bool any_joint_bound(const ClipFitState& state) {
  return std::any_of(state.joint_bound.begin(), state.joint_bound.end(),
                     [](const ResolvedBound& b) { return b.value.has_value(); });
}

// Joint j's world-space bound; infinite where it has none.
double joint_bound_of(const ClipFitState& state, std::size_t j) {
  const std::optional<double>& bound = state.joint_bound[j].value;
  return bound ? *bound : std::numeric_limits<double>::infinity();
}

WorldErrors measure(const ClipFitState& state, const Clip& fitted,
                    const std::vector<ContactSpan>& contacts,
                    const std::vector<std::vector<int>>& spans_at) {
  const Clip& target = state.result.target;
  const Bounds& bounds = state.settings.bounds;
  const std::size_t joints = target.skeleton.joints.size();
  WorldErrors errors{std::vector<double>(joints, 0.0), std::vector<double>(joints, 0.0),
                     std::vector<double>(contacts.size(), 0.0),
                     std::vector<std::vector<double>>(contacts.size())};
  for (std::size_t s = 0; s < contacts.size(); ++s) {
    errors.contact_at[s].assign(contacts[s].last - contacts[s].first + 1, 0.0);
  }
  std::vector<double> values_a;
  std::vector<double> values_b;
  std::vector<JointTransform> world_a;
  std::vector<JointTransform> world_b;
  const bool every_frame = any_joint_bound(state);
  for (int f = 0; f < target.frame_count; ++f) {
    if (!every_frame && spans_at[f].empty()) continue;
    gather_frame(target, f, values_a);
    gather_frame(fitted, f, values_b);
    joint_transforms(target.skeleton, values_a, world_a);
    joint_transforms(fitted.skeleton, values_b, world_b);
    for (std::size_t j = 0; every_frame && j < joints; ++j) {
      errors.joint[j] =
          std::max(errors.joint[j], (world_a[j].position - world_b[j].position).norm());
      if (bounds.shell) {
        errors.shell[j] =
            std::max(errors.shell[j], shell_error(world_a[j], world_b[j], *bounds.shell));
      }
    }
    for (int s : spans_at[f]) {
      const int j = contacts[s].joint;
      const double error = (world_a[j].position - world_b[j].position).norm();
      errors.contact_at[s][f - contacts[s].first] = error;
      errors.contact[s] = std::max(errors.contact[s], error);
    }
  }
  return errors;
}

// The channels that move joint j's position: every channel of its ancestors and its own
// translations; with `own_rotation` (shell points), its own rotations too.
std::vector<int> channels_moving(const Skeleton& skeleton, int j, bool own_rotation) {
  std::vector<int> channels;
  const Joint& joint = skeleton.joints[j];
  for (std::size_t i = 0; i < joint.channels.size(); ++i) {
    if (own_rotation || kind_of(joint.channels[i]) != ChannelKind::rotation) {
      channels.push_back(joint.channel_offset + static_cast<int>(i));
    }
  }
  for (int a = joint.parent; a >= 0; a = skeleton.joints[a].parent) {
    const Joint& ancestor = skeleton.joints[a];
    for (std::size_t i = 0; i < ancestor.channels.size(); ++i) {
      channels.push_back(ancestor.channel_offset + static_cast<int>(i));
    }
  }
  return channels;
}

double tightening(double error, double bound) {
  return std::clamp(kTuning.joint_aim * bound / error, kTuning.joint_min_factor,
                    kTuning.joint_max_factor);
}

// Tightens, over the whole clip, the channels that move every joint (or shell point) whose
// error is over its bound; marks their groups in `refit`.
void tighten_joints(ClipFitState& state, const WorldErrors& errors,
                    const std::vector<int>& group_of, std::vector<unsigned char>& refit) {
  const Skeleton& skeleton = state.result.target.skeleton;
  for (std::size_t j = 0; j < errors.joint.size(); ++j) {
    const double bound = joint_bound_of(state, j);
    const double error = std::max(errors.joint[j], errors.shell[j]);
    if (error <= bound) continue;
    const bool own = errors.shell[j] > bound;
    for (int c : channels_moving(skeleton, static_cast<int>(j), own)) {
      state.tolerance[c] *= tightening(error, bound);
      refit[group_of[c]] = 1;
    }
  }
}

// Per frame of a contact, the factor its channels' tolerances are tightened by: where the
// error nearby (`margin` frames either side, Tuning::contact_margin_seconds) is over the bound, by
// the same rule as joints; elsewhere none, so that keys go where the contact is missed. `fallback`:
// 0 over the whole contact (the curves meet the data there).
std::vector<double> contact_factors(const std::vector<double>& error, double bound, bool fallback,
                                    int margin) {
  const int n = static_cast<int>(error.size());
  std::vector<double> factors(n, fallback ? 0.0 : 1.0);
  for (int f = 0; f < n && !fallback; ++f) {
    double near = 0;
    for (int g = std::max(f - margin, 0); g <= std::min(f + margin, n - 1); ++g) {
      near = std::max(near, error[g]);
    }
    if (near > bound) factors[f] = tightening(near, bound);
  }
  return factors;
}

// Tightens, over the frames of contact `span` only, the channels that move its joint by
// `factors` (one per frame of the contact); marks their groups in `refit`.
void tighten_contact(ClipFitState& state, const ContactSpan& span,
                     const std::vector<double>& factors, const std::vector<int>& group_of,
                     std::vector<unsigned char>& refit) {
  const int frames = state.result.target.frame_count;
  if (state.frame_scale.empty()) state.frame_scale.resize(state.result.target.channel_count());
  for (int c : channels_moving(state.result.target.skeleton, span.joint, false)) {
    std::vector<double>& scale = state.frame_scale[c];
    if (scale.empty()) scale.assign(frames, 1.0);
    for (int f = span.first; f <= span.last; ++f) scale[f] *= factors[f - span.first];
    refit[group_of[c]] = 1;
  }
}

std::vector<std::vector<int>> spans_by_frame(const ClipFitState& state,
                                             const std::vector<ContactSpan>& contacts) {
  std::vector<std::vector<int>> spans_at(state.result.target.frame_count);
  for (std::size_t s = 0; s < contacts.size(); ++s) {
    for (int f = contacts[s].first; f <= contacts[s].last; ++f) {
      spans_at[f].push_back(static_cast<int>(s));
    }
  }
  return spans_at;
}

}  // namespace

void meet_world_bounds(ClipFitState& state) {
  const std::vector<ContactSpan> contacts = kept_contacts(state);
  const bool joint = any_joint_bound(state);
  if (!joint && contacts.empty()) return;
  ToleranceFit& result = state.result;
  const Skeleton& skeleton = result.target.skeleton;
  std::vector<double> contact_bound;  // per contact: its joint's tolerance (rules included)
  for (const ContactSpan& span : contacts) {
    contact_bound.push_back(contact_tolerance_for(state.settings, skeleton, span.joint));
  }
  std::vector<int> group_of(result.target.channel_count());
  for (std::size_t g = 0; g < state.groups.size(); ++g) {
    for (int c : state.groups[g]) group_of[c] = static_cast<int>(g);
  }
  const std::vector<std::vector<int>> spans_at = spans_by_frame(state, contacts);
  std::vector<int> misses(contacts.size(), 0);
  const int margin = std::max(
      kTuning.min_contact_margin,
      static_cast<int>(std::lround(kTuning.contact_margin_seconds / result.target.frame_time)));
  // A contact missed kContactRounds times gets the curves on the data over its frames, after
  // which it holds whatever the other refits do: the rounds end.
  for (int round = 0;; ++round) {
    const WorldErrors errors = measure(state, sample_keyed_clip(result.keyed), contacts, spans_at);
    bool over = false;
    for (std::size_t j = 0; j < errors.joint.size(); ++j) {
      over = over || std::max(errors.joint[j], errors.shell[j]) > joint_bound_of(state, j);
    }
    if (joint) {
      result.max_joint_error = *std::max_element(errors.joint.begin(), errors.joint.end());
    }
    const bool joints_left = over && round < kTuning.joint_rounds;
    std::vector<unsigned char> refit(state.groups.size(), 0);
    if (joints_left) tighten_joints(state, errors, group_of, refit);
    for (std::size_t s = 0; s < contacts.size(); ++s) {
      // Past the last miss the curves are on the data: only rounding is left.
      if (errors.contact[s] <= contact_bound[s] || misses[s] > kTuning.contact_rounds) continue;
      const bool last = ++misses[s] > kTuning.contact_rounds;
      tighten_contact(state, contacts[s],
                      contact_factors(errors.contact_at[s], contact_bound[s], last, margin),
                      group_of, refit);
    }
    std::vector<int> which;
    for (std::size_t g = 0; g < refit.size(); ++g) {
      if (refit[g]) which.push_back(static_cast<int>(g));
    }
    if (which.empty()) break;
    refit_groups(state, which);
  }
}

}  // namespace keyfit::fit
