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

// Still spans of every channel: [first, last] pairs, at least min_frames long. A span is
// still when the channel's smoothed signal stays within the smaller of its tolerance and
// three jitter deviations (with holds of a quarter second or more, slow motion near an
// extremum moves more than that, so it is not mistaken for a hold), and
// its raw samples stay within 90% of the tolerance of their mid-range, which the hold keys
// then take as their value.
std::vector<std::array<int, 2>> still_spans(std::span<const ChannelTarget> channels, int frames,
                                            int min_frames) {
  std::vector<std::vector<double>> smooth;
  const Kernel kernel = gaussian_kernel(2.0);
  for (const ChannelTarget& channel : channels) smooth.push_back(filter(kernel, channel.data));
  auto still = [&](int first, int last, double jitters) {
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const auto raw = channels[c].data.subspan(first, last - first + 1);
      const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
      if (*hi - *lo > 1.8 * channels[c].tolerance) return false;
      const auto [slo, shi] =
          std::minmax_element(smooth[c].begin() + first, smooth[c].begin() + last + 1);
      const double band = std::min(channels[c].tolerance, jitters * channels[c].jitter + 1e-12);
      if (*shi - *slo > band) return false;
    }
    return true;
  };
  std::vector<std::array<int, 2>> spans;
  int start = 0;
  while (start + min_frames <= frames) {
    if (!still(start, start + min_frames - 1, 3.0)) {
      ++start;
      continue;
    }
    // Once found, a hold extends while its smoothed signal stays within six deviations, so
    // that the drift of the smoothed noise over a long hold does not cut it in two.
    int end = start + min_frames - 1;
    while (end + 1 < frames && still(start, end + 1, 6.0)) ++end;
    spans.push_back({start, end});
    start = end + 1;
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

// Keeps the handles of untouched segments (refined in weighted mode); new segments get handles
// at a third of their interval.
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
  // Segment position - 1 splits into position - 1 and position.
  const int split = position - 1;
  layout.out_handle.insert(layout.out_handle.begin() + split, 0.0);
  layout.in_handle.insert(layout.in_handle.begin() + split, 0.0);
  layout.parameters.insert(layout.parameters.begin() + split, std::vector<double>());
  for (int k : {split, split + 1}) {
    layout.out_handle[k] = layout.in_handle[k] = layout.frames[k + 1] - layout.frames[k];
    layout.parameters[k].clear();
  }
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
  // Segments position - 1 and position merge into position - 1.
  const int merged = position - 1;
  layout.out_handle.erase(layout.out_handle.begin() + position);
  layout.in_handle.erase(layout.in_handle.begin() + position);
  layout.parameters.erase(layout.parameters.begin() + position);
  layout.out_handle[merged] = layout.in_handle[merged] =
      layout.frames[merged + 1] - layout.frames[merged];
  layout.parameters[merged].clear();
}

// Keys [first, last] of a fit and the segments between them, to put back after a trial.
struct WindowSnapshot {
  int first = 0;
  std::vector<int> frames;
  std::vector<unsigned char> corner, hold;
  std::vector<double> out_handle, in_handle;
  std::vector<std::vector<double>> parameters;
  std::vector<KeyValues> values;

  static WindowSnapshot take(const GroupFit& fit, int first, int last) {
    const KeyLayout& layout = fit.layout;
    auto keys = [&](const auto& v) { return std::vector(v.begin() + first, v.begin() + last + 1); };
    auto segments = [&](const auto& v) { return std::vector(v.begin() + first, v.begin() + last); };
    WindowSnapshot snapshot{first,
                            keys(layout.frames),
                            keys(layout.corner),
                            keys(fit.hold),
                            segments(layout.out_handle),
                            segments(layout.in_handle),
                            segments(layout.parameters),
                            {}};
    for (const KeyValues& v : fit.values) {
      snapshot.values.push_back({keys(v.value), keys(v.slope_in), keys(v.slope_out)});
    }
    return snapshot;
  }

  // Replaces the `keys_now` keys that stand at `first` now by the saved ones.
  void restore(GroupFit& fit, int keys_now) const {
    auto put_keys = [&](auto& v, const auto& saved) {
      v.erase(v.begin() + first, v.begin() + first + keys_now);
      v.insert(v.begin() + first, saved.begin(), saved.end());
    };
    auto put_segments = [&](auto& v, const auto& saved) {
      v.erase(v.begin() + first, v.begin() + first + keys_now - 1);
      v.insert(v.begin() + first, saved.begin(), saved.end());
    };
    KeyLayout& layout = fit.layout;
    put_keys(layout.frames, frames);
    put_keys(layout.corner, corner);
    put_keys(fit.hold, hold);
    put_segments(layout.out_handle, out_handle);
    put_segments(layout.in_handle, in_handle);
    put_segments(layout.parameters, parameters);
    for (std::size_t c = 0; c < fit.values.size(); ++c) {
      put_keys(fit.values[c].value, values[c].value);
      put_keys(fit.values[c].slope_in, values[c].slope_in);
      put_keys(fit.values[c].slope_out, values[c].slope_out);
    }
  }
};

// Time-handle shapes tried for a merged segment in weighted mode, as multiples of the
// interval (1, 1 is the third-of-interval handle); nearest to it first.
constexpr std::array<std::array<double, 2>, 8> kHandleShapes = {{{0.75, 0.75},
                                                                 {1.35, 1.35},
                                                                 {0.6, 1.3},
                                                                 {1.3, 0.6},
                                                                 {0.5, 0.5},
                                                                 {1.8, 1.8},
                                                                 {0.4, 1.8},
                                                                 {1.8, 0.4}}};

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

namespace {

void insert_at(GroupFit& fit, const std::vector<int>& frames) {
  for (int frame : frames) {
    const auto& keys = fit.layout.frames;
    const int position =
        static_cast<int>(std::lower_bound(keys.begin(), keys.end(), frame) - keys.begin());
    if (position < static_cast<int>(keys.size()) && keys[position] == frame) continue;
    insert_key(fit, position, frame);
  }
}

// Inserts a key at the worst frame of each segment that breaks the bound and refits, until
// none does. It ends: with a key at every frame the curve meets every sample.
void insert_until_within(std::span<const ChannelTarget> channels, GroupFit& fit) {
  const KeyLayout& layout = fit.layout;
  for (int round = 0; round < 100000; ++round) {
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
    insert_at(fit, inserts);
    refit(channels, fit, 0, layout.key_count() - 1, false);
  }
}

// Inserts keys where the residual is not noise: where its mean over a short window is further
// from zero than `bias_sigmas` standard errors of that mean. The fewest keys within a loose
// tolerance may cut corners of the motion; this puts back what the jitter cannot explain.
void insert_until_unbiased(std::span<const ChannelTarget> channels, GroupFit& fit,
                           const SelectionOptions& options) {
  const KeyLayout& layout = fit.layout;
  const int window = std::max(3, options.bias_window);
  std::vector<double> curve;
  for (int round = 0; round < 50; ++round) {
    const int frames = layout.frames.back() + 1;
    std::vector<double> worst(frames, 0.0);  // bias in standard errors, per frame
    curve.resize(frames);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      evaluate_layout(layout, fit.values[c], 0, layout.key_count() - 1, curve);
      const double jitter = channels[c].jitter;
      if (!(jitter > 0)) continue;
      const double standard_error = jitter / std::sqrt(static_cast<double>(window));
      double sum = 0;
      for (int f = 0; f < frames; ++f) {
        sum += channels[c].data[f] - curve[f];
        if (f >= window) sum -= channels[c].data[f - window] - curve[f - window];
        if (f + 1 >= window) {
          const int centre = f - window / 2;
          worst[centre] = std::max(worst[centre], std::abs(sum / window) / standard_error);
        }
      }
    }
    std::vector<int> inserts;
    for (int k = 0; k + 1 < layout.key_count(); ++k) {
      const int a = layout.frames[k];
      const int b = layout.frames[k + 1];
      if (b - a < 4 || fit.hold[k]) continue;
      const auto at = std::max_element(worst.begin() + a + 2, worst.begin() + b - 1);
      if (*at > options.bias_sigmas) inserts.push_back(static_cast<int>(at - worst.begin()));
    }
    if (inserts.empty()) break;
    insert_at(fit, inserts);
    refit(channels, fit, 0, layout.key_count() - 1, false);
    insert_until_within(channels, fit);
  }
}

GroupFit fit_group_with_margin(std::span<const ChannelTarget> channels, int frame_count,
                               const SelectionOptions& options, double margin) {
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
      a = farthest_reach(channels, a, limit, margin);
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

  insert_until_within(channels, fit);

  // Remove keys one at a time where a local refit keeps the bound.
  for (int pass = 0; pass < 4; ++pass) {
    bool removed = false;
    for (int k = 1; k + 1 < layout.key_count(); ++k) {
      if (fit.hold[k] || std::binary_search(mandatory.begin(), mandatory.end(), layout.frames[k])) {
        continue;
      }
      // Try in place; on failure the window [k - 2, k + 2] is put back as it was.
      const WindowSnapshot snapshot =
          WindowSnapshot::take(fit, std::max(0, k - 2), std::min(layout.key_count() - 1, k + 2));
      erase_key(fit, k);
      const int first = std::max(0, k - 2);
      const int last = std::min(layout.key_count() - 1, k + 1);
      refit(channels, fit, first, last, true);
      double ratio = worst_ratio(channels, fit, first, last);
      if (ratio > 1.0 && ratio < 2.0 && options.weighted) {
        // Free time handles reshape the merged segment; try a few shapes.
        const int merged = k - 1;
        const double interval = layout.frames[k] - layout.frames[merged];
        for (const auto& shape : kHandleShapes) {
          fit.layout.out_handle[merged] = shape[0] * interval;
          fit.layout.in_handle[merged] = shape[1] * interval;
          fit.layout.refresh_parameters(merged);
          refit(channels, fit, first, last, true);
          ratio = worst_ratio(channels, fit, first, last);
          if (ratio <= 1.0) break;
        }
      }
      if (ratio <= 1.0) {
        removed = true;
        --k;
      } else {
        snapshot.restore(fit, last - first + 1);
      }
    }
    if (!removed) break;
  }
  // A last global refit lowers the squared error; it is kept only if the bound still holds.
  GroupFit global = fit;
  refit(channels, global, 0, layout.key_count() - 1, false);
  if (worst_ratio(channels, global, 0, layout.key_count() - 1) <= 1.0) fit = std::move(global);
  if (options.bias_sigmas > 0) insert_until_unbiased(channels, fit, options);
  return fit;
}

}  // namespace

GroupFit fit_group(std::span<const ChannelTarget> channels, int frame_count,
                   const SelectionOptions& options) {
  return fit_group_with_margin(channels, frame_count, options, options.greedy_margin);
}

}  // namespace keyfit::fit
