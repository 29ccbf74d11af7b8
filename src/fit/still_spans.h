// Where a group of channels holds still: the spans that the default method turns into holds
// (two keys of one value and zero slope), found by tests of whether a constant explains the
// span as well as the channel's noise would.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "fit/channel_target.h"

namespace keyfit::fit {

// Spans [first, last] of at least `min_frames` frames where every channel of `channels` is
// still, at least `window` frames apart; `window` is that of the window means (75 ms). The
// tests are in still_spans.cpp. `loose` keeps only the range tests: for the regions of a
// wider set of channels (a joint's), inside which each channel then applies all the tests.
std::vector<std::array<int, 2>> still_spans(std::span<const ChannelTarget> channels, int frames,
                                            int min_frames, int window, bool loose = false);

}  // namespace keyfit::fit
