// The key selection stage of the default method (tolerance_stages.h): the groups of channels
// that share key times, each fitted by fit_group (group_fit.h) into its own KeyTrack.
#include <algorithm>
#include <cmath>

#include "fit/group_fit.h"
#include "fit/still_spans.h"
#include "fit/tolerance_stages.h"
#include "parallel.h"

namespace keyfit::fit {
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

std::vector<ChannelTarget> targets_of(const ClipFitState& state, const std::vector<int>& group) {
  const Clip& target = state.result.target;
  std::vector<ChannelTarget> targets;
  for (int c : group) {
    const double band_floor =
        state.selection.band_floor_scale * (target.channel_kind(c) == ChannelKind::rotation
                                                ? kTuning.band_floor_rotation
                                                : kTuning.band_floor_translation);
    targets.push_back({target.channel(c),
                       state.tolerance[c],
                       state.result.channels[c].jitter,
                       state.slope_prior[c],
                       state.noisy[c] != 0,
                       band_floor,
                       {},
                       state.frame_scale.empty() ? std::span<const double>()
                                                 : std::span<const double>(state.frame_scale[c])});
  }
  return targets;
}

// With keys per channel and the automatic tolerance (where stillness is a question of telling
// motion from noise), a channel holds still only where its whole joint looks still: a joint at
// rest is still in every channel, while one channel's slow drift inside its jitter can look
// still on its own. (Measured on cmu_131 with 0.5 deg / 0.3 units of noise added: 0.23 -> 0.21
// deg and 0.13 -> 0.09 units RMS against the clean clip; a still joint under that noise stays
// exactly flat over 93% of its frames.)
void find_joint_still_regions(ClipFitState& state) {
  const Clip& target = state.result.target;
  state.joint_still.assign(target.skeleton.joints.size(), {});
  state.joint_of.assign(target.channel_count(), -1);
  state.joint_holds = state.settings.keys == KeySharing::channel && state.selection.key_penalty > 0;
  if (!state.joint_holds) return;
  const std::vector<std::vector<int>> joints = key_groups(target, KeySharing::joint);
  std::vector<int> joint_index;
  for (std::size_t j = 0; j < target.skeleton.joints.size(); ++j) {
    if (!target.skeleton.joints[j].channels.empty()) joint_index.push_back(static_cast<int>(j));
  }
  parallel_for(static_cast<int>(joints.size()), state.settings.threads, [&](int g) {
    state.joint_still[joint_index[g]] =
        still_spans(targets_of(state, joints[g]), target.frame_count,
                    state.selection.min_hold_frames, state.selection.mean_window, /*loose=*/true);
  });
  for (std::size_t g = 0; g < joints.size(); ++g) {
    for (int c : joints[g]) state.joint_of[c] = joint_index[g];
  }
}

}  // namespace

// The clip's selection options: windows from the frame time (Tuning), and with an automatic
// tolerance of every kind, keys and holds by model selection against the noise.
SelectionOptions selection_options(const Clip& target, const ReduceSettings& options) {
  SelectionOptions selection;
  selection.weighted = options.curve == CurveModel::weighted;
  selection.band_floor_scale = options.automatic.noise_scale;
  const double frame_time = target.frame_time;
  selection.min_hold_frames = std::max(
      kTuning.min_hold_frames, static_cast<int>(std::lround(kTuning.hold_seconds / frame_time)));
  selection.corner_window =
      std::max(kTuning.min_corner_window,
               static_cast<int>(std::lround(kTuning.corner_window_seconds / frame_time)));
  selection.mean_window =
      std::max(kTuning.min_mean_window,
               static_cast<int>(std::lround(kTuning.mean_window_seconds / frame_time)));
  const bool automatic_rotation = !options.bounds.rotation && !options.bounds.joint;
  const bool automatic_translation = !options.bounds.translation && !options.bounds.joint;
  if (automatic_rotation && automatic_translation) {
    selection.key_penalty = kTuning.key_penalty * noise_penalty_scale(options.automatic);
    selection.estimate_band = kTuning.estimate_band;
  }
  return selection;
}

void refit_groups(ClipFitState& state, const std::vector<int>& which) {
  const int frames = state.result.target.frame_count;
  parallel_for(static_cast<int>(which.size()), state.settings.threads, [&](int i) {
    const std::vector<int>& group = state.groups[which[i]];
    const std::vector<std::array<int, 2>>* regions =
        state.joint_holds && state.noisy[group[0]] ? &state.joint_still[state.joint_of[group[0]]]
                                                   : nullptr;
    state.tracks[which[i]] = fit_group(targets_of(state, group), frames, state.selection, regions);
  });
  std::vector<KeyedChannel>& keyed = state.result.keyed.channels;
  for (std::size_t g = 0; g < state.groups.size(); ++g) {
    for (std::size_t i = 0; i < state.groups[g].size(); ++i) {
      keyed[state.groups[g][i]].keys = to_keys(state.tracks[g].layout(), state.tracks[g].values(i));
    }
  }
}

void select_group_keys(ClipFitState& state) {
  const Clip& target = state.result.target;
  state.groups = key_groups(target, state.settings.keys);
  state.selection = selection_options(target, state.settings);
  find_joint_still_regions(state);
  KeyedClip& keyed = state.result.keyed;
  keyed.skeleton = target.skeleton;
  keyed.frame_time = target.frame_time;
  keyed.frame_count = target.frame_count;
  keyed.channels.assign(target.channel_count(), {});
  state.tracks.resize(state.groups.size());
  std::vector<int> all(state.groups.size());
  for (std::size_t g = 0; g < all.size(); ++g) all[g] = static_cast<int>(g);
  refit_groups(state, all);
}

}  // namespace keyfit::fit
