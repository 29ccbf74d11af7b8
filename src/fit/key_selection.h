// The initial layout stage of a group's fit: key frames for a group of channels that share
// them (one channel, a joint's channels, or a whole pose), before insertion and removal.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "fit/channel_target.h"
#include "fit/key_track.h"
#include "fit/mandatory_keys.h"

namespace keyfit::fit {

// Takes the mandatory keys and holds (`spans`); gives a track with a key at every mandatory
// frame and more between them, corners flagged, holds set to their span's value, the rest of
// the values zero (not yet fitted). `statistical` (noise-driven keys): keys evenly spaced at the
// spacing of lowest Mallows' Cp; otherwise greedy, each segment as long as a free-ended fit
// within options.greedy_margin tolerances allows.
// True when one value is within every channel's tolerance at every frame of `span`, so that
// it can be a hold: always without per-frame bounds (still_spans keeps the range within
// them), not always where they are tighter.
bool hold_fits(std::span<const ChannelTarget> channels, const std::array<int, 2>& span);

KeyTrack initial_layout(std::span<const ChannelTarget> channels, MandatoryKeys mandatory,
                        const std::vector<std::array<int, 2>>& spans,
                        const SelectionOptions& options, bool statistical);

}  // namespace keyfit::fit
