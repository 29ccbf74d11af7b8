#include "fit/key_selection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "fit/estimate_refinement.h"
#include "fit/key_edits.h"
#include "fit/still_spans.h"
#include "keyfit/fit/signal.h"
#include "numerics/small_dense.h"

namespace keyfit::fit {
namespace {

// Least squares of one segment [a, b] with free ends and handles at a third; true when every
// frame is within `limit`.
bool free_segment_fits(std::span<const double> data, int a, int b, double limit) {
  const int n = b - a + 1;
  if (n <= 4) return true;  // four unknowns meet four frames exactly
  numerics::SmallMatrix<4> m{};
  numerics::SmallVector<4> r{};
  const double d = b - a;
  // Centred on the segment's mean for conditioning.
  double mean = 0;
  for (int f = a; f <= b; ++f) mean += data[f];
  mean /= n;
  for (int f = a; f <= b; ++f) {
    const auto h = hermite_basis((f - a) / d);
    const double y = data[f] - mean;
    for (int p = 0; p < 4; ++p) {
      r[p] += h[p] * y;
      for (int q = p; q < 4; ++q) m[p][q] += h[p] * h[q];
    }
  }
  const numerics::SmallVector<4> x = numerics::cholesky_solve<4>(m, r, 1e-18);
  for (int f = a; f <= b; ++f) {
    const auto h = hermite_basis((f - a) / d);
    const double y = h[0] * x[0] + h[1] * x[1] + h[2] * x[2] + h[3] * x[3];
    if (std::abs(y - (data[f] - mean)) > limit) return false;
  }
  return true;
}

bool group_segment_fits(std::span<const ChannelTarget> channels, int a, int b, double margin) {
  for (const ChannelTarget& channel : channels) {
    if (!free_segment_fits(channel.data, a, b, margin * channel.tolerance)) return false;
  }
  return true;
}

// The farthest end in (a, limit] that the group fits from a: exponential, then binary search.
int farthest_reach(std::span<const ChannelTarget> channels, int a, int limit, double margin) {
  int good = a + 1;
  int step = 2;
  int bad = -1;
  while (good < limit) {
    const int probe = std::min(limit, a + step);
    if (group_segment_fits(channels, a, probe, margin)) {
      good = probe;
      step *= 2;
    } else {
      bad = probe;
      break;
    }
  }
  if (bad < 0) return good;
  while (bad - good > 1) {
    const int middle = (good + bad) / 2;
    if (group_segment_fits(channels, a, middle, margin))
      good = middle;
    else
      bad = middle;
  }
  return good;
}

// Key frames at about `spacing` frames between consecutive mandatory ones (holds stay one
// segment).
std::vector<int> evenly_spaced(const std::vector<int>& mandatory, double spacing,
                               const auto& is_hold_segment) {
  std::vector<int> frames = {0};
  for (std::size_t m = 0; m + 1 < mandatory.size(); ++m) {
    const int a = mandatory[m];
    const int b = mandatory[m + 1];
    const int pieces =
        is_hold_segment(a, b) ? 1 : std::max(1, static_cast<int>(std::lround((b - a) / spacing)));
    for (int i = 1; i <= pieces; ++i) {
      frames.push_back(a + static_cast<int>(std::lround(double(b - a) * i / pieces)));
    }
  }
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

// With noise-driven keys the start is statistical: keys evenly spaced between the mandatory
// ones, at the spacing with the lowest Mallows' Cp (the squared residual in noise variances
// plus 2 per unknown, a value and a slope per key and channel), which estimates the error
// against the motion without the noise. A tolerance-driven start would put keys at the
// largest noise samples instead.
std::vector<int> lowest_cp_frames(std::span<const ChannelTarget> channels,
                                  const std::vector<int>& mandatory, const auto& is_hold_segment) {
  double lowest = std::numeric_limits<double>::infinity();
  std::vector<int> best;
  for (double spacing : {4.0, 6.0, 8.0, 11.0, 16.0, 22.0, 32.0, 45.0, 64.0}) {
    GroupFit trial = zero_fit(evenly_spaced(mandatory, spacing, is_hold_segment), channels.size());
    const int n = trial.layout.key_count();
    refit(channels, trial, 0, n - 1, false);
    const double cp = scaled_residual(channels, trial) + 4.0 * n * noisy_channels(channels);
    if (cp < lowest) {
      lowest = cp;
      best = std::move(trial.layout.frames);
    }
  }
  return best;
}

// Greedy: each segment as long as a free-ended fit allows. For segments with free ends this
// gives the fewest keys; the coupling of neighbours is restored by the refits after.
std::vector<int> greedy_frames(std::span<const ChannelTarget> channels,
                               const std::vector<int>& mandatory, double margin,
                               const auto& is_hold_segment) {
  std::vector<int> frames = {0};
  for (std::size_t m = 0; m + 1 < mandatory.size(); ++m) {
    const int limit = mandatory[m + 1];
    int a = mandatory[m];
    if (is_hold_segment(a, limit)) {
      frames.push_back(limit);
      continue;
    }
    while (a < limit) {
      a = farthest_reach(channels, a, limit, margin);
      frames.push_back(a);
    }
  }
  return frames;
}

GroupFit fit_group_with_holds(std::span<const ChannelTarget> channels, int frame_count,
                              const SelectionOptions& options,
                              const std::vector<std::array<int, 2>>& spans) {
  if (frame_count == 1) {
    GroupFit fit = zero_fit({0}, channels.size());
    refit(channels, fit, 0, 0, false);
    return fit;
  }

  // Keys the data asks for: the ends, both sides of every jump, the ends of holds, corners.
  std::vector<int> mandatory = {0, frame_count - 1};
  for (const ChannelTarget& channel : channels) {
    for (int jump : find_jumps(channel.data, 4.0, channel.jitter, 2 * channel.tolerance)) {
      mandatory.push_back(jump);
      mandatory.push_back(jump + 1);
    }
  }
  for (const auto& span : spans) {
    mandatory.push_back(span[0]);
    mandatory.push_back(span[1]);
  }
  // Corners of each channel (outside holds, whose keys are flat anyway): a key there, with
  // separate in and out slopes for that channel only.
  std::vector<std::vector<int>> corners(channels.size());
  if (options.corner_window > 0) {
    for (std::size_t c = 0; c < channels.size(); ++c) {
      for (int frame : find_corners(channels[c].data, channels[c].jitter, channels[c].tolerance,
                                    options.corner_window)) {
        const bool in_hold = std::any_of(spans.begin(), spans.end(), [&](const auto& span) {
          return span[0] <= frame && frame <= span[1];
        });
        if (in_hold) continue;
        corners[c].push_back(frame);
        mandatory.push_back(frame);
      }
    }
  }
  std::sort(mandatory.begin(), mandatory.end());
  mandatory.erase(std::unique(mandatory.begin(), mandatory.end()), mandatory.end());
  auto is_hold_segment = [&](int a, int b) {
    return std::any_of(spans.begin(), spans.end(),
                       [&](const auto& span) { return span[0] == a && span[1] == b; });
  };

  const bool statistical = options.key_penalty > 0 && noisy_channels(channels) > 0;
  const double removal_penalty = statistical ? options.key_penalty * noisy_channels(channels) : 0.0;
  GroupFit fit = zero_fit(
      statistical ? lowest_cp_frames(channels, mandatory, is_hold_segment)
                  : greedy_frames(channels, mandatory, options.greedy_margin, is_hold_segment),
      channels.size());
  KeyLayout& layout = fit.layout;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    for (int frame : corners[c]) {
      const auto at = std::lower_bound(layout.frames.begin(), layout.frames.end(), frame);
      fit.values[c].corner[at - layout.frames.begin()] = 1;
    }
  }
  for (const auto& span : spans) {
    const int a =
        static_cast<int>(std::lower_bound(layout.frames.begin(), layout.frames.end(), span[0]) -
                         layout.frames.begin());
    const int b = a + 1;
    fit.hold[a] = fit.hold[b] = 1;
    fit.still[a] = 1;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const auto data = channels[c].data.subspan(span[0], span[1] - span[0] + 1);
      // The mean, moved as little as needed to keep every sample within the tolerance (the
      // span's range is at most 1.8 tolerances, so there is room).
      const auto [lo, hi] = std::minmax_element(data.begin(), data.end());
      double mean = 0;
      for (double x : data) mean += x;
      mean /= static_cast<double>(data.size());
      const double tolerance = channels[c].tolerance;
      fit.values[c].value[a] = fit.values[c].value[b] =
          std::clamp(mean, std::min(*hi - tolerance, 0.5 * (*lo + *hi)),
                     std::max(*lo + tolerance, 0.5 * (*lo + *hi)));
    }
  }
  refit(channels, fit, 0, layout.key_count() - 1, false);
  insert_until_within(channels, fit);

  // Remove keys where a local refit keeps the bound, in passes until none goes. When the keys
  // are refined against the estimate after (refine_to_estimate, which removes keys itself),
  // one pass is enough: on cmu_131 with known noise, four end within 0.1% in error and keys,
  // at twice the cost.
  const int passes = statistical && options.estimate_band > 0 ? 1 : 4;
  for (int pass = 0; pass < passes; ++pass) {
    if (!removal_pass(channels, fit, mandatory, options, removal_penalty)) break;
  }
  // A last global refit lowers the squared error; it is kept only if the bound still holds.
  GroupFit global = fit;
  refit(channels, global, 0, layout.key_count() - 1, false);
  if (worst_ratio(channels, global, 0, layout.key_count() - 1) <= 1.0) fit = std::move(global);
  limit_overshoot(channels, fit);
  fit.mandatory = std::move(mandatory);
  return fit;
}

// Keys chosen against the data (fit_group without the estimate refinement).
GroupFit select_keys(std::span<const ChannelTarget> channels, int frame_count,
                     const SelectionOptions& options,
                     const std::vector<std::array<int, 2>>* still_regions) {
  auto spans = still_spans(channels, frame_count, options.min_hold_frames, options.mean_window);
  if (still_regions) {
    // Only the parts of the group's still spans where the wider set of channels is still too.
    std::vector<std::array<int, 2>> within;
    for (const auto& span : spans) {
      for (const auto& region : *still_regions) {
        const int first = std::max(span[0], region[0]);
        const int last = std::min(span[1], region[1]);
        if (last - first + 1 >= options.min_hold_frames) within.push_back({first, last});
      }
    }
    spans = std::move(within);
  }
  if (options.key_penalty <= 0 || spans.empty()) {
    return fit_group_with_holds(channels, frame_count, options, spans);
  }
  // With noise-driven keys a hold is model selection too: it is kept when the curve fitted
  // without holds explains its span better than the hold's mean by no more than the penalty
  // of the keys that curve spends inside it, plus one for the freedom of its segment's shape
  // (in noise variances, per noisy channel). Slow motion hiding in the noise then stays motion
  // where the free curve needs it. Measured with known noise: a still span under 0.5 deg
  // noise stays exactly flat over 93% of its frames (at 4 plus 2 per key: 56%, with cmu_131's
  // slow motion flattened less).
  const GroupFit free = fit_group_with_holds(channels, frame_count, options, {});
  const KeyLayout& layout = free.layout;
  std::vector<double> curve(frame_count);
  std::vector<double> scaled_gain(spans.size(), 0.0);  // hold's residual minus the free curve's
  for (std::size_t c = 0; c < channels.size(); ++c) {
    evaluate_layout(layout, free.values[c], 0, layout.key_count() - 1, curve);
    for (std::size_t i = 0; i < spans.size(); ++i) {
      const auto data = channels[c].data.subspan(spans[i][0], spans[i][1] - spans[i][0] + 1);
      double mean = 0;
      for (double x : data) mean += x;
      mean /= static_cast<double>(data.size());
      double gain = 0;
      for (int f = spans[i][0]; f <= spans[i][1]; ++f) {
        const double x = channels[c].data[f];
        gain += (x - mean) * (x - mean) - (x - curve[f]) * (x - curve[f]);
      }
      scaled_gain[i] += gain * noise_weight(channels[c]);
    }
  }
  std::vector<std::array<int, 2>> kept;
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const auto first = std::upper_bound(layout.frames.begin(), layout.frames.end(), spans[i][0]);
    const auto last = std::lower_bound(layout.frames.begin(), layout.frames.end(), spans[i][1]);
    const double inner_keys = static_cast<double>(std::max<std::ptrdiff_t>(0, last - first));
    const double allowed = options.key_penalty * noisy_channels(channels) * (1.0 + inner_keys);
    if (scaled_gain[i] <= allowed) kept.push_back(spans[i]);
  }
  if (kept.empty()) return free;
  return fit_group_with_holds(channels, frame_count, options, kept);
}

}  // namespace

GroupFit fit_group(std::span<const ChannelTarget> channels, int frame_count,
                   const SelectionOptions& options,
                   const std::vector<std::array<int, 2>>* still_regions) {
  GroupFit fit = select_keys(channels, frame_count, options, still_regions);
  if (options.estimate_band > 0 && options.key_penalty > 0 && noisy_channels(channels) > 0 &&
      frame_count > 1) {
    refine_to_estimate(channels, fit, options);
  }
  return fit;
}

}  // namespace keyfit::fit
