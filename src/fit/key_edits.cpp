#include "fit/key_edits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace keyfit::fit {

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

namespace {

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

}  // namespace

// The largest error over tolerance of the group at frames frames[first_key]..frames[last_key].
double worst_ratio(std::span<const ChannelTarget> channels, const GroupFit& fit, int first_key,
                   int last_key, int* worst_frame) {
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

namespace {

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

}  // namespace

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
void limit_overshoot(std::span<const ChannelTarget> channels, GroupFit& fit,
                     std::span<const ChannelTarget> data) {
  if (data.empty()) data = channels;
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
            const double x = data[c].data[f] - held;
            data_swing = std::max(data_swing, gap > 0 ? x : (gap < 0 ? -x : std::abs(x)));
          }
          if (data_swing > data[c].tolerance) continue;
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

}  // namespace keyfit::fit
