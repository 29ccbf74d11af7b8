#include "fit/key_selection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "fit/key_edits.h"
#include "numerics/small_dense.h"

namespace keyfit::fit {
namespace {

// Least squares of one segment [a, b] with free ends and handles at a third; true when every
// frame is within `margin` of the channel's tolerance there.
bool free_segment_fits(const ChannelTarget& channel, int a, int b, double margin) {
  const std::span<const double> data = channel.data;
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
    if (std::abs(y - (data[f] - mean)) > margin * channel.tolerance_at(f)) return false;
  }
  return true;
}

bool group_segment_fits(std::span<const ChannelTarget> channels, int a, int b, double margin) {
  for (const ChannelTarget& channel : channels) {
    if (!free_segment_fits(channel, a, b, margin)) return false;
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
  for (double spacing : kTuning.cp_spacings) {
    KeyTrack trial(evenly_spaced(mandatory, spacing, is_hold_segment), channels.size());
    const int n = trial.key_count();
    trial.refit(channels, 0, n - 1, false);
    const double cp = scaled_residual(channels, trial) + 4.0 * n * noisy_channels(channels);
    if (cp < lowest) {
      lowest = cp;
      best = trial.layout().frames;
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

// The mean of a hold's samples, moved as little as needed to keep every sample within the
// tolerance (the span's range is at most 1.8 tolerances, so there is room; with tighter
// bounds over some frames, hold_fits checks that there is).
double hold_value(const ChannelTarget& channel, const std::array<int, 2>& span) {
  double mean = 0;
  double lowest = -std::numeric_limits<double>::infinity();
  double highest = std::numeric_limits<double>::infinity();
  for (int f = span[0]; f <= span[1]; ++f) {
    mean += channel.data[f];
    lowest = std::max(lowest, channel.data[f] - channel.tolerance_at(f));
    highest = std::min(highest, channel.data[f] + channel.tolerance_at(f));
  }
  mean /= span[1] - span[0] + 1;
  const double middle = 0.5 * (lowest + highest);
  return std::clamp(mean, std::min(lowest, middle), std::max(highest, middle));
}

}  // namespace

bool hold_fits(std::span<const ChannelTarget> channels, const std::array<int, 2>& span) {
  if (std::all_of(channels.begin(), channels.end(),
                  [](const ChannelTarget& channel) { return channel.scale.empty(); })) {
    return true;  // the still-span tests have kept the range within the tolerance
  }
  for (const ChannelTarget& channel : channels) {
    double lowest = -std::numeric_limits<double>::infinity();
    double highest = std::numeric_limits<double>::infinity();
    for (int f = span[0]; f <= span[1]; ++f) {
      lowest = std::max(lowest, channel.data[f] - channel.tolerance_at(f));
      highest = std::min(highest, channel.data[f] + channel.tolerance_at(f));
    }
    if (lowest > highest) return false;
  }
  return true;
}

KeyTrack initial_layout(std::span<const ChannelTarget> channels, MandatoryKeys mandatory,
                        const std::vector<std::array<int, 2>>& spans,
                        const SelectionOptions& options, bool statistical) {
  auto is_hold_segment = [&](int a, int b) {
    return std::any_of(spans.begin(), spans.end(),
                       [&](const auto& span) { return span[0] == a && span[1] == b; });
  };
  const std::vector<int>& frames = mandatory.frames;
  KeyTrack fit(statistical
                   ? lowest_cp_frames(channels, frames, is_hold_segment)
                   : greedy_frames(channels, frames, options.greedy_margin, is_hold_segment),
               channels.size());
  const std::vector<int>& keys = fit.layout().frames;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    for (int frame : mandatory.corners[c]) {
      const auto at = std::lower_bound(keys.begin(), keys.end(), frame);
      fit.values(c).corner[at - keys.begin()] = 1;
    }
  }
  for (const auto& span : spans) {
    const int a =
        static_cast<int>(std::lower_bound(keys.begin(), keys.end(), span[0]) - keys.begin());
    fit.set_hold(a);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      fit.values(c).value[a] = fit.values(c).value[a + 1] = hold_value(channels[c], span);
    }
  }
  fit.set_mandatory(std::move(mandatory.frames), std::move(mandatory.jumps));
  return fit;
}

}  // namespace keyfit::fit
