// The clip-level stages of the default method (reduce_to_tolerance, tolerance_fit.h) and the
// state they share. Each stage takes the state as the stages before it left it and adds its
// part; the group-level stages (holds, mandatory keys, initial layout, insertion and removal,
// estimate refinement) run inside fit_groups, one KeyTrack per group (group_fit.h).
#pragma once

#include <array>
#include <vector>

#include "fit/channel_target.h"
#include "fit/key_track.h"
#include "fit/tolerance_report.h"
#include "keyfit/joint_bounds.h"
#include "keyfit/settings.h"

namespace keyfit::fit {

struct ClipFitState {
  explicit ClipFitState(const ReduceSettings& s) : settings(s) {}

  const ReduceSettings& settings;
  ToleranceFit result;  // target, keys and per-channel reports, filled in by the stages
  // Per channel (of result.target).
  std::vector<double> tolerance;
  std::vector<unsigned char> noisy;  // the tolerance is automatic, from the jitter
  // Where each tolerance came from, and its value then, before joint tightening lowered it.
  std::vector<ToleranceOrigin> origin;
  std::vector<double> first_tolerance;
  std::vector<std::vector<double>> slope_prior;
  // The automatic tolerance's floors (AutomaticTolerance) resolved for this clip's body.
  double rotation_floor = 0.0;
  double translation_floor = 0.0;
  double marker_floor = 0.0;
  // Per channel, empty or per frame the share of its tolerance allowed there (ChannelTarget::
  // scale): tightened over ground contacts by the world bounds stage.
  std::vector<std::vector<double>> frame_scale;
  // The automatic tolerance's multiple of the jitter, and with a joint tolerance the world
  // distance each rotating joint of the longest chain may add (set_tolerances).
  double jitter_factor = 0.0;
  double joint_budget = 0.0;
  // Per skeleton joint: its world-space bound (Bounds::joint, the settings' or a rule's), and
  // the chain share of the tightest bound on it or below it (0: none there), which its
  // channels' tolerances come from.
  std::vector<ResolvedBound> joint_bound;
  std::vector<ResolvedBound> chain_budget;
  // The groups of channels that share key times, their options and their tracks.
  std::vector<std::vector<int>> groups;
  SelectionOptions selection;
  std::vector<KeyTrack> tracks;
  // Per joint, where all its channels are still (only with joint_holds); per channel, its joint.
  bool joint_holds = false;
  std::vector<std::vector<std::array<int, 2>>> joint_still;
  std::vector<int> joint_of;
};

// Prepare (clip_prepare.cpp): takes the clip; gives result.target (despiked and filtered as
// asked), each channel's jitter (of the input after despiking) and despike count.
Status prepare(const Clip& clip, ClipFitState& state);

// Tolerances (clip_prepare.cpp): takes the target; gives the floors, each channel's tolerance
// (the user's, a multiple of its jitter, or its share of the joint tolerance), noisy flag and
// slope prior.
void set_tolerances(ClipFitState& state);

// The clip's selection options (clip_groups.cpp): windows from the frame time (Tuning), and
// with an automatic tolerance of every kind, keys and holds by model selection against noise.
SelectionOptions selection_options(const Clip& target, const ReduceSettings& options);

// A key penalty is in noise variances: it grows with the square of AutomaticTolerance's
// noise_scale.
inline double noise_penalty_scale(const AutomaticTolerance& automatic) {
  return automatic.noise_scale * automatic.noise_scale;
}

// The reach of each joint (clip_prepare.cpp): the largest rest-pose distance to any joint
// below it. A rotation error of e radians at the joint moves those joints by up to e times it.
std::vector<double> joint_reach(const Skeleton& skeleton);

// Key selection (clip_groups.cpp): takes the tolerances; gives the groups, their selection
// options and, per group, a KeyTrack from fit_group; result.keyed holds their keys.
void select_group_keys(ClipFitState& state);
// Refits the groups `which` with the current tolerances and rewrites result.keyed.
void refit_groups(ClipFitState& state, const std::vector<int>& which);

// World bounds (world_bounds.cpp), with a joint tolerance or contacts to keep: takes the keys;
// measures every joint's (and with a shell distance every shell point's) world error over the
// clip, and every kept contact joint's over its contact's frames; tightens the channels that
// move whatever is too far off and refits their groups. Joints and shell points: the channels'
// tolerances, until every one is within the bound (or Tuning::joint_rounds rounds); gives
// result.max_joint_error. Contacts: the channels' tolerances over the contact's frames only
// (frame_scale), and after Tuning::contact_rounds misses the curves on the data there, so that
// every contact holds.
void meet_world_bounds(ClipFitState& state);

// Without KeyForms::euler (tolerance_fit.cpp): result.keyed gets the clip's skeleton and no
// channels.
void no_euler_keys(ClipFitState& state);

// Report (tolerance_fit.cpp): gives each channel's tolerance; reduce() measures the errors.
void report_tolerances(ClipFitState& state);

}  // namespace keyfit::fit
