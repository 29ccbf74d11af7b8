// Step 1 of Önder et al.: initial keys where the first or second derivative of the data is
// zero. On captured data raw differences change sign at most frames because of jitter, so
// the derivatives are taken from a smoothed signal, and a sign counts only once the
// derivative leaves a band of `hysteresis` times its own noise deviation (predicted from the
// estimated jitter): a real extremum or inflection swings well past that band, jitter does not.
#pragma once

#include <optional>
#include <span>
#include <vector>

namespace keyfit {

struct InitialKeyOptions {
  // Deviation of the Gaussian the derivatives are estimated on, in frames; 0 takes raw
  // differences. Unset picks the smallest scale of 0, 1, 1.5, 2, 3, 4, 6, 8, 12, 16 frames at
  // which the derivative's noise deviation is at most 10% of its RMS. Default unset
  // (automatic).
  std::optional<double> smoothing_frames;
  // Width of the band, in noise deviations of the derivative, that a sign change must cross.
  // Default 3.
  double hysteresis = 3.0;
  // A jump, where consecutive samples differ by more than this many times the largest
  // difference within two frames around it (and far beyond the jitter), gets a key on each
  // side, so that a curve need not smear a real discontinuity such as an Euler-angle flip
  // over its neighbours. 0 disables. Default 4.
  double jump_ratio = 4.0;
};

struct InitialKeys {
  std::vector<int> frames;        // sorted, unique; always holds the first and last frame
  std::vector<double> smoothed;   // the signal at the chosen scale
  std::vector<double> slope;      // its derivative, value units per frame
  double jitter = 0.0;            // estimated deviation of the noise, value units
  double smoothing_frames = 0.0;  // the scale used
};

InitialKeys find_initial_keys(std::span<const double> values, const InitialKeyOptions& options);

}  // namespace keyfit
