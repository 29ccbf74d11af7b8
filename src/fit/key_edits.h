// The insertion and removal stage of a group's fit (key_track.h's KeyTrack), and the tests it
// is built from: the bound, insertion and removal of keys with refits, and no overshoot next
// to holds. Key selection and the estimate refinement are built from these.
#pragma once

#include <span>
#include <vector>

#include "fit/key_track.h"

namespace keyfit::fit {

// The stage: refits every key of `fit` to `channels`, inserts keys until the bound holds, removes
// keys in up to `passes` passes (removal_pass with `penalty`), keeps a last global refit if the
// bound still holds, and limits overshoot next to holds (against `data`, see limit_overshoot).
void insert_and_remove(std::span<const ChannelTarget> channels, KeyTrack& fit,
                       const SelectionOptions& options, int passes, double penalty,
                       std::span<const ChannelTarget> data = {});

// The largest error over tolerance of the group at frames frames[first_key]..frames[last_key],
// against each channel's bound_data (data when empty); a frame where it occurs into
// `worst_frame` when given.
double worst_ratio(std::span<const ChannelTarget> channels, const KeyTrack& fit, int first_key,
                   int last_key, int* worst_frame = nullptr);

// Inserts a key at the worst frame of each segment that breaks the bound and refits, until
// none does.
void insert_until_within(std::span<const ChannelTarget> channels, KeyTrack& fit);

// The weight of a channel's squared residual in the noise-driven tests: one over its noise
// variance, 0 for a channel that is not noisy.
double noise_weight(const ChannelTarget& channel);
// The number of channels that the noise-driven tests weigh.
double noisy_channels(std::span<const ChannelTarget> channels);
// The group's squared residual over the fit's frames, in noise variances.
double scaled_residual(std::span<const ChannelTarget> channels, const KeyTrack& fit);

// One pass of key removal, left to right, keeping the track's mandatory frames and holds; with
// `penalty` > 0 a key also stays where it explains more than that many noise variances.
// True when a key was removed. Linear time in the clip's length.
bool removal_pass(std::span<const ChannelTarget> channels, KeyTrack& fit,
                  const SelectionOptions& options, double penalty);

// Limits the slopes next to holds so that the curve does not pass a hold's value entering
// or leaving it unless the data do by more than their tolerance, adding keys where that
// breaks the bound. `data` (default: `channels`) holds the samples and tolerances of that
// test, when the curve is fitted to something else (an estimate of the motion).
void limit_overshoot(std::span<const ChannelTarget> channels, KeyTrack& fit,
                     std::span<const ChannelTarget> data = {});

}  // namespace keyfit::fit
