// Signal tools shared by the fitting methods: jitter estimation, smoothing and derivatives.
#pragma once

#include <span>
#include <vector>

namespace keyfit {

// The standard deviation of white measurement noise in a sampled signal, estimated robustly
// from fourth differences: for noise of deviation s they have deviation sqrt(70) s, while a
// smooth motion sampled densely contributes almost nothing; the median absolute value (scaled
// by 1.4826 to a deviation) ignores the few frames of abrupt motion. 0 for fewer than 5
// samples.
double estimate_jitter(std::span<const double> values);

// A linear filter as taps centred on the output sample: out[i] = sum_k taps[k] x[i + k - r].
struct Kernel {
  std::vector<double> taps;
  int radius() const { return static_cast<int>(taps.size() / 2); }
};

// Gaussian smoothing with deviation `sigma` frames (taps to 4 sigma, normalised); the
// identity for sigma <= 0.
Kernel gaussian_kernel(double sigma);
// The kernel convolved with the central difference (x[i+1] - x[i-1]) / 2.
Kernel derivative_kernel(const Kernel& smoothing);
// The kernel convolved with the second difference x[i+1] - 2 x[i] + x[i-1].
Kernel second_derivative_kernel(const Kernel& smoothing);

// Applies the kernel. Beyond either end the signal is continued by point reflection about
// the end sample (x[-k] = 2 x[0] - x[k]), which keeps the end slope instead of forcing it
// flat.
std::vector<double> filter(const Kernel& kernel, std::span<const double> values);

// Frames i where the signal jumps between i and i + 1: the difference is more than `ratio`
// times the largest difference within two frames around it, more than `min_jump`, and far
// beyond the jitter (20 deviations). Such an isolated jump is a discontinuity of the data,
// an Euler-angle flip for instance, not motion.
std::vector<int> find_jumps(std::span<const double> values, double ratio, double jitter,
                            double min_jump);

// The deviation of the filter's output for white input noise of deviation `noise`.
double output_noise(const Kernel& kernel, double noise);

}  // namespace keyfit
