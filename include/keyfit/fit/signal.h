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

// Frames f where the data's slope breaks: a real corner of the motion (a foot strike, a
// contact), not a smooth turn however sharp. Over the window [f - w, f + w] (w =
// `half_window`) the data are fitted by least squares with a quartic in t - f, and with the
// quartic plus a hinge term max(0, t - f), whose coefficient is the slope change at f. A
// smooth motion is locally a quartic up to its sixth-order Taylor term (the fifth-order term
// is odd and cannot look like a hinge), so it gives almost no hinge; a cubic null model would
// not do: on a sine of 3 Hz at 120 fps, amplitude 30, w = 8, it reads a slope change of 0.7
// per frame, the quartic 0.017. f is a corner when all of these hold:
// - the squared residual the hinge term removes is more than 25 noise variances (the hinge
//   coefficient is 5 of its standard errors from zero), the noise being
//   max(jitter, tolerance / 100, 1e-9 x the largest |value|): clean data (jitter 0) are held
//   to a hundredth of the tolerance, and to rounding when the tolerance is 0 too;
// - the hinge removes at least half of the window's squared departure from the quartic: the
//   data there look like a hinge, not like a corner seen off centre (a side lobe) or a step;
// - |slope change| x w > tolerance: a smaller corner moves the curve less than the tolerance
//   over the window, so it is not worth a key;
// - that squared residual is a maximum over the frames within w (the earliest on a tie), so
//   one corner gives one frame and no two corners are within w frames of each other;
// - f is more than w frames from the clip's ends (w < f < n - 1 - w) and from both frames of
//   every jump found by find_jumps(values, 4, jitter, 2 x tolerance), the jumps the default
//   method keys (f < j - w or f > j + 1 + w for a jump between j and j + 1): the windows of
//   f and of its two neighbours hold no jump and stay in the clip, so the peak is seen from
//   both sides.
// The minimum detectable slope change is 5 / |h| noise deviations per frame, |h| being the
// norm of the hinge beyond the quartic: 10.7 at w = 6, 7.4 at w = 8, 5.5 at w = 10, 4.3 at
// w = 12; wider windows see smaller corners but read more slope change into fast smooth
// motion and keep corners further apart. Frames in increasing order; empty when
// half_window < 3 or the clip is shorter than 2 half_window + 3. Time O(n half_window); the
// only allocations are per call.
std::vector<int> find_corners(std::span<const double> values, double jitter, double tolerance,
                              int half_window);

// The deviation of the filter's output for white input noise of deviation `noise`.
double output_noise(const Kernel& kernel, double noise);

}  // namespace keyfit
