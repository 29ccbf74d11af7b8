// Classic filters for captured channels, to compare against and to prepare data for fitting:
// the zero-phase Butterworth low-pass of biomechanics (Winter, "Biomechanics and Motor Control
// of Human Movement", ch. 2), Savitzky-Golay smoothing, and removal of single-frame spikes
// such as marker swaps. All are deterministic and work on one channel of dense samples.
#pragma once

#include <span>
#include <vector>

#include "keyfit/result.h"

namespace keyfit {

// ---- Butterworth -------------------------------------------------------------------------

// One second-order section (biquad) of a digital filter, normalised so that a0 = 1:
// H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2). A first-order section has
// b2 = a2 = 0.
struct SecondOrderSection {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

// A digital Butterworth low-pass of `order` (1 to 8) with its -3 dB point at `cutoff_hz`,
// designed from the analog prototype by the bilinear transform with the cutoff prewarped
// (so the digital response at the cutoff is exactly -3 dB): order / 2 biquads, then one
// first-order section for an odd order. Each section has a DC gain of 1. Errors name the
// argument that is out of range: the sample rate must be positive and the cutoff strictly
// between 0 and the Nyquist frequency (half the sample rate).
Result<std::vector<SecondOrderSection>> butterworth_sections(double cutoff_hz,
                                                             double sample_rate_hz, int order);

// Runs the sections forward, then backward over the result (like scipy.signal.sosfiltfilt):
// the phase shifts of the two passes cancel, so nothing lags, and the magnitude response is
// squared. Edges as scipy does them: the signal is extended at both ends by odd reflection
// (x[-k] = 2 x[0] - x[k]) over padlen = 3 (2 sections + 1) samples (at most n - 1), and each
// pass starts every section in its steady state for a constant input equal to the first
// sample it sees (scipy's sosfilt_zi), so a constant comes out unchanged and the ends do not
// ring. (scipy counts one tap fewer, so pads 3 samples fewer, when the order is odd; and it
// refuses signals of padlen samples or fewer, which here are padded less.) A straight line
// is kept exactly in the interior but not quite at the ends: the steady state is a constant's,
// not a line's, and its transient has not died out within the padding. Fewer than 3 samples
// are returned unchanged.
std::vector<double> filtfilt(std::span<const SecondOrderSection> sections,
                             std::span<const double> values);

// Zero-phase Butterworth low-pass: butterworth_sections then filtfilt.
//
// Because filtfilt squares the response, the result is at -6 dB (amplitude 0.5), not -3 dB,
// at `cutoff_hz`; a sine of frequency f comes out scaled by 1 / (1 + (tan(pi f / fs) /
// tan(pi fc / fs))^(2 order)). With `correct_for_passes` the design cutoff is raised by
// Winter's correction for two passes, tan(pi fc' / fs) = tan(pi fc / fs) / (sqrt(2) - 1)^(1 /
// (2 order)), so that the two passes together are at -3 dB at `cutoff_hz`. Errors as for
// butterworth_sections, and for a sample that is not a finite number; 0 samples give 0.
Result<std::vector<double>> butterworth_lowpass(std::span<const double> values, double cutoff_hz,
                                                double sample_rate_hz, int order,
                                                bool correct_for_passes = false);

// ---- Savitzky-Golay ----------------------------------------------------------------------

// Savitzky-Golay smoothing: each sample becomes the value at its frame of the least-squares
// polynomial of `polynomial_order` through the `window` samples centred on it. In the first
// and last (window - 1) / 2 frames the polynomial fitted to the first (last) whole window is
// evaluated instead (scipy's mode='interp'), so polynomials of degree <= polynomial_order
// come out unchanged everywhere. White noise of deviation s leaves the interior with
// deviation s sqrt(sum c_k^2), where c are the centre weights (for a quadratic over 7 frames,
// sum c_k^2 = 1/3).
// Errors: polynomial_order < 0; window even or below polynomial_order + 2; a window longer
// than the signal (unless the signal is empty, which gives an empty result); a sample that is
// not a finite number.
Result<std::vector<double>> savitzky_golay(std::span<const double> values, int window,
                                           int polynomial_order);

// ---- Spikes ------------------------------------------------------------------------------

struct DespikeOptions {
  // A sample is a spike candidate when it is further than this many robust noise deviations
  // from the median of the other samples of its window. Default: 6. Unit: robust deviations
  // (see despike). Range: > 0.
  double threshold = 6.0;
  // Samples the running median looks at, the sample itself included; it shrinks
  // symmetrically near the ends. Default: 7. Unit: frames. Range: odd, >= 3.
  int window = 7;
  // Samples around each frame over which the local noise scale is measured; 0 uses the whole
  // channel's scale everywhere. Default: 61 (half a second at 120 fps). Unit: frames.
  // Range: 0 or >= window.
  int noise_window = 61;
};

// Says which field is out of range, if any.
Status validate_despike_options(const DespikeOptions& options);

// Replaces single-frame outliers (a marker swapped for one frame, a bad sample) and returns
// how many samples it replaced; every other sample keeps its exact value.
//
// The noise scale is 1.4826 times the median absolute deviation of the residuals
// x[i] - median(window of i without x[i]): over the whole channel, raised near frames where
// it is higher over the `noise_window` frames around them (noise in captures is often low at
// rest and high in motion), floored by 1e-9 of the channel's range (a constant channel has no
// spikes). band is threshold times that scale, but at least threshold times the data's
// quantum, the smallest change between neighbouring non-candidate samples (so one-digit
// blips of values stored as text, in a channel at rest, are not spikes). Sample i is a spike
// when all of these hold:
//  - it is further than band from its window's median m;
//  - both neighbours are within band of m: a real step or fast motion moves its neighbours
//    too, a single-frame outlier does not;
//  - it is further than band from the mean of its neighbours: a sharp but smooth peak lies
//    close to the line through its neighbours, a spike does not;
//  - neither neighbour is a spike itself (two bad frames in a row are not a single-frame event).
// A spike becomes the cubic through its two neighbours on each side, (-x[i-2] + 4 x[i-1] +
// 4 x[i+1] - x[i+2]) / 6, or the mean of its neighbours next to an end or a spike two frames
// away. The first and last samples are never changed: with one neighbour, an outlier cannot
// be told from the start of a motion. Channels of fewer than 3 samples, channels with a
// non-finite sample, and options that fail validate_despike_options (asserted in debug
// builds) are left unchanged, returning 0.
int despike(std::span<double> values, const DespikeOptions& options = {});

}  // namespace keyfit
