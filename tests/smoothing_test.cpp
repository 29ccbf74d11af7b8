#include "keyfit/fit/smoothing.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "keyfit/noise.h"

namespace keyfit {
namespace {

// The smoother written out densely: A = I + lambda D'D with D the d-th differences of the
// kept rows, z = A^-1 x, dof = trace(A^-1).
Smoothed dense_smooth(const std::vector<double>& x, double lambda, int order,
                      const SmoothingBreaks& breaks) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n - order, n);
  for (int i = 0; i + order < n; ++i) {
    bool kept = true;
    for (int j : breaks.jumps) kept = kept && !(i <= j && i + order >= j + 1);
    for (int f : breaks.corners) kept = kept && !(i < f && f < i + order);
    if (!kept) continue;
    for (int a = 0; a <= order; ++a) {  // binomial coefficients with alternating sign
      double c = 1;
      for (int k = 0; k < a; ++k) c = c * (order - k) / (k + 1);
      d(i, i + a) = ((order - a) % 2 ? -1.0 : 1.0) * c;
    }
  }
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) + lambda * d.transpose() * d;
  const Eigen::MatrixXd inverse = a.inverse();
  const Eigen::VectorXd z = inverse * Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  return {std::vector<double>(z.data(), z.data() + n), lambda, order, inverse.trace()};
}

std::vector<double> noisy_wave(int n, double noise, std::uint64_t seed,
                               std::vector<double>* clean = nullptr) {
  GaussianNoise gaussian(seed);
  std::vector<double> x(n);
  for (int f = 0; f < n; ++f) {
    const double truth = 20 * std::sin(f * 2 * std::numbers::pi / 240) + 5 * std::cos(f * 0.05);
    if (clean) clean->push_back(truth);
    x[f] = truth + noise * gaussian();
  }
  return x;
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum / static_cast<double>(a.size()));
}

TEST(Smoothing, BandedSolveAndTraceEqualTheDenseOnes) {
  const std::vector<double> x = noisy_wave(40, 1.0, 7);
  const SmoothingBreaks breaks{{12}, {25}};
  for (int order = 1; order <= 4; ++order) {
    for (double lambda : {0.0, 0.3, 10.0, 1e4}) {
      for (const SmoothingBreaks& b : {SmoothingBreaks{}, breaks}) {
        const Smoothed banded = whittaker_smooth(x, lambda, order, b);
        const Smoothed dense = dense_smooth(x, lambda, order, b);
        ASSERT_EQ(banded.values.size(), x.size());
        EXPECT_EQ(banded.order, order);
        EXPECT_NEAR(banded.dof, dense.dof, 1e-8) << order << " " << lambda;
        for (std::size_t i = 0; i < x.size(); ++i) {
          EXPECT_NEAR(banded.values[i], dense.values[i], 1e-9 * 30) << order << " " << lambda;
        }
      }
    }
  }
}

TEST(Smoothing, NoPenaltyKeepsTheData) {
  const std::vector<double> x = noisy_wave(100, 1.0, 3);
  const Smoothed smoothed = whittaker_smooth(x, 0.0, 3);
  EXPECT_NEAR(smoothed.dof, 100.0, 1e-9);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(smoothed.values[i], x[i], 1e-12);
}

TEST(Smoothing, PolynomialsBelowTheOrderPassUnchanged) {
  std::vector<double> quadratic(500);
  for (int f = 0; f < 500; ++f) quadratic[f] = 3 - 0.2 * f + 0.001 * f * f;
  const Smoothed smoothed = whittaker_smooth(quadratic, 1e6, 3);
  for (int f = 0; f < 500; ++f) EXPECT_NEAR(smoothed.values[f], quadratic[f], 1e-6) << f;
  // A strong penalty leaves only the polynomials: dof tends to the order (over 60 frames the
  // smoothest other shape is damped by 1 + 1e10 (pi / 60)^6, about 200).
  const double dof = whittaker_smooth(noisy_wave(60, 1.0, 1), 1e10, 3).dof;
  EXPECT_GT(dof, 3.0);
  EXPECT_LT(dof, 3.05);
  // The same quadratic through second differences is bent: the test can tell.
  const Smoothed bent = whittaker_smooth(quadratic, 1e6, 2);
  EXPECT_GT(rms_difference(bent.values, quadratic), 0.1);
}

TEST(Smoothing, JumpsAndCornersAreKeptWhereBroken) {
  std::vector<double> step(200);
  std::vector<double> vee(200);
  for (int f = 0; f < 200; ++f) {
    step[f] = f <= 99 ? 0.0 : 10.0;    // jumps between frames 99 and 100
    vee[f] = std::abs(f - 120) * 0.5;  // its slope breaks at frame 120
  }
  const Smoothed apart = whittaker_smooth(step, 1e4, 2, {{99}, {}});
  const Smoothed kinked = whittaker_smooth(vee, 1e4, 2, {{}, {120}});
  for (int f = 0; f < 200; ++f) {
    EXPECT_NEAR(apart.values[f], step[f], 1e-7) << f;
    EXPECT_NEAR(kinked.values[f], vee[f], 1e-7) << f;
  }
  // Unbroken, the same penalty smears them.
  EXPECT_GT(std::abs(whittaker_smooth(step, 1e4, 2).values[99]), 1.0);
  EXPECT_GT(whittaker_smooth(vee, 1e4, 2).values[120], 0.5);
}

TEST(Smoothing, CpComesCloseToTheBestLambdaInHindsight) {
  for (std::uint64_t seed : {1, 2, 3}) {
    std::vector<double> clean;
    const std::vector<double> x = noisy_wave(1200, 0.5, seed, &clean);
    const Smoothed chosen = smooth_by_cp(x, 0.5);
    double best = INFINITY;
    for (int order : {2, 3}) {
      for (int k = -8; k <= 40; ++k) {
        best = std::min(
            best, rms_difference(whittaker_smooth(x, std::pow(10, k / 4.0), order).values, clean));
      }
    }
    const double error = rms_difference(chosen.values, clean);
    EXPECT_LT(error, 1.1 * best) << seed;
    EXPECT_LT(error, 0.5 / 4) << seed;  // far closer to the clean wave than the noise is
    EXPECT_GT(chosen.dof, 3.0);
    EXPECT_LT(chosen.dof, 100.0);
  }
}

TEST(Smoothing, WithoutNoiseTheDataStay) {
  const std::vector<double> x = noisy_wave(300, 1.0, 5);
  const Smoothed smoothed = smooth_by_cp(x, 0.0);
  EXPECT_EQ(smoothed.values, x);
  EXPECT_EQ(smoothed.dof, 300.0);
  EXPECT_TRUE(smooth_by_cp({}, 1.0).values.empty());
  EXPECT_TRUE(whittaker_smooth({}, 1.0, 2).values.empty());
  const std::vector<double> two = {1.0, 2.0};
  EXPECT_EQ(smooth_by_cp(two, 1.0).values, two);
  EXPECT_EQ(whittaker_smooth(two, 5.0, 3).values, two);  // no difference row fits
  std::vector<double> broken = x;
  broken[7] = NAN;
  EXPECT_EQ(smooth_by_cp(broken, 1.0).values.size(), broken.size());
  EXPECT_TRUE(std::isnan(smooth_by_cp(broken, 1.0).values[7]));
}

}  // namespace
}  // namespace keyfit
