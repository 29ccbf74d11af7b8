#include "fit/tolerance_fit.h"

#include "fit/tolerance_stages.h"

namespace keyfit {

// The stages, in order (tolerance_stages.h; inside the key selection, each group's own stages
// in group_fit.h).
Result<ToleranceFit> reduce_to_tolerance(const Clip& clip, const ReduceSettings& settings) {
  fit::ClipFitState state(settings);
  if (Status prepared = fit::prepare(clip, state); !prepared) return prepared.error();
  fit::set_tolerances(state);
  fit::select_group_keys(state);
  fit::tighten_joints(state);
  fit::report_tolerances(state);
  return std::move(state.result);
}

namespace fit {

// ---- Report: the bound each channel was held to. The achieved errors are measured once, on
// the keys as written, by reduce() (src/reduce.cpp).

void report_tolerances(ClipFitState& state) {
  for (std::size_t c = 0; c < state.result.channels.size(); ++c) {
    state.result.channels[c].tolerance = state.tolerance[c];
  }
}

}  // namespace fit
}  // namespace keyfit
