#include "fit/key_edits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace keyfit::fit {

namespace {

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
double worst_ratio(std::span<const ChannelTarget> channels, const KeyTrack& fit, int first_key,
                   int last_key, int* worst_frame) {
  const int base = fit.frame(first_key);
  thread_local std::vector<double> curve;  // worst_ratio runs for every trial of a removal
  curve.resize(fit.frame(last_key) - base + 1);
  double worst = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    evaluate_layout(fit.layout(), fit.values(c), first_key, last_key, curve);
    const std::span<const double> reference =
        channels[c].bound_data.empty() ? channels[c].data : channels[c].bound_data;
    for (std::size_t i = 0; i < curve.size(); ++i) {
      const double tolerance = channels[c].tolerance_at(base + static_cast<int>(i));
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
void insert_until_within(std::span<const ChannelTarget> channels, KeyTrack& fit) {
  const KeyLayout& layout = fit.layout();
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
    fit.insert_keys(inserts);
    fit.refit(channels, 0, layout.key_count() - 1, false);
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
double scaled_residual(std::span<const ChannelTarget> channels, const KeyTrack& fit) {
  const int last = fit.key_count() - 1;
  const int base = fit.frame(0);
  std::vector<double> curve(fit.frame(last) - base + 1);
  double sum = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    evaluate_layout(fit.layout(), fit.values(c), 0, last, curve);
    double channel_sum = 0;
    for (std::size_t i = 0; i < curve.size(); ++i) {
      const double r = channels[c].data[base + i] - curve[i];
      channel_sum += r * r;
    }
    sum += channel_sum * noise_weight(channels[c]);
  }
  return sum;
}

// One pass of key removal, left to right. A key that is neither mandatory nor a hold goes when
// a refit of its window (two keys either side, the window's ends fixed) keeps the bound; in
// weighted mode a few time-handle shapes of the merged segment are tried. Each trial works on
// a copy of its window and kept keys are appended to a new fit, so a pass costs linear time
// in the clip's length. True when a key was removed.
bool removal_pass(std::span<const ChannelTarget> channels, KeyTrack& fit,
                  const SelectionOptions& options, double penalty) {
  const int keys = fit.key_count();
  if (keys < 3) return false;
  KeyTrack kept = fit.empty_copy();
  kept.append_key(fit, 0);
  Segment pending = fit.segment(0);  // from kept's last key to key k
  bool removed = false;
  for (int k = 1; k + 1 < keys; ++k) {
    const bool fixed = fit.hold(k) || fit.is_mandatory(fit.frame(k));
    if (!fixed) {
      KeyTrack window(fit.channel_count());
      const int kept_last = kept.key_count() - 1;
      const int position = kept_last >= 1 ? 2 : 1;  // of key k in the window
      if (position == 2) {
        window.append_key(kept, kept_last - 1);
        window.append_key(kept.segment(kept_last - 1), kept, kept_last);
      } else {
        window.append_key(kept, kept_last);
      }
      window.append_key(pending, fit, k);
      for (int j = k; j < std::min(keys - 1, k + 2); ++j) {
        window.append_key(fit.segment(j), fit, j + 1);
      }
      const double kept_residual = penalty > 0 ? scaled_residual(channels, window) : 0.0;
      window.erase_key(position);
      const int last = window.key_count() - 1;
      window.refit(channels, 0, last, true);
      double ratio = worst_ratio(channels, window, 0, last);
      if (ratio > 1.0 && ratio < 2.0 && options.weighted) {
        // Free time handles reshape the merged segment; try a few shapes.
        const int merged = position - 1;
        const double interval = window.frame(merged + 1) - window.frame(merged);
        for (const auto& shape : kHandleShapes) {
          window.set_handles(merged, shape[0] * interval, shape[1] * interval);
          window.refit(channels, 0, last, true);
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
        kept.copy_values(kept_last, window, position - 1);
        fit.copy_values(k + 1, window, position);
        pending = window.segment(position - 1);
        removed = true;
        continue;
      }
    }
    kept.append_key(std::move(pending), fit, k);
    pending = fit.segment(k);
  }
  kept.append_key(std::move(pending), fit, keys - 1);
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
void limit_overshoot(std::span<const ChannelTarget> channels, KeyTrack& fit,
                     std::span<const ChannelTarget> data) {
  if (data.empty()) data = channels;
  const KeyLayout& layout = fit.layout();
  for (int round = 0; round < 50; ++round) {
    bool pinned = false;
    for (int k = 0; k + 1 < layout.key_count(); ++k) {
      if (!fit.still(k)) continue;
      for (const bool before : {true, false}) {
        const int segment = before ? k - 1 : k + 1;
        if (segment < 0 || segment + 1 >= layout.key_count() || fit.still(segment)) continue;
        const int hold = before ? k : k + 1;
        const int other = before ? k - 1 : k + 2;
        const double handle = before ? layout.out_handle[segment] : layout.in_handle[segment];
        for (std::size_t c = 0; c < channels.size(); ++c) {
          KeyValues& values = fit.values(c);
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
          fit.pin(other);
          pinned = true;
        }
      }
    }
    if (!pinned) break;
    fit.refit(channels, 0, layout.key_count() - 1, false);
    insert_until_within(channels, fit);
  }
}

void insert_and_remove(std::span<const ChannelTarget> channels, KeyTrack& fit,
                       const SelectionOptions& options, int passes, double penalty,
                       std::span<const ChannelTarget> data) {
  const int last = fit.key_count() - 1;
  fit.refit(channels, 0, last, false);
  insert_until_within(channels, fit);
  for (int pass = 0; pass < passes; ++pass) {
    if (!removal_pass(channels, fit, options, penalty)) break;
  }
  // A last global refit lowers the squared error; it is kept only if the bound still holds.
  KeyTrack global = fit;
  global.refit(channels, 0, fit.key_count() - 1, false);
  if (worst_ratio(channels, global, 0, fit.key_count() - 1) <= 1.0) fit = std::move(global);
  limit_overshoot(channels, fit, data);
}

}  // namespace keyfit::fit
