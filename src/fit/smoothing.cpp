#include "keyfit/fit/smoothing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "numerics/banded.h"

namespace keyfit {
namespace {

// The coefficients of the d-th forward difference: (Delta^d z)_i = sum_a c_a z_(i+a).
std::vector<double> difference_stencil(int order) {
  std::vector<double> c = {1.0};
  for (int d = 0; d < order; ++d) {  // multiply by (E - 1)
    std::vector<double> next(c.size() + 1, 0.0);
    for (std::size_t a = 0; a < c.size(); ++a) {
      next[a + 1] += c[a];
      next[a] -= c[a];
    }
    c = std::move(next);
  }
  return c;
}

// Per difference row i (stencil frames i .. i + d): kept unless it crosses a jump or has a
// corner strictly inside.
std::vector<unsigned char> kept_rows(int n, int order, const SmoothingBreaks& breaks) {
  const int rows = std::max(0, n - order);
  std::vector<unsigned char> kept(rows, 1);
  for (int j : breaks.jumps) {  // rows with i <= j and i + d >= j + 1
    for (int i = std::max(0, j - order + 1); i <= std::min(rows - 1, j); ++i) kept[i] = 0;
  }
  for (int f : breaks.corners) {  // rows with i < f < i + d
    for (int i = std::max(0, f - order + 1); i <= std::min(rows - 1, f - 1); ++i) kept[i] = 0;
  }
  return kept;
}

// The penalty of one smoothing problem, lambda aside: D'D as a lower band, per row i the
// entries (i, i - o) for o = 0 .. d.
struct Problem {
  int n = 0;
  int order = 2;
  std::vector<std::array<double, 5>> penalty;
};

Problem problem_of(int n, int order, const SmoothingBreaks& breaks) {
  Problem problem;
  problem.n = n;
  problem.order = std::clamp(order, 1, 4);
  const int d = problem.order;
  const std::vector<double> stencil = difference_stencil(d);
  const std::vector<unsigned char> kept = kept_rows(n, d, breaks);
  problem.penalty.assign(n, {});
  for (std::size_t row = 0; row < kept.size(); ++row) {
    if (!kept[row]) continue;
    const int i = static_cast<int>(row);
    for (int a = 0; a <= d; ++a) {
      for (int b = 0; b <= a; ++b) problem.penalty[i + a][a - b] += stencil[a] * stencil[b];
    }
  }
  return problem;
}

template <int P>
Smoothed solve_banded(std::span<const double> values, double lambda, const Problem& problem,
                      numerics::BandWorkspace& workspace) {
  numerics::BandedSpd<P, numerics::Factor::ldl> system(problem.n, workspace);
  for (int i = 0; i < problem.n; ++i) {
    for (int o = 0; o <= std::min(P, i); ++o) system.at(i, i - o) = lambda * problem.penalty[i][o];
    system.at(i, i) += 1.0;
  }
  system.factor();
  Smoothed result;
  result.values.assign(values.begin(), values.end());
  system.solve(result.values);
  result.lambda = lambda;
  result.order = P;
  result.dof = system.inverse_trace();
  return result;
}

Smoothed solve(std::span<const double> values, double lambda, const Problem& problem,
               numerics::BandWorkspace& workspace) {
  switch (problem.order) {
    case 1:
      return solve_banded<1>(values, lambda, problem, workspace);
    case 2:
      return solve_banded<2>(values, lambda, problem, workspace);
    case 3:
      return solve_banded<3>(values, lambda, problem, workspace);
    default:
      return solve_banded<4>(values, lambda, problem, workspace);
  }
}

// The lambda grid of smooth_by_cp: 10^(k/4) for k = kFirstStep .. kFirstStep + kSteps - 1.
constexpr int kFirstStep = -8;
constexpr int kSteps = 49;

}  // namespace

Smoothed whittaker_smooth(std::span<const double> values, double lambda, int order,
                          const SmoothingBreaks& breaks) {
  const int n = static_cast<int>(values.size());
  if (n == 0) return {};
  numerics::BandWorkspace workspace;
  return solve(values, std::max(lambda, 0.0), problem_of(n, order, breaks), workspace);
}

Smoothed smooth_by_cp(std::span<const double> values, double noise, const SmoothingBreaks& breaks) {
  const int n = static_cast<int>(values.size());
  if (!(noise > 0) || n < 5) {
    return {std::vector<double>(values.begin(), values.end()), 0.0, 2, static_cast<double>(n)};
  }
  const double variance = noise * noise;
  Smoothed best;
  double best_cp = std::numeric_limits<double>::infinity();
  numerics::BandWorkspace workspace;
  for (int order : {2, 3}) {
    const Problem problem = problem_of(n, order, breaks);
    // Cp at lambda = 10^(k/4): every decade first, then the half decades either side of the
    // best so far, then the quarter decades either side of the best of those.
    std::vector<double> cp_at(kSteps, std::numeric_limits<double>::quiet_NaN());
    auto evaluate = [&](int step) {
      if (step < 0 || step >= kSteps || !std::isnan(cp_at[step])) return;
      Smoothed trial = solve(values, std::pow(10.0, (step + kFirstStep) / 4.0), problem, workspace);
      double residual = 0;
      for (int i = 0; i < n; ++i) {
        residual += (values[i] - trial.values[i]) * (values[i] - trial.values[i]);
      }
      cp_at[step] = residual + 2 * variance * trial.dof;
      if (cp_at[step] < best_cp) {
        best_cp = cp_at[step];
        best = std::move(trial);
      }
    };
    auto best_step = [&] {
      int at = -1;
      for (int step = 0; step < kSteps; ++step) {
        if (!std::isnan(cp_at[step]) && (at < 0 || cp_at[step] < cp_at[at])) at = step;
      }
      return at;
    };
    for (int step = 0; step < kSteps; step += 4) evaluate(step);
    for (int half : {2, 1}) {
      const int centre = best_step();
      evaluate(centre - half);
      evaluate(centre + half);
    }
  }
  if (best.values.empty()) {  // no finite Cp: values that are not all finite
    return {std::vector<double>(values.begin(), values.end()), 0.0, 2, static_cast<double>(n)};
  }
  return best;
}

}  // namespace keyfit
