#include "fit/key_selection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "fit/still_spans.h"
#include "keyfit/fit/signal.h"
#include "keyfit/fit/smoothing.h"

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

// Solves every channel over keys [first, last], keeping holds and the window's ends fixed when
// `fix_ends`.
void refit(std::span<const ChannelTarget> channels, GroupFit& fit, int first, int last,
           bool fix_ends) {
  FixedKeys fixed;
  fixed.fixed = fit.hold;
  for (std::size_t k = 0; k < fit.pinned.size(); ++k) fixed.fixed[k] |= fit.pinned[k];
  if (fix_ends) {
    fixed.fixed[first] = 1;
    fixed.fixed[last] = 1;
  }
  for (std::size_t c = 0; c < channels.size(); ++c) {
    solve_values(channels[c].data, fit.layout, channels[c].slope_prior, fixed, first, last,
                 fit.values[c]);
  }
}

// A segment's time handles and cached parameters (KeyLayout keeps them per segment).
struct Segment {
  double out_handle = 0.0;
  double in_handle = 0.0;
  std::vector<double> parameters;
  unsigned char still = 0;
};

Segment segment_of(const GroupFit& fit, int k) {
  const KeyLayout& layout = fit.layout;
  return {layout.out_handle[k], layout.in_handle[k], layout.parameters[k], fit.still[k]};
}

// Appends key k of `source` (frame, flags and every channel's values) to `fit`.
void append_key(GroupFit& fit, const GroupFit& source, int k) {
  fit.layout.frames.push_back(source.layout.frames[k]);
  fit.hold.push_back(source.hold[k]);
  fit.pinned.push_back(source.pinned[k]);
  fit.values.resize(source.values.size());
  for (std::size_t c = 0; c < source.values.size(); ++c) {
    fit.values[c].value.push_back(source.values[c].value[k]);
    fit.values[c].slope_in.push_back(source.values[c].slope_in[k]);
    fit.values[c].slope_out.push_back(source.values[c].slope_out[k]);
    fit.values[c].corner.push_back(source.values[c].is_corner(k));
  }
}

void append_segment(GroupFit& fit, Segment segment) {
  fit.layout.out_handle.push_back(segment.out_handle);
  fit.layout.in_handle.push_back(segment.in_handle);
  fit.layout.parameters.push_back(std::move(segment.parameters));
  fit.still.push_back(segment.still);
}

// Copies the values of key `from` of `source` over key `to` of `fit`.
void copy_values(GroupFit& fit, int to, const GroupFit& source, int from) {
  for (std::size_t c = 0; c < fit.values.size(); ++c) {
    fit.values[c].value[to] = source.values[c].value[from];
    fit.values[c].slope_in[to] = source.values[c].slope_in[from];
    fit.values[c].slope_out[to] = source.values[c].slope_out[from];
  }
}

// Adds keys at `frames` (sorted; frames that are keys already are skipped) in one merge. A new
// key starts with the value of the key before it; the segments it splits get handles at a
// third of their interval, the others keep theirs (refined in weighted mode).
void insert_at(GroupFit& fit, const std::vector<int>& frames) {
  GroupFit merged;
  const int keys = fit.layout.key_count();
  merged.values.resize(fit.values.size());
  std::size_t next = 0;
  for (int k = 0; k < keys; ++k) {
    append_key(merged, fit, k);
    if (k + 1 == keys) break;
    const int a = fit.layout.frames[k];
    const int b = fit.layout.frames[k + 1];
    while (next < frames.size() && frames[next] <= a) ++next;
    if (next == frames.size() || frames[next] >= b) {
      append_segment(merged, segment_of(fit, k));
      continue;
    }
    for (; next < frames.size() && frames[next] < b; ++next) {
      const int frame = frames[next];
      if (frame == merged.layout.frames.back()) continue;
      const double interval = frame - merged.layout.frames.back();
      append_segment(merged, {interval, interval, {}, 0});
      append_key(merged, fit, k);
      merged.layout.frames.back() = frame;
      merged.hold.back() = 0;
      merged.pinned.back() = 0;
      for (KeyValues& values : merged.values) {
        values.slope_in.back() = values.slope_out.back() = 0;
        values.corner.back() = 0;
      }
    }
    const double interval = b - merged.layout.frames.back();
    append_segment(merged, {interval, interval, {}, 0});
  }
  fit = std::move(merged);
}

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

// The largest error over tolerance of the group at frames frames[first_key]..frames[last_key].
double worst_ratio(std::span<const ChannelTarget> channels, const GroupFit& fit, int first_key,
                   int last_key, int* worst_frame = nullptr) {
  const int base = fit.layout.frames[first_key];
  thread_local std::vector<double> curve;  // worst_ratio runs for every trial of a removal
  curve.resize(fit.layout.frames[last_key] - base + 1);
  double worst = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    evaluate_layout(fit.layout, fit.values[c], first_key, last_key, curve);
    const double tolerance = channels[c].tolerance;
    const std::span<const double> reference =
        channels[c].bound_data.empty() ? channels[c].data : channels[c].bound_data;
    for (std::size_t i = 0; i < curve.size(); ++i) {
      const double error = std::abs(curve[i] - reference[base + i]);
      const double ratio = tolerance > 0 ? error / tolerance : (error > 0 ? 1e300 : 0.0);
      if (ratio > worst) {
        worst = ratio;
        if (worst_frame) *worst_frame = base + static_cast<int>(i);
      }
    }
  }
  return worst;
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

// The weight of a channel's squared residual in the noise-driven tests: one over its noise
// variance. A channel whose jitter is below the floor of its automatic tolerance is clean at
// the file's precision: nothing there is noise to tell motion from, so it weighs nothing.
double noise_weight(const ChannelTarget& channel) {
  if (!channel.noisy || !(channel.jitter > 0)) return 0.0;
  return 1.0 / (channel.jitter * channel.jitter);
}

// The number of channels that the noise-driven tests weigh.
double noisy_channels(std::span<const ChannelTarget> channels) {
  return static_cast<double>(std::count_if(channels.begin(), channels.end(),
                                           [](const ChannelTarget& c) { return c.noisy; }));
}

// The group's squared residual over the window in noise variances: a chi-square with a degree
// of freedom per frame where the curve is right.
double scaled_residual(std::span<const ChannelTarget> channels, const GroupFit& fit) {
  const int last = fit.layout.key_count() - 1;
  const int base = fit.layout.frames[0];
  std::vector<double> curve(fit.layout.frames[last] - base + 1);
  double sum = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    evaluate_layout(fit.layout, fit.values[c], 0, last, curve);
    double channel_sum = 0;
    for (std::size_t i = 0; i < curve.size(); ++i) {
      const double r = channels[c].data[base + i] - curve[i];
      channel_sum += r * r;
    }
    sum += channel_sum * noise_weight(channels[c]);
  }
  return sum;
}

// Removes key `position` from a (small) fit: its two segments merge into one with handles at a
// third of the merged interval.
void erase_key(GroupFit& fit, int position) {
  auto erase = [position](auto& v, int at) { v.erase(v.begin() + at); };
  KeyLayout& layout = fit.layout;
  erase(layout.frames, position);
  erase(fit.hold, position);
  erase(fit.pinned, position);
  for (KeyValues& values : fit.values) {
    erase(values.value, position);
    erase(values.slope_in, position);
    erase(values.slope_out, position);
    if (!values.corner.empty()) erase(values.corner, position);
  }
  erase(layout.out_handle, position);
  erase(layout.in_handle, position);
  erase(layout.parameters, position);
  erase(fit.still, position);
  const int merged = position - 1;
  layout.out_handle[merged] = layout.in_handle[merged] =
      layout.frames[merged + 1] - layout.frames[merged];
  layout.parameters[merged].clear();
  fit.still[merged] = 0;
}

// One pass of key removal, left to right. A key that is neither mandatory nor a hold goes when
// a refit of its window (two keys either side, the window's ends fixed) keeps the bound; in
// weighted mode a few time-handle shapes of the merged segment are tried. Each trial works on
// a copy of its window and kept keys are appended to a new fit, so a pass costs linear time
// in the clip's length. True when a key was removed.
bool removal_pass(std::span<const ChannelTarget> channels, GroupFit& fit,
                  const std::vector<int>& mandatory, const SelectionOptions& options,
                  double penalty) {
  const int keys = fit.layout.key_count();
  if (keys < 3) return false;
  GroupFit kept;
  kept.values.resize(fit.values.size());
  append_key(kept, fit, 0);
  Segment pending = segment_of(fit, 0);  // from kept's last key to key k
  bool removed = false;
  for (int k = 1; k + 1 < keys; ++k) {
    const bool fixed =
        fit.hold[k] || std::binary_search(mandatory.begin(), mandatory.end(), fit.layout.frames[k]);
    if (!fixed) {
      GroupFit window;
      window.values.resize(fit.values.size());
      const int kept_last = kept.layout.key_count() - 1;
      const int position = kept_last >= 1 ? 2 : 1;  // of key k in the window
      if (position == 2) {
        append_key(window, kept, kept_last - 1);
        append_segment(window, segment_of(kept, kept_last - 1));
      }
      append_key(window, kept, kept_last);
      append_segment(window, pending);
      append_key(window, fit, k);
      for (int j = k; j < std::min(keys - 1, k + 2); ++j) {
        append_segment(window, segment_of(fit, j));
        append_key(window, fit, j + 1);
      }
      const double kept_residual = penalty > 0 ? scaled_residual(channels, window) : 0.0;
      erase_key(window, position);
      const int last = window.layout.key_count() - 1;
      refit(channels, window, 0, last, true);
      double ratio = worst_ratio(channels, window, 0, last);
      if (ratio > 1.0 && ratio < 2.0 && options.weighted) {
        // Free time handles reshape the merged segment; try a few shapes.
        const int merged = position - 1;
        KeyLayout& layout = window.layout;
        const double interval = layout.frames[merged + 1] - layout.frames[merged];
        for (const auto& shape : kHandleShapes) {
          layout.out_handle[merged] = shape[0] * interval;
          layout.in_handle[merged] = shape[1] * interval;
          layout.refresh_parameters(merged);
          refit(channels, window, 0, last, true);
          ratio = worst_ratio(channels, window, 0, last);
          if (ratio <= 1.0) break;
        }
      }
      // With noise-driven keys (penalty > 0), a key also stays where it explains more than the
      // penalty, in noise variances.
      if (ratio <= 1.0 && penalty > 0 &&
          scaled_residual(channels, window) - kept_residual > penalty) {
        ratio = 2.0;
      }
      if (ratio <= 1.0) {
        copy_values(kept, kept_last, window, position - 1);
        copy_values(fit, k + 1, window, position);
        pending = segment_of(window, position - 1);
        removed = true;
        continue;
      }
    }
    append_segment(kept, std::move(pending));
    append_key(kept, fit, k);
    pending = segment_of(fit, k);
  }
  append_segment(kept, std::move(pending));
  append_key(kept, fit, keys - 1);
  fit = std::move(kept);
  return removed;
}

// Entering and leaving a hold, the curve stays on the side of the hold's value that the data
// come from, unless the data themselves pass it by more than the tolerance. Where a segment
// next to a hold swings past, the slope of its other key is limited so that the segment is
// monotonic (with zero slope at the hold, a Hermite segment is monotonic in its parameter,
// hence in frames, when handle * slope / (hold - value) is within [0, 3]); the key is then
// pinned, the rest refitted, and keys are added where that broke the bound, until no segment
// next to a hold swings past.
void limit_overshoot(std::span<const ChannelTarget> channels, GroupFit& fit) {
  KeyLayout& layout = fit.layout;
  for (int round = 0; round < 50; ++round) {
    bool pinned = false;
    for (int k = 0; k + 1 < layout.key_count(); ++k) {
      if (!fit.still[k]) continue;
      for (const bool before : {true, false}) {
        const int segment = before ? k - 1 : k + 1;
        if (segment < 0 || segment + 1 >= layout.key_count() || fit.still[segment]) continue;
        const int hold = before ? k : k + 1;
        const int other = before ? k - 1 : k + 2;
        const double handle = before ? layout.out_handle[segment] : layout.in_handle[segment];
        for (std::size_t c = 0; c < channels.size(); ++c) {
          KeyValues& values = fit.values[c];
          const double held = values.value[hold];
          const double gap = held - values.value[other];  // the way the data come from
          double& slope = before ? values.slope_out[other] : values.slope_in[other];
          const bool swings = gap != 0 ? handle * slope / gap > 3.0 : slope != 0;
          if (!swings) continue;
          double data_swing = 0;  // how far the data pass the hold's value, the far way
          for (int f = layout.frames[segment]; f <= layout.frames[segment + 1]; ++f) {
            const double x = channels[c].data[f] - held;
            data_swing = std::max(data_swing, gap > 0 ? x : (gap < 0 ? -x : std::abs(x)));
          }
          if (data_swing > channels[c].tolerance) continue;
          slope = gap != 0 ? std::clamp(handle * slope / gap, 0.0, 3.0) * gap / handle : 0.0;
          if (!values.is_corner(other)) values.slope_in[other] = values.slope_out[other] = slope;
          fit.pinned[other] = 1;
          pinned = true;
        }
      }
    }
    if (!pinned) break;
    refit(channels, fit, 0, layout.key_count() - 1, false);
    insert_until_within(channels, fit);
  }
}

// A fit over `frames` (handles at a third) with every key's value, slope and flag zero, for
// `channels` channels.
GroupFit zero_fit(std::vector<int> frames, std::size_t channels) {
  GroupFit fit;
  fit.layout.frames = std::move(frames);
  fit.layout.set_uniform_handles();
  const int keys = fit.layout.key_count();
  fit.hold.assign(keys, 0);
  fit.pinned.assign(keys, 0);
  fit.still.assign(std::max(0, keys - 1), 0);
  fit.values.resize(channels);
  for (KeyValues& values : fit.values) {
    values.value.assign(keys, 0.0);
    values.slope_in.assign(keys, 0.0);
    values.slope_out.assign(keys, 0.0);
    values.corner.assign(keys, 0);
  }
  return fit;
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
void refine_to_estimate(std::span<const ChannelTarget> channels, GroupFit& fit,
                        const SelectionOptions& options) {
  const KeyLayout& layout = fit.layout;
  const int frames = layout.frames.back() + 1;
  std::vector<std::vector<double>> estimates(channels.size());
  std::vector<ChannelTarget> targets(channels.begin(), channels.end());
  std::vector<double> hold_curve(frames);
  const bool shared = channels.size() > 1;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const ChannelTarget& channel = channels[c];
    if (!channel.noisy || !(channel.jitter > 0)) continue;
    SmoothingBreaks breaks;
    breaks.jumps = find_jumps(channel.data, 4.0, channel.jitter, 2 * channel.tolerance);
    for (int k = 0; k < layout.key_count(); ++k) {
      if (fit.values[c].is_corner(k)) breaks.corners.push_back(layout.frames[k]);
    }
    Smoothed smoothed = smooth_by_cp(channel.data, channel.jitter, breaks);
    const double band =
        std::min(std::max(options.estimate_band * channel.jitter * std::sqrt(smoothed.dof / frames),
                          channel.band_floor),
                 0.5 * channel.tolerance);
    // 1e-9 below the tolerance: the band and the clamp then add up to it despite rounding.
    const double reach = shared ? 0.9 * channel.tolerance : (channel.tolerance - band) * (1 - 1e-9);
    std::vector<double>& estimate = estimates[c];
    estimate = std::move(smoothed.values);
    evaluate_layout(layout, fit.values[c], 0, layout.key_count() - 1, hold_curve);
    for (int k = 0; k + 1 < layout.key_count(); ++k) {
      if (!fit.still[k]) continue;
      for (int f = layout.frames[k]; f <= layout.frames[k + 1]; ++f) estimate[f] = hold_curve[f];
    }
    for (int f = 0; f < frames; ++f) {
      estimate[f] = std::clamp(estimate[f], channel.data[f] - reach, channel.data[f] + reach);
    }
    targets[c].data = estimate;
    if (shared) {
      targets[c].bound_data = channel.data;
    } else {
      targets[c].tolerance = band;
    }
  }
  std::vector<int> mandatory = std::move(fit.mandatory);
  refit(targets, fit, 0, layout.key_count() - 1, false);
  insert_until_within(targets, fit);
  for (int pass = 0; pass < 2 && !shared; ++pass) {  // 4 end the same on cmu_131
    if (!removal_pass(targets, fit, mandatory, options, 0.0)) break;
  }
  GroupFit global = fit;
  refit(targets, global, 0, layout.key_count() - 1, false);
  if (worst_ratio(targets, global, 0, layout.key_count() - 1) <= 1.0) fit = std::move(global);
  limit_overshoot(targets, fit);
  fit.mandatory = std::move(mandatory);
}

// Keys chosen against the data (fit_group without the estimate refinement).
GroupFit select_keys(std::span<const ChannelTarget> channels, int frame_count,
                     const SelectionOptions& options,
                     const std::vector<std::array<int, 2>>* still_regions);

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

namespace {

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

}  // namespace keyfit::fit
