#include "fit/key_selection.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "keyfit/fit/signal.h"

namespace keyfit::fit {
namespace {

// Least squares of one segment [a, b] with free ends and handles at a third; true when every
// frame is within `limit`.
bool free_segment_fits(std::span<const double> data, int a, int b, double limit) {
  const int n = b - a + 1;
  if (n <= 4) return true;  // four unknowns meet four frames exactly
  double m[4][4] = {};
  double r[4] = {};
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
  // Cholesky of the 4x4 normal matrix.
  double l[4][4] = {};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = m[j][i];
      for (int k = 0; k < j; ++k) sum -= l[i][k] * l[j][k];
      if (i == j) {
        l[i][i] = std::sqrt(std::max(sum, 1e-18));
      } else {
        l[i][j] = sum / l[j][j];
      }
    }
  }
  double x[4];
  for (int i = 0; i < 4; ++i) {
    double sum = r[i];
    for (int k = 0; k < i; ++k) sum -= l[i][k] * x[k];
    x[i] = sum / l[i][i];
  }
  for (int i = 3; i >= 0; --i) {
    double sum = x[i];
    for (int k = i + 1; k < 4; ++k) sum -= l[k][i] * x[k];
    x[i] = sum / l[i][i];
  }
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

// Still spans of every channel: [first, last] pairs, at least min_frames long, where each
// channel stays within 90% of its tolerance of one value.
std::vector<std::array<int, 2>> still_spans(std::span<const ChannelTarget> channels, int frames,
                                            int min_frames) {
  std::vector<std::array<int, 2>> spans;
  int start = 0;
  while (start < frames) {
    int end = start;  // extend while every channel's range stays within 1.8 tolerances
    std::vector<double> lo(channels.size());
    std::vector<double> hi(channels.size());
    for (std::size_t c = 0; c < channels.size(); ++c) lo[c] = hi[c] = channels[c].data[start];
    while (end + 1 < frames) {
      bool still = true;
      for (std::size_t c = 0; c < channels.size() && still; ++c) {
        const double v = channels[c].data[end + 1];
        still = std::max(hi[c], v) - std::min(lo[c], v) <= 1.8 * channels[c].tolerance;
      }
      if (!still) break;
      ++end;
      for (std::size_t c = 0; c < channels.size(); ++c) {
        lo[c] = std::min(lo[c], channels[c].data[end]);
        hi[c] = std::max(hi[c], channels[c].data[end]);
      }
    }
    if (end - start + 1 >= min_frames) {
      spans.push_back({start, end});
      start = end + 1;
    } else {
      ++start;
    }
  }
  return spans;
}

// Solves every channel over keys [first, last], keeping holds and the window's ends fixed when
// `fix_ends`.
void refit(std::span<const ChannelTarget> channels, GroupFit& fit, int first, int last,
           bool fix_ends) {
  FixedKeys fixed;
  fixed.fixed = fit.hold;
  if (fix_ends) {
    fixed.fixed[first] = 1;
    fixed.fixed[last] = 1;
  }
  for (std::size_t c = 0; c < channels.size(); ++c) {
    solve_values(channels[c].data, fit.layout, channels[c].slope_prior, fixed, first, last,
                 fit.values[c]);
  }
}

void insert_key(GroupFit& fit, int position, int frame) {
  auto& layout = fit.layout;
  layout.frames.insert(layout.frames.begin() + position, frame);
  layout.corner.insert(layout.corner.begin() + position, 0);
  fit.hold.insert(fit.hold.begin() + position, 0);
  for (KeyValues& values : fit.values) {
    const double v = values.value[std::max(0, position - 1)];
    values.value.insert(values.value.begin() + position, v);
    values.slope_in.insert(values.slope_in.begin() + position, 0.0);
    values.slope_out.insert(values.slope_out.begin() + position, 0.0);
  }
  layout.set_uniform_handles();
}

void erase_key(GroupFit& fit, int position) {
  auto& layout = fit.layout;
  layout.frames.erase(layout.frames.begin() + position);
  layout.corner.erase(layout.corner.begin() + position);
  fit.hold.erase(fit.hold.begin() + position);
  for (KeyValues& values : fit.values) {
    values.value.erase(values.value.begin() + position);
    values.slope_in.erase(values.slope_in.begin() + position);
    values.slope_out.erase(values.slope_out.begin() + position);
  }
  layout.set_uniform_handles();
}

}  // namespace

double worst_ratio(std::span<const ChannelTarget> channels, const GroupFit& fit, int first_key,
                   int last_key, int* worst_frame) {
  const int base = fit.layout.frames[first_key];
  std::vector<double> curve(fit.layout.frames[last_key] - base + 1);
  double worst = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    evaluate_layout(fit.layout, fit.values[c], first_key, last_key, curve);
    const double tolerance = channels[c].tolerance;
    for (std::size_t i = 0; i < curve.size(); ++i) {
      const double error = std::abs(curve[i] - channels[c].data[base + i]);
      const double ratio = tolerance > 0 ? error / tolerance : (error > 0 ? 1e300 : 0.0);
      if (ratio > worst) {
        worst = ratio;
        if (worst_frame) *worst_frame = base + static_cast<int>(i);
      }
    }
  }
  return worst;
}

GroupFit fit_group(std::span<const ChannelTarget> channels, int frame_count,
                   const SelectionOptions& options) {
  GroupFit fit;
  fit.values.resize(channels.size());
  KeyLayout& layout = fit.layout;
  if (frame_count == 1) {
    layout.frames = {0};
    layout.set_uniform_handles();
    fit.hold = {0};
    refit(channels, fit, 0, 0, false);
    return fit;
  }

  // Keys the data asks for: the ends, both sides of every jump, and the ends of holds.
  std::vector<int> mandatory = {0, frame_count - 1};
  for (const ChannelTarget& channel : channels) {
    for (int jump : find_jumps(channel.data, 4.0, channel.jitter, 2 * channel.tolerance)) {
      mandatory.push_back(jump);
      mandatory.push_back(jump + 1);
    }
  }
  const auto spans = still_spans(channels, frame_count, options.min_hold_frames);
  for (const auto& span : spans) {
    mandatory.push_back(span[0]);
    mandatory.push_back(span[1]);
  }
  std::sort(mandatory.begin(), mandatory.end());
  mandatory.erase(std::unique(mandatory.begin(), mandatory.end()), mandatory.end());
  auto is_hold_segment = [&](int a, int b) {
    return std::any_of(spans.begin(), spans.end(),
                       [&](const auto& span) { return span[0] == a && span[1] == b; });
  };

  // Greedy: each segment as long as a free-ended fit allows. For segments with free ends this
  // gives the fewest keys; the coupling of neighbours is restored by the refits below.
  layout.frames = {0};
  for (std::size_t m = 0; m + 1 < mandatory.size(); ++m) {
    const int limit = mandatory[m + 1];
    int a = mandatory[m];
    if (is_hold_segment(a, limit)) {
      layout.frames.push_back(limit);
      continue;
    }
    while (a < limit) {
      a = farthest_reach(channels, a, limit, options.greedy_margin);
      layout.frames.push_back(a);
    }
  }
  layout.set_uniform_handles();
  const int keys = layout.key_count();
  fit.hold.assign(keys, 0);
  for (KeyValues& values : fit.values) {
    values.value.assign(keys, 0.0);
    values.slope_in.assign(keys, 0.0);
    values.slope_out.assign(keys, 0.0);
  }
  for (const auto& span : spans) {
    const int a =
        static_cast<int>(std::lower_bound(layout.frames.begin(), layout.frames.end(), span[0]) -
                         layout.frames.begin());
    const int b = a + 1;
    fit.hold[a] = fit.hold[b] = 1;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const auto data = channels[c].data.subspan(span[0], span[1] - span[0] + 1);
      const auto [lo, hi] = std::minmax_element(data.begin(), data.end());
      fit.values[c].value[a] = fit.values[c].value[b] = 0.5 * (*lo + *hi);
    }
  }
  refit(channels, fit, 0, layout.key_count() - 1, false);

  // Insert keys at the worst frame of each segment that breaks the bound, refit, repeat.
  for (int round = 0; round < 10000; ++round) {
    std::vector<int> inserts;
    for (int k = 0; k + 1 < layout.key_count(); ++k) {
      int frame = -1;
      if (worst_ratio(channels, fit, k, k + 1, &frame) <= 1.0) continue;
      const int a = layout.frames[k];
      const int b = layout.frames[k + 1];
      if (b - a < 2) continue;  // both frames are keys already: nothing to insert
      if (frame <= a || frame >= b) frame = (a + b) / 2;
      inserts.push_back(frame);
    }
    if (inserts.empty()) break;
    for (int frame : inserts) {
      const int position =
          static_cast<int>(std::lower_bound(layout.frames.begin(), layout.frames.end(), frame) -
                           layout.frames.begin());
      insert_key(fit, position, frame);
    }
    refit(channels, fit, 0, layout.key_count() - 1, false);
  }

  // Remove keys one at a time where a local refit keeps the bound.
  for (int pass = 0; pass < 4; ++pass) {
    bool removed = false;
    for (int k = 1; k + 1 < layout.key_count(); ++k) {
      if (fit.hold[k] || std::binary_search(mandatory.begin(), mandatory.end(), layout.frames[k])) {
        continue;
      }
      GroupFit trial = fit;
      erase_key(trial, k);
      const int first = std::max(0, k - 2);
      const int last = std::min(trial.layout.key_count() - 1, k + 1);
      refit(channels, trial, first, last, true);
      if (worst_ratio(channels, trial, first, last) <= 1.0) {
        fit = std::move(trial);
        removed = true;
        --k;
      }
    }
    if (!removed) break;
  }
  // A last global refit lowers the squared error; it is kept only if the bound still holds.
  GroupFit global = fit;
  refit(channels, global, 0, layout.key_count() - 1, false);
  if (worst_ratio(channels, global, 0, layout.key_count() - 1) <= 1.0) fit = std::move(global);
  return fit;
}

}  // namespace keyfit::fit
