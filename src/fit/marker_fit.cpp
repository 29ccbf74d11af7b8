#include "fit/marker_fit.h"

#include <algorithm>
#include <cmath>

#include "fit/data_keys.h"
#include "fit/group_fit.h"
#include "keyfit/fit/signal.h"
#include "parallel.h"

namespace keyfit::fit {
namespace {

using Run = std::array<int, 2>;  // first and last frame, inclusive

// The runs of seen frames of one marker.
std::vector<Run> seen_runs(std::span<const std::uint8_t> valid) {
  std::vector<Run> runs;
  const int frames = static_cast<int>(valid.size());
  for (int f = 0; f < frames; ++f) {
    if (!valid[f]) continue;
    if (runs.empty() || runs.back()[1] != f - 1) {
      runs.push_back({f, f});
    } else {
      runs.back()[1] = f;
    }
  }
  return runs;
}

// Runs grouped into spans: neighbours whose gap is at most `max_gap` frames share one.
std::vector<std::vector<Run>> spans_of(const std::vector<Run>& runs, int max_gap) {
  std::vector<std::vector<Run>> spans;
  for (const Run& run : runs) {
    if (spans.empty() || run[0] - spans.back().back()[1] - 1 > max_gap) spans.emplace_back();
    spans.back().push_back(run);
  }
  return spans;
}

// Noise deviation of one axis: the runs long enough to tell noise from motion, weighted by
// their length; the longest run when none is.
double axis_jitter(std::span<const double> axis, const std::vector<Run>& runs) {
  double squares = 0;
  double frames = 0;
  const Run* longest = nullptr;
  for (const Run& run : runs) {
    if (!longest || run[1] - run[0] > (*longest)[1] - (*longest)[0]) longest = &run;
    const int length = run[1] - run[0] + 1;
    if (length < kTuning.marker_jitter_run) continue;
    const double jitter = estimate_jitter(axis.subspan(run[0], length));
    squares += jitter * jitter * length;
    frames += length;
  }
  if (frames > 0) return std::sqrt(squares / frames);
  if (!longest || (*longest)[1] - (*longest)[0] < 2) return 0.0;
  return estimate_jitter(axis.subspan((*longest)[0], (*longest)[1] - (*longest)[0] + 1));
}

struct Marker {
  std::array<std::span<const double>, 3> data;  // per axis, every frame of the clip
  std::array<double, 3> jitter{};
  std::array<double, 3> tolerance{};
  std::array<unsigned char, 3> noisy{};
  double bound = 0.0;
  ToleranceOrigin origin;
};

Marker marker_of(const ClipFitState& state, int m, const std::vector<Run>& runs) {
  const Clip& target = state.result.target;
  const ReduceSettings& settings = state.settings;
  const double floor = state.marker_floor;
  const ResolvedBound given = bound_for(settings, target.markers.names[m], &Bounds::marker);
  Marker marker;
  marker.origin = given.value ? ToleranceOrigin{ToleranceSource::given, given.rule}
                              : ToleranceOrigin{ToleranceSource::automatic, -1};
  double squares = 0;
  for (int axis = 0; axis < 3; ++axis) {
    marker.data[axis] = target.marker_channel(m, axis);
    marker.jitter[axis] = axis_jitter(marker.data[axis], runs);
    const double noise_bound = state.jitter_factor * marker.jitter[axis];
    marker.tolerance[axis] =
        given.value ? kTuning.marker_start * *given.value : std::max(floor, noise_bound);
    marker.noisy[axis] = !given.value && noise_bound > floor;
    squares += marker.tolerance[axis] * marker.tolerance[axis];
  }
  // The automatic bound is what the axes' tolerances guarantee together.
  marker.bound = given.value.value_or(std::sqrt(squares));
  return marker;
}

// The smoothed slope estimate's kernel, the same for every run: built once (thread-safe).
const Kernel& slope_kernel() {
  static const Kernel kernel = derivative_kernel(gaussian_kernel(2.0));
  return kernel;
}

// The keys of one run, fitted to its frames alone.
std::vector<MarkerKey> fit_run(const Marker& marker, const Run& run,
                               const SelectionOptions& selection) {
  const int length = run[1] - run[0] + 1;
  std::array<std::vector<double>, 3> priors;
  std::vector<ChannelTarget> targets;
  for (int axis = 0; axis < 3; ++axis) {
    const std::span<const double> data = marker.data[axis].subspan(run[0], length);
    priors[axis] = filter(slope_kernel(), data);
    targets.push_back({data,
                       marker.tolerance[axis],
                       marker.jitter[axis],
                       priors[axis],
                       marker.noisy[axis] != 0,
                       selection.band_floor_scale * kTuning.band_floor_translation,
                       {},
                       {}});
  }
  const KeyTrack fit = fit_group(targets, length, selection);
  std::vector<MarkerKey> keys(fit.key_count());
  for (int k = 0; k < fit.key_count(); ++k) {
    keys[k].frame = run[0] + fit.frame(k);
    for (int axis = 0; axis < 3; ++axis) {
      const KeyValues& values = fit.values(axis);
      keys[k].value[axis] = values.value[k];
      keys[k].in_slope[axis] = values.slope_in[k];
      keys[k].out_slope[axis] = values.slope_out[k];
    }
  }
  return keys;
}

double distance_at(const Marker& marker, std::span<const MarkerKey> keys, int f) {
  const std::array<double, 3> p = evaluate_vector<3>(keys, f);
  double squares = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = p[axis] - marker.data[axis][f];
    squares += d * d;
  }
  return std::sqrt(squares);
}

// Where the axes' errors added up to more than the 3D bound: keys on the data (data_keys.h).
void key_frames_over(const Marker& marker, const Run& run, std::vector<MarkerKey>& keys) {
  const auto frames_over = [&](const std::vector<MarkerKey>& current) {
    std::vector<int> over;
    for (int f = run[0]; f <= run[1]; ++f) {
      if (distance_at(marker, current, f) > marker.bound) over.push_back(f);
    }
    return over;
  };
  fit::key_frames_over(keys, run[0], run[1], frames_over,
                       [&](int axis, int f) { return marker.data[axis][f]; });
}

// The slopes at x[at] of the natural cubic spline through (x[i], y[i]), x increasing: the
// second derivatives solve a tridiagonal system (zero at both ends), and the slope follows
// from the interval to the right of x[at] (or, at the last point, to its left).
double natural_spline_slope(const std::vector<double>& x, const std::vector<double>& y,
                            std::size_t at) {
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  std::vector<double> h(n - 1), second(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = x[i + 1] - x[i];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double diag = 2 * (h[i - 1] + h[i]) - h[i - 1] * c[i - 1];
    c[i] = h[i] / diag;
    const double rhs = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    d[i] = (rhs - h[i - 1] * d[i - 1]) / diag;
  }
  for (std::size_t i = n - 1; i-- > 1;) second[i] = d[i] - c[i] * second[i + 1];
  if (at + 1 < n) {
    return (y[at + 1] - y[at]) / h[at] - h[at] * (2 * second[at] + second[at + 1]) / 6;
  }
  return (y[at] - y[at - 1]) / h[at - 1] + h[at - 1] * (second[at - 1] + 2 * second[at]) / 6;
}

// The slopes at a gap's two edges of the natural cubic spline through the fitted curves at the
// seen frames either side of it, `context` frames each (fewer where a run is shorter). The
// spline's segment across the gap is the cubic Hermite curve with those slopes; they come from
// both sides, where a curve fitted to one side alone has the least support at its end (and a
// data key of key_frames_over a one-frame difference). The curves rather than the data: the
// jitter left out of them would only bend the fill (measured on ezc3d_Vicon and Eb015pr, RMS
// of the fill against the cut samples at 0.05 s gaps: 0.81 against 0.96 from the data).
std::array<std::array<double, 3>, 2> gap_slopes(const Run& before, const Run& after, int context,
                                                std::span<const MarkerKey> keys_before,
                                                std::span<const MarkerKey> keys_after) {
  std::vector<double> frames;
  for (int f = std::max(before[0], before[1] - context + 1); f <= before[1]; ++f) {
    frames.push_back(f);
  }
  const std::size_t edge = frames.size() - 1;
  for (int f = after[0]; f <= std::min(after[1], after[0] + context - 1); ++f) frames.push_back(f);
  std::array<std::array<double, 3>, 2> slopes{};
  std::array<std::vector<double>, 3> values;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::array<double, 3> p =
        evaluate_vector<3>(i <= edge ? keys_before : keys_after, frames[i]);
    for (int axis = 0; axis < 3; ++axis) values[axis].push_back(p[axis]);
  }
  for (int axis = 0; axis < 3; ++axis) {
    slopes[0][axis] = natural_spline_slope(frames, values[axis], edge);
    slopes[1][axis] = natural_spline_slope(frames, values[axis], edge + 1);
  }
  return slopes;
}

// One span: its runs' keys in order; each segment from one run's last key to the next run's
// first is the bridge across their gap.
MarkerSpan span_of(const Marker& marker, const std::vector<Run>& runs,
                   const SelectionOptions& selection, int context) {
  std::vector<std::vector<MarkerKey>> keys;
  for (const Run& run : runs) {
    keys.push_back(fit_run(marker, run, selection));
    key_frames_over(marker, run, keys.back());
  }
  // The bridges' ends: the keys either side of a gap leave and enter it with the spline's
  // slopes (a corner at such a key where they differ from the run's own), so the fit of the
  // seen frames is unchanged and the bound still holds there. The context is as wide as the
  // gap, at least 0.25 s.
  for (std::size_t r = 0; r + 1 < runs.size(); ++r) {
    const int gap = runs[r + 1][0] - runs[r][1] - 1;
    const auto slopes =
        gap_slopes(runs[r], runs[r + 1], std::max(context, gap), keys[r], keys[r + 1]);
    keys[r].back().out_slope = slopes[0];
    keys[r + 1].front().in_slope = slopes[1];
    if (keys[r].size() == 1 && r == 0) keys[r].back().in_slope = slopes[0];
    if (keys[r + 1].size() == 1 && r + 2 == runs.size()) keys[r + 1].front().out_slope = slopes[1];
  }
  MarkerSpan span;
  span.first = runs.front()[0];
  span.last = runs.back()[1];
  for (std::vector<MarkerKey>& run : keys) {
    span.keys.insert(span.keys.end(), run.begin(), run.end());
  }
  return span;
}

SelectionOptions marker_selection(const ClipFitState& state) {
  SelectionOptions selection = selection_options(state.result.target, state.settings);
  selection.weighted = false;  // shared slopes per axis: handles at a third
  const bool automatic = !state.settings.bounds.marker;
  selection.key_penalty =
      automatic ? kTuning.key_penalty * noise_penalty_scale(state.settings.automatic) : 0.0;
  selection.estimate_band = automatic ? kTuning.estimate_band : 0.0;
  return selection;
}

}  // namespace

MarkerFit fit_markers(const ClipFitState& state) {
  const Clip& target = state.result.target;
  const int count = target.markers.count();
  const int max_gap = state.settings.gaps.max_frames_at(target.frame_time);
  const SelectionOptions selection = marker_selection(state);
  const int context = std::max(4, static_cast<int>(std::lround(0.25 / target.frame_time)));
  MarkerFit fit;
  fit.keys.resize(count);
  fit.markers.resize(count);
  parallel_for(count, state.settings.threads, [&](int m) {
    const std::vector<Run> runs = seen_runs(target.marker_valid(m));
    const Marker marker = marker_of(state, m, runs);
    MarkerToleranceReport& report = fit.markers[m];
    report.tolerance = marker.bound;
    report.origin = marker.origin;
    report.jitter = marker.jitter;
    report.gaps = std::max(0, static_cast<int>(runs.size()) - 1);
    MarkerKeys& keys = fit.keys[m];
    keys.name = target.markers.names[m];
    for (const std::vector<Run>& span : spans_of(runs, max_gap)) {
      keys.spans.push_back(span_of(marker, span, selection, context));
      report.bridged += static_cast<int>(span.size()) - 1;
      for (std::size_t r = 1; r < span.size(); ++r) {
        report.filled_frames += span[r][0] - span[r - 1][1] - 1;
      }
    }
  });
  return fit;
}

}  // namespace keyfit::fit
