#include "keyfit/fit/filters.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "numerics/robust_stats.h"

namespace keyfit {
namespace {

constexpr double kPi = std::numbers::pi;

Status check_finite(std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return Error{fmt::format("sample {} is {}, not a finite number", i, values[i])};
    }
  }
  return {};
}

// One pass over ext[first], ext[first + step], ... (count samples) in place, in transposed
// direct form II, every section starting in its steady state for a constant input equal to
// the first sample c (scipy's sosfilt_zi). By linearity that is the steady response G c (G the
// DC gain) plus the response from rest to x - c, which is how it is computed here: a constant
// then comes out as G c, to the last bit when G is 1, instead of through the rounding of a
// recursion whose poles sit near z = 1 at low cutoffs.
void run_sections(std::span<const SecondOrderSection> sections, std::vector<double>& ext,
                  std::ptrdiff_t first, std::ptrdiff_t step, std::ptrdiff_t count) {
  const double c = ext[static_cast<std::size_t>(first)];
  double gain = 1;
  for (const SecondOrderSection& s : sections) gain *= (s.b0 + s.b1 + s.b2) / (1.0 + s.a1 + s.a2);
  std::vector<double> z1(sections.size(), 0.0), z2(sections.size(), 0.0);
  for (std::ptrdiff_t k = 0, i = first; k < count; ++k, i += step) {
    double& v = ext[static_cast<std::size_t>(i)];
    double x = v - c;
    for (std::size_t j = 0; j < sections.size(); ++j) {
      const SecondOrderSection& s = sections[j];
      const double y = s.b0 * x + z1[j];
      z1[j] = s.b1 * x - s.a1 * y + z2[j];
      z2[j] = s.b2 * x - s.a2 * y;
      x = y;
    }
    v = gain * c + x;
  }
}

}  // namespace

Result<std::vector<SecondOrderSection>> butterworth_sections(double cutoff_hz,
                                                             double sample_rate_hz, int order) {
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0)) {
    return Error{fmt::format("Butterworth sample rate must be a positive number of Hz, got {}",
                             sample_rate_hz)};
  }
  const double nyquist = sample_rate_hz / 2;
  if (!(cutoff_hz > 0 && cutoff_hz < nyquist)) {
    return Error{fmt::format(
        "Butterworth cutoff must be above 0 Hz and below the Nyquist frequency {} Hz (half the "
        "sample rate {} Hz), got {} Hz",
        nyquist, sample_rate_hz, cutoff_hz)};
  }
  // Below a millionth of the sample rate the sections' poles round to 1 and the filter's gain
  // to 0 / 0: no finite design exists in double precision.
  if (cutoff_hz < 1e-6 * sample_rate_hz) {
    return Error{fmt::format(
        "Butterworth cutoff must be at least a millionth of the sample rate {} Hz, got {} Hz",
        sample_rate_hz, cutoff_hz)};
  }
  if (order < 1 || order > 8) {
    return Error{fmt::format("Butterworth order must be 1 to 8, got {}", order)};
  }
  // Bilinear transform s = (1 - z^-1) / (1 + z^-1) (sampling interval folded in): the analog
  // cutoff tan(pi fc / fs) lands on the digital frequency fc exactly.
  const double w = std::tan(kPi * cutoff_hz / sample_rate_hz);
  const double w2 = w * w;
  std::vector<SecondOrderSection> sections;
  for (int k = 0; k < order / 2; ++k) {
    // Prototype poles in conjugate pairs at angle pi (2k + 1) / (2 order) from the imaginary
    // axis: denominator s^2 + c s + w^2 with c = 2 w sin(angle).
    const double c = 2 * w * std::sin(kPi * (2 * k + 1) / (2.0 * order));
    const double a0 = 1 + c + w2;
    const double a1 = 2 * (w2 - 1) / a0, a2 = (1 - c + w2) / a0;
    // The numerator w^2 (1 + z^-1)^2 / a0 has the sum 1 + a1 + a2 (DC gain 1). Taken from the
    // stored a1, a2 (where 1 + a1 + a2 has no rounding error for a low cutoff, a1 near -2 and
    // a2 near 1), the stored section's gain is 1 exactly; from w, it would be off by rounding
    // magnified by 1 / (1 + a1 + a2), about 1e-13 at 3 Hz of 120 Hz.
    const double sum = 1 + a1 + a2;
    sections.push_back({sum / 4, sum / 2, sum / 4, a1, a2});
  }
  if (order % 2 == 1) {
    const double a1 = (w - 1) / (1 + w);  // w / (s + w): w (1 + z^-1) / ((1 + w) + (w - 1) z^-1)
    const double sum = 1 + a1;
    sections.push_back({sum / 2, sum / 2, 0.0, a1, 0.0});
  }
  return sections;
}

std::vector<double> filtfilt(std::span<const SecondOrderSection> sections,
                             std::span<const double> values) {
  const auto n = static_cast<std::ptrdiff_t>(values.size());
  // One or two samples give no shape to filter (and two would be extended by a single
  // reflected sample, far too short for the filter to settle).
  if (n < 3) return {values.begin(), values.end()};
  const auto sections_count = static_cast<std::ptrdiff_t>(sections.size());
  const std::ptrdiff_t pad = std::min<std::ptrdiff_t>(3 * (2 * sections_count + 1), n - 1);
  std::vector<double> ext(static_cast<std::size_t>(n + 2 * pad));
  auto x = [&](std::ptrdiff_t i) { return values[static_cast<std::size_t>(i)]; };
  for (std::ptrdiff_t i = 0; i < n; ++i) ext[static_cast<std::size_t>(pad + i)] = x(i);
  for (std::ptrdiff_t k = 1; k <= pad; ++k) {
    ext[static_cast<std::size_t>(pad - k)] = 2 * x(0) - x(k);
    ext[static_cast<std::size_t>(pad + n - 1 + k)] = 2 * x(n - 1) - x(n - 1 - k);
  }
  const auto total = static_cast<std::ptrdiff_t>(ext.size());
  run_sections(sections, ext, 0, 1, total);
  run_sections(sections, ext, total - 1, -1, total);
  return {ext.begin() + pad, ext.begin() + pad + n};
}

Result<std::vector<double>> butterworth_lowpass(std::span<const double> values, double cutoff_hz,
                                                double sample_rate_hz, int order,
                                                bool correct_for_passes) {
  auto sections = butterworth_sections(cutoff_hz, sample_rate_hz, order);
  if (!sections) return sections.error();
  if (correct_for_passes) {
    // Winter's correction in the prewarped domain: two passes are at |H|^2 = 1/sqrt(2) where
    // (W / Wc)^(2 order) = sqrt(2) - 1. Any positive Wc is a valid digital design.
    const double target = std::tan(kPi * cutoff_hz / sample_rate_hz);
    const double design = target / std::pow(std::sqrt(2.0) - 1, 1.0 / (2 * order));
    sections =
        butterworth_sections(std::atan(design) * sample_rate_hz / kPi, sample_rate_hz, order);
    if (!sections) return sections.error();
  }
  if (Status finite = check_finite(values); !finite) return finite.error();
  return filtfilt(*sections, values);
}

Result<std::vector<double>> savitzky_golay(std::span<const double> values, int window,
                                           int polynomial_order) {
  if (polynomial_order < 0) {
    return Error{
        fmt::format("Savitzky-Golay polynomial order must be 0 or more, got {}", polynomial_order)};
  }
  if (window % 2 == 0 || window < 2LL + polynomial_order) {
    return Error{fmt::format(
        "Savitzky-Golay window must be an odd number of frames of at least the polynomial "
        "order + 2 = {}, got {}",
        2LL + polynomial_order, window)};
  }
  const auto n = static_cast<std::ptrdiff_t>(values.size());
  if (n == 0) return std::vector<double>{};
  if (n < window) {
    return Error{fmt::format("Savitzky-Golay window of {} frames is longer than the signal ({})",
                             window, n)};
  }
  if (Status finite = check_finite(values); !finite) return finite.error();

  // Least squares in the abscissa u = (frame - centre) / h in [-1, 1], which keeps the
  // Vandermonde matrix well conditioned for long windows.
  const int h = window / 2;
  const int terms = polynomial_order + 1;
  auto abscissa = [h](std::ptrdiff_t offset) { return static_cast<double>(offset) / h; };
  Eigen::MatrixXd vandermonde(window, terms);
  for (int i = 0; i < window; ++i) {
    double power = 1;
    for (int j = 0; j < terms; ++j, power *= abscissa(i - h)) vandermonde(i, j) = power;
  }
  // fit = R^-1 Q^T from the thin QR: row j maps a window of samples to the coefficient of u^j
  // of its least-squares polynomial. terms x window, never window x window.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(vandermonde);
  const Eigen::MatrixXd thin_q = qr.householderQ() * Eigen::MatrixXd::Identity(window, terms);
  const Eigen::MatrixXd fit =
      qr.matrixQR().topRows(terms).triangularView<Eigen::Upper>().solve(thin_q.transpose());

  std::vector<double> out(values.size());
  const Eigen::Map<const Eigen::VectorXd> x(values.data(), n);
  // Interior: the polynomial's value at u = 0, its constant coefficient.
  const Eigen::RowVectorXd centre = fit.row(0);
  for (std::ptrdiff_t i = h; i < n - h; ++i) {
    out[static_cast<std::size_t>(i)] = centre.dot(x.segment(i - h, window));
  }
  // Ends: the polynomial of the first (last) window at its first (last) h frames.
  auto evaluate = [&](const Eigen::VectorXd& c, std::ptrdiff_t offset) {
    double value = 0;
    for (int j = terms - 1; j >= 0; --j) value = value * abscissa(offset) + c(j);
    return value;
  };
  const std::ptrdiff_t last = n - window;  // first frame of the last window
  const Eigen::VectorXd head = fit * x.segment(0, window);
  const Eigen::VectorXd tail = fit * x.segment(last, window);
  for (int r = 0; r < h; ++r) {
    out[static_cast<std::size_t>(r)] = evaluate(head, r - h);
    out[static_cast<std::size_t>(last + h + 1 + r)] = evaluate(tail, r + 1);
  }
  return out;
}

Status validate_despike_options(const DespikeOptions& options) {
  if (!(std::isfinite(options.threshold) && options.threshold > 0)) {
    return Error{fmt::format("despike threshold must be a positive number of deviations, got {}",
                             options.threshold)};
  }
  if (options.window < 3 || options.window % 2 == 0) {
    return Error{fmt::format("despike window must be an odd number of frames, 3 or more, got {}",
                             options.window)};
  }
  if (options.noise_window != 0 && options.noise_window < options.window) {
    return Error{fmt::format(
        "despike noise_window must be 0 (whole channel) or at least the window ({} frames), "
        "got {}",
        options.window, options.noise_window)};
  }
  return {};
}

int despike(std::span<double> values, const DespikeOptions& options) {
  assert(validate_despike_options(options).ok());
  if (!validate_despike_options(options).ok()) return 0;
  const auto n = static_cast<std::ptrdiff_t>(values.size());
  if (n < 3 || !check_finite(values).ok()) return 0;
  auto x = [&](std::ptrdiff_t i) { return values[static_cast<std::size_t>(i)]; };

  // Running median of the other samples, the window shrunk symmetrically at the ends so that
  // a slope does not bias it. The end samples have none and are never candidates.
  const std::ptrdiff_t h = options.window / 2;
  std::vector<double> local(values.size(), 0.0), residual(values.size(), 0.0), scratch;
  for (std::ptrdiff_t i = 1; i + 1 < n; ++i) {
    const std::ptrdiff_t r = std::min({h, i, n - 1 - i});
    scratch.clear();
    for (std::ptrdiff_t k = 1; k <= r; ++k) {
      scratch.push_back(x(i - k));
      scratch.push_back(x(i + k));
    }
    local[static_cast<std::size_t>(i)] = numerics::median(scratch);
    residual[static_cast<std::size_t>(i)] = x(i) - local[static_cast<std::size_t>(i)];
  }
  const std::span<const double> inner = std::span<const double>(residual).subspan(1, n - 2);

  // Noise scale: the channel's, raised where the noise is locally higher (captures are often
  // quiet at rest and noisy in motion, and a fast motion leaves large residuals too).
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  const double channel_scale = std::max(numerics::robust_deviation(inner), 1e-9 * (*high - *low));
  std::vector<double> band(values.size(), options.threshold * channel_scale);
  const auto span = static_cast<std::ptrdiff_t>(options.noise_window);
  if (span > 0 && span < n - 2) {
    for (std::ptrdiff_t i = 1; i + 1 < n; ++i) {
      const std::ptrdiff_t first = std::clamp<std::ptrdiff_t>(i - span / 2, 1, n - 1 - span);
      const double scale = numerics::robust_deviation(inner.subspan(first - 1, span));
      band[static_cast<std::size_t>(i)] = options.threshold * std::max(channel_scale, scale);
    }
  }

  std::vector<char> candidate(values.size(), 0);
  auto find_candidates = [&] {
    for (std::ptrdiff_t i = 1; i + 1 < n; ++i) {
      const double m = local[static_cast<std::size_t>(i)];
      const double b = band[static_cast<std::size_t>(i)];
      candidate[static_cast<std::size_t>(i)] =
          std::abs(x(i) - m) > b && std::abs(x(i - 1) - m) <= b && std::abs(x(i + 1) - m) <= b &&
          std::abs(x(i) - (x(i - 1) + x(i + 1)) / 2) > b;
    }
  };
  find_candidates();
  // Values stored as text are quantised; a channel at rest then has no noise but one-quantum
  // blips, each a perfect single-frame outlier against a noise scale of 0. The quantum is the
  // smallest change between two samples that are not candidates (none in a constant channel
  // with true spikes), and a spike must be more than threshold quanta away.
  double quantum = 0;
  for (std::ptrdiff_t i = 0; i + 1 < n; ++i) {
    const double step = std::abs(x(i + 1) - x(i));
    if (step > 0 && !candidate[static_cast<std::size_t>(i)] &&
        !candidate[static_cast<std::size_t>(i + 1)] && (quantum == 0 || step < quantum)) {
      quantum = step;
    }
  }
  if (quantum > 0) {
    for (double& b : band) b = std::max(b, options.threshold * quantum);
    find_candidates();
  }
  auto is_candidate = [&](std::ptrdiff_t i) {
    return i >= 0 && i < n && candidate[static_cast<std::size_t>(i)] != 0;
  };
  std::vector<std::ptrdiff_t> spikes;
  for (std::ptrdiff_t i = 1; i + 1 < n; ++i) {
    if (is_candidate(i) && !is_candidate(i - 1) && !is_candidate(i + 1)) spikes.push_back(i);
  }
  // Every replacement reads only original, non-spike samples: neighbours of a spike are not
  // spikes, and the cubic is used only when the samples two frames away are not either.
  std::vector<double> replacement;
  for (std::ptrdiff_t i : spikes) {
    const bool cubic = i >= 2 && i + 2 < n && !is_candidate(i - 2) && !is_candidate(i + 2);
    replacement.push_back(cubic ? (-x(i - 2) + 4 * x(i - 1) + 4 * x(i + 1) - x(i + 2)) / 6
                                : (x(i - 1) + x(i + 1)) / 2);
  }
  for (std::size_t s = 0; s < spikes.size(); ++s) {
    values[static_cast<std::size_t>(spikes[s])] = replacement[s];
  }
  return static_cast<int>(spikes.size());
}

}  // namespace keyfit
