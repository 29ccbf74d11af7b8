// The numerics unit (src/numerics): the banded solver against Eigen's dense solve, the small
// dense solve, and the median.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "numerics/banded.h"
#include "numerics/robust_stats.h"
#include "numerics/small_dense.h"

namespace keyfit::numerics {
namespace {

// A random symmetric positive definite matrix of half-bandwidth p: B'B + I for a banded B
// with entries in [-1, 1] has that band and every eigenvalue >= 1.
Eigen::MatrixXd random_band(int n, int p, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
  const int half = p / 2;
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - half); j <= std::min(n - 1, i + p - half); ++j) {
      b(i, j) = uniform(engine);
    }
  }
  return b.transpose() * b + Eigen::MatrixXd::Identity(n, n);
}

Eigen::VectorXd random_vector(int n, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = uniform(engine);
  return v;
}

template <int P, Factor F>
std::vector<double> banded_solve(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                 BandWorkspace& workspace, double* trace = nullptr) {
  const int n = static_cast<int>(a.rows());
  BandedSpd<P, F> system(n, workspace);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - P); j <= i; ++j) system.at(i, j) = a(i, j);
  }
  system.factor();
  std::vector<double> x(b.data(), b.data() + n);
  system.solve(x);
  if constexpr (F == Factor::ldl) {
    if (trace) *trace = system.inverse_trace();
  }
  return x;
}

template <int P, Factor F>
void expect_matches_dense(int n, std::uint64_t seed) {
  const Eigen::MatrixXd a = random_band(n, P, seed);
  const Eigen::VectorXd b = random_vector(n, seed + 1);
  const Eigen::VectorXd expected = a.ldlt().solve(b);
  BandWorkspace workspace;
  double trace = 0;
  const std::vector<double> x = banded_solve<P, F>(a, b, workspace, &trace);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], expected(i), 1e-12) << "n " << n << " i " << i;
  if constexpr (F == Factor::ldl) {
    EXPECT_NEAR(trace, a.inverse().trace(), 1e-11);
  }
}

TEST(BandedSpd, CholeskyMatchesDenseSolve) {
  for (int n : {1, 2, 5, 6, 17, 40}) {
    expect_matches_dense<1, Factor::cholesky>(n, 10u + n);
    expect_matches_dense<5, Factor::cholesky>(n, 20u + n);
  }
}

TEST(BandedSpd, LdlMatchesDenseSolveAndInverseTrace) {
  for (int n : {1, 2, 5, 6, 17, 40}) {
    expect_matches_dense<1, Factor::ldl>(n, 30u + n);
    expect_matches_dense<2, Factor::ldl>(n, 40u + n);
    expect_matches_dense<4, Factor::ldl>(n, 50u + n);
  }
}

TEST(BandedSpd, EitherTriangleIsTheSameEntry) {
  BandWorkspace workspace;
  BandedSpd<2, Factor::cholesky> system(4, workspace);
  system.at(1, 3) = 7.0;
  EXPECT_EQ(system.at(3, 1), 7.0);
}

TEST(BandedSpd, WorkspaceIsClearedForTheNextSystem) {
  BandWorkspace workspace;
  {
    BandedSpd<1, Factor::cholesky> first(3, workspace);
    first.at(0, 0) = first.at(1, 1) = first.at(2, 2) = 5.0;
    first.factor();
  }
  BandedSpd<1, Factor::cholesky> second(3, workspace);  // the identity times 4, tridiagonal
  for (int i = 0; i < 3; ++i) second.at(i, i) += 4.0;
  second.factor();
  std::vector<double> x = {4.0, 8.0, -12.0};
  second.solve(x);
  EXPECT_DOUBLE_EQ(x[0], 1.0);
  EXPECT_DOUBLE_EQ(x[1], 2.0);
  EXPECT_DOUBLE_EQ(x[2], -3.0);
}

TEST(SmallDense, CholeskySolveMatchesEigen) {
  const Eigen::MatrixXd a = random_band(4, 3, 7);  // full 4 x 4
  const Eigen::VectorXd b = random_vector(4, 8);
  SmallMatrix<4> upper{};
  SmallVector<4> r{};
  for (int i = 0; i < 4; ++i) {
    r[i] = b(i);
    for (int j = i; j < 4; ++j) upper[i][j] = a(i, j);  // the lower triangle is not read
  }
  const SmallVector<4> x = cholesky_solve<4>(upper, r, 1e-18);
  const Eigen::VectorXd expected = a.llt().solve(b);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], expected(i), 1e-13);
}

TEST(SmallDense, SingularSystemStaysFinite) {
  SmallMatrix<2> a = {{{1.0, 1.0}, {1.0, 1.0}}};  // rank one
  const SmallVector<2> x = cholesky_solve<2>(a, {2.0, 2.0}, 1e-18);
  EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]));
}

TEST(RobustStats, MedianOfOddEvenAndDuplicateValues) {
  std::vector<double> odd = {5, 1, 4, 2, 3};
  EXPECT_EQ(median(odd), 3.0);
  std::vector<double> even = {4, 1, 3, 2};
  EXPECT_EQ(median(even), 2.5);
  std::vector<double> duplicates = {7, 7, 1, 7, 1, 1};
  EXPECT_EQ(median(duplicates), 4.0);
  std::vector<double> same = {2, 2, 2, 2};
  EXPECT_EQ(median(same), 2.0);
  std::vector<double> one = {-1.5};
  EXPECT_EQ(median(one), -1.5);
  std::vector<double> none;
  EXPECT_EQ(median(none), 0.0);
}

TEST(RobustStats, UpperMedianTakesTheUpperMiddle) {
  std::vector<double> even = {4, 1, 3, 2};
  EXPECT_EQ(upper_median(even), 3.0);
  std::vector<double> odd = {9, -1, 0};
  EXPECT_EQ(upper_median(odd), 0.0);
  std::vector<double> duplicates = {1, 5, 5, 1};
  EXPECT_EQ(upper_median(duplicates), 5.0);
}

TEST(RobustStats, RobustDeviationIgnoresOutliers) {
  // The median is 10.5; the deviations from it 0.5, 0.5, 1.5, 1.5, 2.5 and the outlier's.
  const std::vector<double> values = {10, 9, 11, 8, 12, 1000};
  EXPECT_DOUBLE_EQ(robust_deviation(values), kMadToDeviation * 1.5);
  const std::vector<double> odd = {10, 9, 11, 8, 12, 1000, -1000};
  EXPECT_DOUBLE_EQ(robust_deviation(odd), kMadToDeviation * 2.0);
}

}  // namespace
}  // namespace keyfit::numerics
