// One group's fit in the default method: the key frames, values and slopes of a group of
// channels that share key times, as a list of stages over one KeyTrack (key_track.h).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "fit/channel_target.h"
#include "fit/key_track.h"

namespace keyfit::fit {

// The stages: holds (still_spans.h, kept by model selection when noise-driven), mandatory keys
// (mandatory_keys.h), initial layout (key_selection.h), insertion and removal (key_edits.h),
// estimate refinement (estimate_refinement.h). `still_regions`, when given, limits holds to
// those frames: the spans where a wider set of channels (the joint's, for a channel) is still
// (still_spans with `loose`).
KeyTrack fit_group(std::span<const ChannelTarget> channels, int frame_count,
                   const SelectionOptions& options,
                   const std::vector<std::array<int, 2>>* still_regions = nullptr);

}  // namespace keyfit::fit
