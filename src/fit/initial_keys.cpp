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

// Appends the frames where `derivative` changes sign by crossing the band [-band, band]: the
// frame of smallest magnitude between the last sample beyond the band on one side and the
// first beyond it on the other.
void add_sign_changes(const std::vector<double>& derivative, double band, std::vector<int>& keys) {
  int last_sign = 0;
  int last_outside = -1;
  for (int i = 0; i < static_cast<int>(derivative.size()); ++i) {
    const double d = derivative[i];
    const int sign = d > band ? 1 : (d < -band ? -1 : 0);
    if (sign == 0) continue;
    if (last_sign != 0 && sign != last_sign) {
      int best = last_outside + 1;
      for (int j = last_outside + 1; j < i; ++j) {
        if (std::abs(derivative[j]) < std::abs(derivative[best])) best = j;
      }
      // Adjacent samples of opposite sign: the zero lies between; take the smaller one.
      if (best >= i) best = std::abs(derivative[last_outside]) < std::abs(d) ? last_outside : i;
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

  double scale = options.smoothing_frames;
  if (!(scale > 0)) {
    static constexpr double kScales[] = {0, 1, 1.5, 2, 3, 4, 6, 8, 12, 16};
    for (double candidate : kScales) {
      scale = candidate;
      const Kernel derivative = derivative_kernel(gaussian_kernel(candidate));
      const double noise = output_noise(derivative, result.jitter);
      if (noise <= 0.1 * rms(apply(derivative, values))) break;
    }
  }
  result.smoothing_frames = scale;
  const Kernel smoothing = gaussian_kernel(scale);
  const Kernel first = derivative_kernel(smoothing);
  const Kernel second = second_derivative_kernel(smoothing);
  result.smoothed = apply(smoothing, values);
  result.slope = apply(first, values);
  const std::vector<double> curvature = apply(second, values);

  std::vector<int>& keys = result.frames;
  keys.push_back(0);
  keys.push_back(n - 1);
  add_sign_changes(result.slope, options.hysteresis * output_noise(first, result.jitter), keys);
  add_sign_changes(curvature, options.hysteresis * output_noise(second, result.jitter), keys);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return result;
}

}  // namespace keyfit
