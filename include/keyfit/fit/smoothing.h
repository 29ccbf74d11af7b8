// A smoother whose strength is chosen from the noise level: the estimate of the motion that
// the default method's automatic tolerance fits its keys to (see tolerance_fit.h).
//
// Whittaker-Henderson smoothing: z minimises
//   sum_i (x_i - z_i)^2 + lambda sum_i (Delta^d z)_i^2,
// Delta^d the d-th forward difference over frames. It is the discrete form of a smoothing
// spline (d = 2: cubic; d = 3: quintic), needs no padding at the ends and solves as one
// banded system, in linear time. Polynomials of degree below d pass unchanged.
//
// Breaks: a jump between frames j and j + 1 drops every difference across it, so the two
// sides are smoothed apart; a corner at frame f drops the differences that have f strictly
// inside their stencil, so the slope may break there.
#pragma once

#include <span>
#include <vector>

namespace keyfit {

struct SmoothingBreaks {
  std::vector<int> jumps;    // j: the data jump between frames j and j + 1
  std::vector<int> corners;  // f: the slope may break at frame f
};

struct Smoothed {
  std::vector<double> values;
  double lambda = 0.0;  // the weight of the difference penalty, in frames
  int order = 2;        // d, the order of the penalised differences
  // Effective number of parameters: the trace of the smoother's hat matrix, from 1 (or d)
  // for a very strong penalty to the number of frames for none.
  double dof = 0.0;
};

// The smoother with a given lambda (>= 0) and difference order d (1 to 4).
Smoothed whittaker_smooth(std::span<const double> values, double lambda, int order,
                          const SmoothingBreaks& breaks = {});

// The smoother whose order d (2 or 3) and lambda minimise Mallows' Cp for white noise of
// deviation `noise`,
//   sum_i (x_i - z_i)^2 + 2 noise^2 dof,
// an unbiased estimate (up to a constant) of the squared error against the motion without
// the noise. lambda is searched over 10^(k/4) for k = -8 .. 40 (1e-2 .. 1e10, the range in
// which the banded solve stays accurate): every decade, then the half and quarter decades
// around the best so far (Cp is smooth in log lambda), 17 solves per order. No noise (noise <= 0),
// fewer than 5 frames or values that are not all finite: the values unchanged, dof = frames.
Smoothed smooth_by_cp(std::span<const double> values, double noise,
                      const SmoothingBreaks& breaks = {});

}  // namespace keyfit
