#include "keyfit/fit/signal.h"

#include <algorithm>
#include <cmath>

namespace keyfit {

double estimate_jitter(std::span<const double> values) {
  if (values.size() < 5) return 0.0;
  // Fourth differences: white noise of deviation s gives deviation sqrt(70) s, while smooth
  // motion contributes about h^4 times its fourth derivative, negligible even at 30 fps, and
  // a piecewise cubic contributes nothing inside its pieces.
  std::vector<double> fourth(values.size() - 4);
  for (std::size_t i = 0; i + 4 < values.size(); ++i) {
    fourth[i] = std::abs(values[i + 4] - 4 * values[i + 3] + 6 * values[i + 2] - 4 * values[i + 1] +
                         values[i]);
  }
  double mean = 0;
  for (double v : fourth) mean += v;
  mean /= static_cast<double>(fourth.size());
  const auto middle = fourth.begin() + static_cast<std::ptrdiff_t>(fourth.size() / 2);
  std::nth_element(fourth.begin(), middle, fourth.end());
  const double robust = 1.4826 * *middle / std::sqrt(70.0);
  // Data stored with few digits repeat values, so most differences are exactly zero and the
  // median says nothing; the mean absolute difference (sqrt(2/pi) deviations for Gaussian
  // noise) still sees the quantisation noise.
  return robust > 0 ? robust : std::sqrt(M_PI / 2) * mean / std::sqrt(70.0);
}

Kernel gaussian_kernel(double sigma) {
  if (!(sigma > 0)) return {{1.0}};
  const int radius = std::max(1, static_cast<int>(std::ceil(4 * sigma)));
  Kernel kernel;
  kernel.taps.resize(2 * radius + 1);
  double sum = 0;
  for (int k = -radius; k <= radius; ++k) {
    const double w = std::exp(-0.5 * k * k / (sigma * sigma));
    kernel.taps[k + radius] = w;
    sum += w;
  }
  for (double& w : kernel.taps) w /= sum;
  return kernel;
}

namespace {

Kernel convolve(const Kernel& kernel, std::initializer_list<double> stencil) {
  // stencil has three taps for offsets -1, 0, +1.
  const std::vector<double> s(stencil);
  Kernel out;
  out.taps.assign(kernel.taps.size() + 2, 0.0);
  for (std::size_t i = 0; i < kernel.taps.size(); ++i) {
    for (std::size_t j = 0; j < 3; ++j) out.taps[i + j] += kernel.taps[i] * s[j];
  }
  return out;
}

}  // namespace

// Output at i is sum_k taps[k] x[i + k - r]: a stencil that reads x[i+1] with weight w has
// that w at offset +1.
Kernel derivative_kernel(const Kernel& smoothing) {
  return convolve(smoothing, {-0.5, 0.0, 0.5});
}

Kernel second_derivative_kernel(const Kernel& smoothing) {
  return convolve(smoothing, {1.0, -2.0, 1.0});
}

std::vector<double> filter(const Kernel& kernel, std::span<const double> values) {
  const int n = static_cast<int>(values.size());
  std::vector<double> out(values.size(), 0.0);
  if (n == 0) return out;
  const int r = kernel.radius();
  // Point reflection about the ends; kernels longer than the signal see the far end held.
  auto at = [&](int i) -> double {
    if (i < 0) return 2 * values[0] - values[std::min(-i, n - 1)];
    if (i >= n) return 2 * values[n - 1] - values[std::max(2 * (n - 1) - i, 0)];
    return values[i];
  };
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (int k = -r; k <= r; ++k) sum += kernel.taps[k + r] * at(i + k);
    out[i] = sum;
  }
  return out;
}

std::vector<int> find_jumps(std::span<const double> values, double ratio, double jitter,
                            double min_jump) {
  const int n = static_cast<int>(values.size());
  auto step = [&](int i) {  // difference between frames i and i + 1
    return i >= 0 && i + 1 < n ? std::abs(values[i + 1] - values[i]) : 0.0;
  };
  std::vector<int> jumps;
  for (int i = 0; i + 1 < n; ++i) {
    const double neighbours = std::max({step(i - 2), step(i - 1), step(i + 1), step(i + 2)});
    const double jump = step(i);
    if (jump > ratio * neighbours && jump > 20 * jitter && jump > min_jump && jump > 0) {
      jumps.push_back(i);
    }
  }
  return jumps;
}

double output_noise(const Kernel& kernel, double noise) {
  double sum = 0;
  for (double w : kernel.taps) sum += w * w;
  return noise * std::sqrt(sum);
}

}  // namespace keyfit
