#include "fit/tolerance_fit.h"

#include <algorithm>
#include <cmath>

#include "fit/tolerance_stages.h"

namespace keyfit {

// The stages, in order (tolerance_stages.h; inside the key selection, each group's own stages
// in group_fit.h).
Result<ToleranceFit> reduce_to_tolerance(const Clip& clip, const ReduceSettings& settings) {
  if (Status valid = settings.validate(); !valid) return valid.error();
  fit::ClipFitState state(settings);
  if (Status prepared = fit::prepare(clip, state); !prepared) return prepared.error();
  fit::set_tolerances(state);
  fit::select_group_keys(state);
  fit::tighten_joints(state);
  fit::measure_channels(state);
  return std::move(state.result);
}

namespace fit {

// ---- Measurement: the achieved error, on the written keys with the curve evaluator.

void measure_channels(ClipFitState& state) {
  ToleranceFit& result = state.result;
  const Clip& target = result.target;
  std::vector<double> curve(target.frame_count);
  for (int c = 0; c < target.channel_count(); ++c) {
    sample(result.keyed.channels[c].keys, curve);
    const auto values = target.channel(c);
    double worst = 0;
    for (int f = 0; f < target.frame_count; ++f) {
      worst = std::max(worst, std::abs(curve[f] - values[f]));
    }
    result.channels[c].max_error = worst;
    result.channels[c].tolerance = state.tolerance[c];
  }
}

}  // namespace fit
}  // namespace keyfit
