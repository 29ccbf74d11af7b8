#include "fit/still_spans.h"

#include <algorithm>
#include <cmath>

namespace keyfit::fit {

// Still spans of every channel: [first, last] pairs, at least min_frames long, with at least
// `window` frames between two of them. A span is still when a constant explains it as well as
// noise would, and within the tolerance:
// - its raw samples stay within 90% of the tolerance of their mid-range (the hold keys take
//   the span's mean, moved as little as needed to keep every sample within the tolerance);
// - the means of its windows of `window` frames spread over at most six standard errors
//   (noise / sqrt(window); eight once the span grows) and the tolerance, and its end windows
//   are within three standard errors of its mean (where motion starts or stops inside a
//   span, the span is cut back);
// - a cubic over the span removes less than 11.3 noise variances of squared residual (a
//   chi-square with 3 degrees of freedom exceeds that one time in a hundred), and the
//   residual about the mean exceeds its expectation for noise by at most two standard
//   deviations, with a quarter more variance allowed for the error of the jitter estimate.
// `loose` keeps only the range tests (window means within 8 standard errors): for the regions
// of a wider set of channels, each of which then applies the strict tests to itself.
// Holds are strict on purpose: flattening slow motion that hides in the noise costs more
// (in error against the clean motion) than the keys a missed hold spends. The noise deviation
// is the jitter, floored at the data's rounding.
std::vector<std::array<int, 2>> still_spans(std::span<const ChannelTarget> channels, int frames,
                                            int min_frames, int window, bool loose) {
  window = std::clamp(window, 1, min_frames);
  // means[c][f]: the mean of frames f .. f + window - 1.
  std::vector<std::vector<double>> means;
  std::vector<std::vector<double>> prefix;  // prefix[c][f]: the sum of frames 0 .. f - 1
  std::vector<double> noise;
  for (const ChannelTarget& channel : channels) {
    std::vector<double> mean(std::max(0, frames - window + 1));
    double sum = 0;
    for (int f = 0; f < frames; ++f) {
      sum += channel.data[f];
      if (f >= window) sum -= channel.data[f - window];
      if (f + 1 >= window) mean[f + 1 - window] = sum / window;
    }
    means.push_back(std::move(mean));
    std::vector<double> sums(frames + 1, 0.0);
    for (int f = 0; f < frames; ++f) sums[f + 1] = sums[f] + channel.data[f];
    prefix.push_back(std::move(sums));
    // The jitter, floored at the data's rounding: a tolerance-sized floor would call any motion
    // within a large tolerance still.
    double largest = 0;
    for (double x : channel.data) largest = std::max(largest, std::abs(x));
    noise.push_back(std::max(channel.jitter, 1e-9 * (1.0 + largest)));
  }
  // A span is found with its window means within 6 standard errors and grows while they stay
  // within 8: over a long hold, noise alone spreads them wider than over a short one.
  auto means_band = [&](std::size_t c, bool growing) {
    return std::min(
        channels[c].tolerance,
        (loose || growing ? 8.0 : 6.0) * noise[c] / std::sqrt(static_cast<double>(window)) + 1e-12);
  };
  // The squared residual that a cubic removes over the constant, in noise variances: a
  // chi-square with 3 degrees of freedom when the span is noise about a constant.
  auto constant_explains = [&](int first, int last) {
    if (loose) return true;
    const int n = last - first + 1;
    // Discrete orthogonal polynomials of degrees 1 to 3 over the span (Gram-Schmidt).
    std::vector<std::vector<double>> basis;
    for (int degree = 1; degree <= 3; ++degree) {
      std::vector<double> p(n);
      for (int i = 0; i < n; ++i) p[i] = std::pow(2.0 * i / std::max(1, n - 1) - 1.0, degree);
      auto project_out = [&](const std::vector<double>& q, double q_norm) {
        double dot = 0;
        for (int i = 0; i < n; ++i) dot += p[i] * q[i];
        for (int i = 0; i < n; ++i) p[i] -= dot / q_norm * q[i];
      };
      project_out(std::vector<double>(n, 1.0), n);
      for (const auto& q : basis) {
        double q_norm = 0;
        for (double v : q) q_norm += v * v;
        project_out(q, q_norm);
      }
      basis.push_back(std::move(p));
    }
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const auto raw = channels[c].data.subspan(first, n);
      double explained = 0;
      for (const auto& p : basis) {
        double dot = 0;
        double norm = 0;
        for (int i = 0; i < n; ++i) {
          dot += p[i] * raw[i];
          norm += p[i] * p[i];
        }
        if (norm > 0) explained += dot * dot / norm;
      }
      if (explained > 11.3 * noise[c] * noise[c] + 1e-24) return false;
      // Nor may the whole residual about the mean exceed what noise gives by more than two of
      // its standard deviations (a chi-square with n - 1 degrees of freedom).
      const double mean = (prefix[c][last + 1] - prefix[c][first]) / n;
      double residual = 0;
      for (double x : raw) residual += (x - mean) * (x - mean);
      const double dof = n - 1;
      // The jitter is an estimate (within 10% or so): a quarter more variance is allowed.
      if (residual > (1.25 * dof + 2.0 * std::sqrt(2.0 * dof)) * noise[c] * noise[c] + 1e-24) {
        return false;
      }
    }
    return true;
  };
  std::vector<std::array<int, 2>> spans;
  std::vector<std::array<double, 4>> range(channels.size());  // raw lo, hi; means lo, hi
  auto within = [&](std::size_t c, const std::array<double, 4>& r, bool growing) {
    return r[1] - r[0] <= 1.8 * channels[c].tolerance && r[3] - r[2] <= means_band(c, growing);
  };
  int start = 0;
  while (start + min_frames <= frames) {
    const int end = start + min_frames - 1;
    bool still = true;
    for (std::size_t c = 0; c < channels.size() && still; ++c) {
      const auto raw = channels[c].data.subspan(start, min_frames);
      const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
      const auto [mlo, mhi] =
          std::minmax_element(means[c].begin() + start, means[c].begin() + end - window + 2);
      range[c] = {*lo, *hi, *mlo, *mhi};
      still = within(c, range[c], false);
    }
    if (!still || !constant_explains(start, end)) {
      ++start;
      continue;
    }
    // Grow the hold while the ranges allow, one frame at a time (linear time), then cut it back
    // by bisection to a length that a constant explains.
    int last = end;
    while (last + 1 < frames) {
      std::vector<std::array<double, 4>> grown = range;
      bool ok = true;
      for (std::size_t c = 0; c < channels.size() && ok; ++c) {
        const double x = channels[c].data[last + 1];
        const double m = means[c][last + 2 - window];
        auto& r = grown[c];
        r = {std::min(r[0], x), std::max(r[1], x), std::min(r[2], m), std::max(r[3], m)};
        ok = within(c, r, true);
      }
      if (!ok) break;
      range = std::move(grown);
      ++last;
    }
    // Where motion starts or ends inside the span, its end windows sit off the span's mean
    // by more than noise would put them (three standard errors): such ends are motion, cut
    // first so that the tests of the whole span below see the still part.
    int first = start;
    auto end_is_off = [&](int at) {
      for (std::size_t c = 0; c < channels.size() && !loose; ++c) {
        const double mean = (prefix[c][last + 1] - prefix[c][first]) / (last - first + 1);
        if (std::abs(means[c][at] - mean) > 3.0 * noise[c] / std::sqrt(double(window))) return true;
      }
      return false;
    };
    while (last - first + 1 > min_frames) {
      if (end_is_off(last - window + 1)) {
        --last;
      } else if (end_is_off(first)) {
        ++first;
      } else {
        break;
      }
    }
    if (end_is_off(last - window + 1) || end_is_off(first) ||
        !constant_explains(first, first + min_frames - 1)) {
      ++start;
      continue;
    }
    // Motion that starts within a few frames of the end, too little to move the end window,
    // still fails the tests below: step back over it before cutting the span by bisection.
    for (int back = 0; back < window && last - first + 1 > min_frames; ++back) {
      if (constant_explains(first, last)) break;
      --last;
    }
    if (!constant_explains(first, last)) {
      int good = first + min_frames - 1;
      int bad = last;
      while (bad - good > 1) {
        const int middle = (good + bad) / 2;
        (constant_explains(first, middle) ? good : bad) = middle;
      }
      last = good;
    }
    spans.push_back({first, last});
    start = last + 1 + window;
  }
  return spans;
}

}  // namespace keyfit::fit
