#include "fit/tolerance_fit.h"

#include "fit/marker_fit.h"
#include "fit/quaternion_fit.h"
#include "fit/tolerance_stages.h"

namespace keyfit {

// The stages, in order (tolerance_stages.h; inside the key selection, each group's own stages
// in group_fit.h).
Result<ToleranceFit> reduce_to_tolerance(const Clip& clip, const ReduceSettings& settings) {
  // The stages' shares of the time, roughly, for the progress display.
  const auto report = [&settings](double done) {
    if (settings.progress) settings.progress(done);
  };
  fit::ClipFitState state(settings);
  if (Status prepared = fit::prepare(clip, state); !prepared) return prepared.error();
  fit::set_tolerances(state);
  report(0.1);
  if (settings.forms.euler) {
    fit::select_group_keys(state);
    report(0.5);
    fit::meet_world_bounds(state);
  } else {
    fit::no_euler_keys(state);
  }
  report(0.6);
  if (settings.forms.quaternion) state.result.quaternion = fit::fit_quaternions(state);
  report(0.9);
  if (clip.markers.count() > 0) {
    fit::MarkerFit markers = fit::fit_markers(state);
    state.result.keyed.markers = std::move(markers.keys);
    state.result.markers = std::move(markers.markers);
  }
  fit::report_tolerances(state);
  report(1.0);
  return std::move(state.result);
}

namespace fit {

// ---- Report: the bound each channel was held to. The achieved errors are measured once, on
// the keys as written, by reduce() (src/reduce.cpp).

void no_euler_keys(ClipFitState& state) {
  const Clip& target = state.result.target;
  KeyedClip& keyed = state.result.keyed;
  keyed.skeleton = target.skeleton;
  keyed.frame_time = target.frame_time;
  keyed.frame_count = target.frame_count;
}

void report_tolerances(ClipFitState& state) {
  const Clip& target = state.result.target;
  for (std::size_t c = 0; c < state.result.channels.size(); ++c) {
    ToleranceChannelReport& report = state.result.channels[c];
    report.tolerance = state.tolerance[c];
    report.origin = state.origin[c];
    // Joint tightening lowered it: the joint bound on the chain below holds it now.
    if (state.tolerance[c] < state.first_tolerance[c]) {
      const int joint = target.channel_ref(static_cast<int>(c)).joint;
      report.origin = {ToleranceSource::joint, state.chain_budget[joint].rule};
    }
  }
}

}  // namespace fit
}  // namespace keyfit
