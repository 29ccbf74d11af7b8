// keyfit's default method: the fewest keys that keep the curves within a tolerance of the
// data at every original frame, with the jitter averaged out rather than followed.
//
// For fixed key times and time handles the best values and value tangents are a banded
// linear least-squares problem, solved exactly. Key times are chosen by optimisation: a
// greedy pass that makes each segment as long as the tolerance allows, then rounds of key
// removal with refits, and insertion where a refit broke the bound. Jumps and corners get
// keys (a corner with separate in and out slopes); still spans become exact holds, with no
// overshoot into or out of them. With the automatic tolerance the curve is also an estimate
// of the motion without its noise: keys start evenly spaced at the spacing of lowest Mallows'
// Cp and stay where they explain more than noise, holds stay only where a constant does as
// well as the curve, and then the curve follows a smoothing of each channel whose strength
// is chosen by Cp (smoothing.h) to within half of that smoothing's standard error (never
// closer than twice the tolerance floors; with shared key times, the keys stay and only the
// values follow it). The bound is verified on every frame at the end; keys are added until it
// holds, so it always does.
#pragma once

#include "fit/tolerance_report.h"
#include "keyfit/settings.h"

namespace keyfit {

// The default method on `clip`, with rotations unwrapped (unwrap_rotations) as reduce() does,
// under settings.bounds, keys, curve, prefilter, automatic and threads (the rest is the
// paper's); `settings` must pass validate(). Most callers want reduce() (reduce.h), which
// validates, unwraps and measures. The stages it runs are in tolerance_stages.h.
Result<ToleranceFit> reduce_to_tolerance(const Clip& clip, const ReduceSettings& settings);

}  // namespace keyfit
