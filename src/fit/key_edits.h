// Edits of a group's keys that keep its curves fitted (key_selection.h's GroupFit): refits,
// the bound, insertion and removal of keys, and no overshoot next to holds. Key selection and
// the estimate refinement are built from these.
#pragma once

#include <span>
#include <vector>

#include "fit/key_selection.h"

namespace keyfit::fit {

// Solves every channel over keys [first, last], keeping holds, pinned keys and (when
// `fix_ends`) the window's ends fixed.
void refit(std::span<const ChannelTarget> channels, GroupFit& fit, int first, int last,
           bool fix_ends);

// The largest error over tolerance of the group at frames frames[first_key]..frames[last_key],
// against each channel's bound_data (data when empty); a frame where it occurs into
// `worst_frame` when given.
double worst_ratio(std::span<const ChannelTarget> channels, const GroupFit& fit, int first_key,
                   int last_key, int* worst_frame = nullptr);

// Inserts a key at the worst frame of each segment that breaks the bound and refits, until
// none does.
void insert_until_within(std::span<const ChannelTarget> channels, GroupFit& fit);

// The weight of a channel's squared residual in the noise-driven tests: one over its noise
// variance, 0 for a channel that is not noisy.
double noise_weight(const ChannelTarget& channel);
// The number of channels that the noise-driven tests weigh.
double noisy_channels(std::span<const ChannelTarget> channels);
// The group's squared residual over the fit's frames, in noise variances.
double scaled_residual(std::span<const ChannelTarget> channels, const GroupFit& fit);

// One pass of key removal, left to right, keeping `mandatory` frames and holds; with
// `penalty` > 0 a key also stays where it explains more than that many noise variances.
// True when a key was removed. Linear time in the clip's length.
bool removal_pass(std::span<const ChannelTarget> channels, GroupFit& fit,
                  const std::vector<int>& mandatory, const SelectionOptions& options,
                  double penalty);

// Limits the slopes next to holds so that the curve does not pass a hold's value entering
// or leaving it unless the data do by more than their tolerance, adding keys where that
// breaks the bound. `data` (default: `channels`) holds the samples and tolerances of that
// test, when the curve is fitted to something else (an estimate of the motion).
void limit_overshoot(std::span<const ChannelTarget> channels, GroupFit& fit,
                     std::span<const ChannelTarget> data = {});

// A fit over `frames` (handles at a third) with every key's value, slope and flag zero, for
// `channels` channels.
GroupFit zero_fit(std::vector<int> frames, std::size_t channels);

}  // namespace keyfit::fit
