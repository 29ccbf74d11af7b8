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
// band is a span where the derivative is zero throughout, keyed at both of its ends.
void add_zeros(const std::vector<double>& derivative, double band, int min_run,
               std::vector<int>& keys) {
  const int n = static_cast<int>(derivative.size());
  int last_sign = 0;
  int last_outside = -1;
  for (int i = 0; i <= n; ++i) {
    const double d = i < n ? derivative[i] : 0.0;
    const int sign = i == n ? 2 : (d > band ? 1 : (d < -band ? -1 : 0));
    if (sign == 0) continue;
    const int run_first = last_outside + 1;  // the frames inside the band: [run_first, i)
    if (i - run_first >= min_run) {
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

  double scale = options.smoothing_frames.value_or(0.0);
  if (!options.smoothing_frames) {
    static constexpr double kScales[] = {0, 1, 1.5, 2, 3, 4, 6, 8, 12, 16};
    for (double candidate : kScales) {
      scale = candidate;
      const Kernel derivative = derivative_kernel(gaussian_kernel(candidate));
      const double noise = output_noise(derivative, result.jitter);
      if (noise <= 0.1 * rms(filter(derivative, values))) break;
    }
  }
  result.smoothing_frames = scale;
  const Kernel smoothing = gaussian_kernel(scale);
  const Kernel first = derivative_kernel(smoothing);
  const Kernel second = second_derivative_kernel(smoothing);
  result.smoothed = filter(smoothing, values);
  result.slope = filter(first, values);
  const std::vector<double> curvature = filter(second, values);

  std::vector<int>& keys = result.frames;
  keys.push_back(0);
  keys.push_back(n - 1);
  // A zero that lasts longer than the smoothing blurs is a span of its own.
  const int min_run = std::max(4, static_cast<int>(std::ceil(4 * scale)));
  add_zeros(result.slope, options.hysteresis * output_noise(first, result.jitter), min_run, keys);
  add_zeros(curvature, options.hysteresis * output_noise(second, result.jitter), min_run, keys);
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
