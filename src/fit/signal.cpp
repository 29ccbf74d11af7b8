#include "keyfit/fit/signal.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "numerics/robust_stats.h"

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
  const double robust =
      numerics::kMadToDeviation * numerics::upper_median(fourth) / std::sqrt(70.0);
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

namespace {

// Over t = -w .. w: an orthonormal basis of the polynomials of degree 4 or less (modified
// Gram-Schmidt on t / w, for conditioning), and the hinge max(0, t) minus its projection on
// them.
struct CornerModel {
  std::vector<std::vector<double>> quartic;
  std::vector<double> hinge;
  // Per shift -w / 2 .. w / 2, an orthonormal basis of max(0, t - shift)^2 and ^3 beyond the
  // quartic: where two cubics meet with one slope, their difference (a knot of a C1 spline,
  // whose curvature and third derivative jump but whose slope does not).
  std::vector<std::vector<std::vector<double>>> bends;
};

CornerModel corner_model(int w) {
  const int m = 2 * w + 1;
  CornerModel model;
  auto remove_projections = [&](std::vector<double>& v) {
    for (const std::vector<double>& e : model.quartic) {
      double dot = 0;
      for (int k = 0; k < m; ++k) dot += e[k] * v[k];
      for (int k = 0; k < m; ++k) v[k] -= dot * e[k];
    }
  };
  for (int degree = 0; degree <= 4; ++degree) {
    std::vector<double> b(m);
    for (int k = 0; k < m; ++k) b[k] = std::pow(static_cast<double>(k - w) / w, degree);
    remove_projections(b);
    double norm = 0;
    for (double v : b) norm += v * v;
    norm = std::sqrt(norm);
    for (double& v : b) v /= norm;
    model.quartic.push_back(std::move(b));
  }
  model.hinge.resize(m);
  for (int k = 0; k < m; ++k) model.hinge[k] = std::max(0, k - w);
  remove_projections(model.hinge);
  for (int shift = -w / 2; shift <= w / 2; ++shift) {
    std::vector<std::vector<double>> pair;
    for (int power : {2, 3}) {
      std::vector<double> bend(m);
      for (int k = 0; k < m; ++k) bend[k] = std::pow(std::max(0, k - w - shift), power);
      remove_projections(bend);
      for (const std::vector<double>& e : pair) {
        double dot = 0;
        for (int k = 0; k < m; ++k) dot += e[k] * bend[k];
        for (int k = 0; k < m; ++k) bend[k] -= dot * e[k];
      }
      double norm = 0;
      for (double v : bend) norm += v * v;
      norm = std::sqrt(norm);
      for (double& v : bend) v /= norm;
      pair.push_back(std::move(bend));
    }
    model.bends.push_back(std::move(pair));
  }
  return model;
}

}  // namespace

std::vector<int> find_corners(std::span<const double> values, double jitter, double tolerance,
                              int half_window) {
  const int n = static_cast<int>(values.size());
  const int w = half_window;
  std::vector<int> corners;
  if (w < 3 || n < 2 * w + 1) return corners;

  double largest = 0;
  for (double v : values) largest = std::max(largest, std::abs(v));
  const double noise = std::max({jitter, tolerance / 100, 1e-9 * largest});
  if (!(noise > 0)) return corners;  // all values are zero

  // With h the hinge beyond the quartic, the hinge coefficient (the slope change) is
  // <h, y> / <h, h> and the squared residual it removes is <h, y>^2 / <h, h>.
  const CornerModel model = corner_model(w);
  const std::vector<double>& hinge = model.hinge;
  double hinge_norm2 = 0;
  for (double v : hinge) hinge_norm2 += v * v;
  const double min_dot = 5 * noise * std::sqrt(hinge_norm2);  // 25 variances removed
  const double min_change = tolerance / w;

  // Frames whose window holds a jump get no score; -1 marks a frame without one. `explained`:
  // whether the hinge removes at least half of the window's squared departure from the
  // quartic. Beside a corner, where a window sees it off centre, the hinge at f explains at
  // most 27% of it (w = 6 to 12), yet removes up to 30% of what it removes at the corner;
  // without this test such a side lobe would be reported when the corner itself is within w
  // of an end or a jump.
  std::vector<double> score(values.size(), -1.0);
  std::vector<unsigned char> explained(values.size(), 0);
  std::vector<double> window(2 * w + 1);
  std::vector<unsigned char> allowed(values.size(), 0);
  for (int f = w; f + w < n; ++f) allowed[f] = 1;
  for (int j : find_jumps(values, 4.0, jitter, 2 * tolerance)) {
    for (int f = std::max(0, j + 1 - w); f <= std::min(n - 1, j + w); ++f) allowed[f] = 0;
  }
  for (int f = w; f + w < n; ++f) {
    if (!allowed[f]) continue;
    // h is orthogonal to constants: subtracting values[f] changes nothing but rounding.
    for (int k = 0; k <= 2 * w; ++k) window[k] = values[f + k - w] - values[f];
    double dot = 0;
    for (int k = 0; k <= 2 * w; ++k) dot += hinge[k] * window[k];
    score[f] = std::abs(dot);
    for (const std::vector<double>& e : model.quartic) {
      double projection = 0;
      for (int k = 0; k <= 2 * w; ++k) projection += e[k] * window[k];
      for (int k = 0; k <= 2 * w; ++k) window[k] -= projection * e[k];
    }
    double departure = 0;
    for (double v : window) departure += v * v;
    explained[f] = dot * dot / hinge_norm2 >= 0.5 * departure;
  }

  // A curve whose slope is continuous but whose curvature jumps (a C1 spline's knot) is
  // explained better by a bend at or near f than by the hinge: that is no corner. Checked
  // only for the few frames that pass every other test.
  auto bends_better = [&](int f) {
    if (w < 4) return false;  // quartic and bends would fill the window: nothing to compare
    double dot = 0;
    for (int k = 0; k <= 2 * w; ++k) dot += hinge[k] * values[f + k - w];
    const double hinge_explains = dot * dot / hinge_norm2;
    for (const auto& pair : model.bends) {
      double bend_explains = 0;
      for (const std::vector<double>& bend : pair) {
        double bend_dot = 0;
        for (int k = 0; k <= 2 * w; ++k) bend_dot += bend[k] * values[f + k - w];
        bend_explains += bend_dot * bend_dot;
      }
      if (bend_explains >= hinge_explains) return true;
    }
    return false;
  };
  // A peak needs a score on both sides: at the first frame of a run of scores, a corner just
  // outside the run would be read there.
  for (int f = w + 1; f + w + 1 < n; ++f) {
    const double s = score[f];
    if (score[f - 1] < 0 || score[f + 1] < 0) continue;
    if (!(s > min_dot) || !(s / hinge_norm2 > min_change) || !explained[f]) continue;
    bool peak = true;
    for (int g = f - w; g <= f + w && peak; ++g) {
      peak = g < f ? score[g] < s : g == f || score[g] <= s;
    }
    if (peak && !bends_better(f)) corners.push_back(f);
  }
  return corners;
}

double output_noise(const Kernel& kernel, double noise) {
  double sum = 0;
  for (double w : kernel.taps) sum += w * w;
  return noise * std::sqrt(sum);
}

}  // namespace keyfit
