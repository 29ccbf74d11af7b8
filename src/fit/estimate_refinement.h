// The estimate refinement stage of a group's fit, the last with the automatic tolerance: the
// keys' curves fitted to a smoothed estimate of the motion instead of the noisy data. Takes
// the track of the keys chosen against the data (with its jumps); gives it refined.
#pragma once

#include <span>

#include "fit/key_track.h"

namespace keyfit::fit {

// The keys' shape, refined against an estimate of the motion without its noise. The keys
// chosen against the noisy data are a regression spline: each key's value and slope follow
// the noise near it, and a key is only kept where it explains several noise variances, so
// the curve is both noisy and too stiff. A smoother of the data (smooth_by_cp) shrinks
// instead of selecting, which on noisy capture comes closer to the clean motion than either
// keys or filters. The keys are therefore refitted to that estimate. Holds, jumps and corners
// stay as chosen: the estimate is smoothed apart across jumps, may break its slope at
// corners, and equals the hold on every still span.
// - Keys per channel: keys are added where the curve strays from the estimate by more than
//   `estimate_band` of its standard errors, and removed where they are not needed to stay
//   within that. Where the estimate strays from the data by more than the tolerance minus the
//   band it is clamped, so that staying within the band keeps the data's bound too.
// - Shared key times (a joint's or the pose's channels): a key time serves every channel, so
//   following each channel's estimate that closely would take the union of their keys (on
//   cmu_131, 10% of the samples for joints and 44% for poses, against 5% and 11% this way).
//   The keys chosen against the data stay; the curve is fitted to the estimate (clamped to
//   0.9 tolerances of the data), and keys are only added where the data's bound breaks.
void refine_to_estimate(std::span<const ChannelTarget> channels, KeyTrack& fit,
                        const SelectionOptions& options);

}  // namespace keyfit::fit
