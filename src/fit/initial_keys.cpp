#include "keyfit/fit/initial_keys.h"

#include <algorithm>
#include <cmath>

#include "keyfit/fit/signal.h"

namespace keyfit {
namespace {

double rms(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(values.size()));
}

// Appends the frames where `derivative` is zero. Zero is a band [-band, band] around it, the
// derivative's noise: a crossing from one side of the band to the other gives a key at the
// frame of smallest magnitude in between; a stay of `min_run` frames or more inside the
// band, over which `is_span` confirms the signal is still (or straight), is a span where the
// derivative is zero throughout, keyed at both of its ends.
template <typename SpanTest>
void add_zeros(const std::vector<double>& derivative, double band, int min_run,
               const SpanTest& is_span, std::vector<int>& keys) {
  const int n = static_cast<int>(derivative.size());
  int last_sign = 0;
  int last_outside = -1;
  for (int i = 0; i <= n; ++i) {
    const double d = i < n ? derivative[i] : 0.0;
    const int sign = i == n ? 2 : (d > band ? 1 : (d < -band ? -1 : 0));
    if (sign == 0) continue;
    const int run_first = last_outside + 1;  // the frames inside the band: [run_first, i)
    if (i - run_first >= min_run && is_span(run_first, i - 1)) {
      if (run_first > 0) keys.push_back(run_first);
      if (i < n) keys.push_back(i - 1);
    } else if (last_sign != 0 && sign != 2 && sign != last_sign) {
      int best = last_outside;
      for (int j = last_outside; j <= i; ++j) {
        if (std::abs(derivative[j]) < std::abs(derivative[best])) best = j;
      }
      keys.push_back(best);
    }
    last_sign = sign;
    last_outside = i;
  }
}

}  // namespace

InitialKeys find_initial_keys(std::span<const double> values, const InitialKeyOptions& options) {
  InitialKeys result;
  const int n = static_cast<int>(values.size());
  result.jitter = estimate_jitter(values);
  if (n == 0) return result;

  // Each derivative at its own scale: the smallest at which its noise is at most 10% of its
  // RMS (the second derivative needs more smoothing than the first).
  auto automatic_scale = [&](auto make_kernel) {
    static constexpr double kScales[] = {0, 1, 1.5, 2, 3, 4, 6, 8, 12, 16};
    double chosen = kScales[0];
    for (double candidate : kScales) {
      chosen = candidate;
      const Kernel kernel = make_kernel(gaussian_kernel(candidate));
      if (output_noise(kernel, result.jitter) <= 0.1 * rms(filter(kernel, values))) break;
    }
    return chosen;
  };
  const double scale = options.smoothing_frames
                           ? *options.smoothing_frames
                           : automatic_scale([](const Kernel& k) { return derivative_kernel(k); });
  const double curvature_scale =
      options.smoothing_frames
          ? *options.smoothing_frames
          : automatic_scale([](const Kernel& k) { return second_derivative_kernel(k); });
  result.smoothing_frames = scale;
  const Kernel smoothing = gaussian_kernel(scale);
  const Kernel first = derivative_kernel(smoothing);
  const Kernel second = second_derivative_kernel(gaussian_kernel(curvature_scale));
  result.smoothed = filter(smoothing, values);
  result.slope = filter(first, values);
  const std::vector<double> curvature = filter(second, values);

  std::vector<int>& keys = result.frames;
  keys.push_back(0);
  keys.push_back(n - 1);
  // A zero that lasts longer than the smoothing blurs, and longer than the brief pause at an
  // extremum (12 frames, 0.1 s at 120 fps), is a span of its own.
  const int min_run = std::max(12, static_cast<int>(std::ceil(4 * scale)));
  // A span where the slope is zero must also be still: the smoothed signal moves less than two
  // jitter deviations (the slow turn at an extremum moves more). One where the curvature is
  // zero must be straight: within two deviations of its chord.
  const std::vector<double>& smooth = result.smoothed;
  const double still = 2 * result.jitter;
  auto is_still = [&](int a, int b) {
    const auto [lo, hi] = std::minmax_element(smooth.begin() + a, smooth.begin() + b + 1);
    return *hi - *lo <= still;
  };
  auto is_straight = [&](int a, int b) {
    for (int f = a; f <= b; ++f) {
      const double chord = smooth[a] + (smooth[b] - smooth[a]) * (f - a) / std::max(1, b - a);
      if (std::abs(smooth[f] - chord) > still) return false;
    }
    return true;
  };
  add_zeros(result.slope, options.hysteresis * output_noise(first, result.jitter), min_run,
            is_still, keys);
  add_zeros(curvature, options.hysteresis * output_noise(second, result.jitter), min_run,
            is_straight, keys);
  if (options.jump_ratio > 0) {
    for (int jump : find_jumps(values, options.jump_ratio, result.jitter, 0.0)) {
      keys.push_back(jump);
      keys.push_back(jump + 1);
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return result;
}

}  // namespace keyfit
