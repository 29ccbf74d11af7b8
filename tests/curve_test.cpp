#include "keyfit/curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace keyfit {
namespace {

HermiteSegment random_monotonic_segment(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (;;) {
    const double start = std::floor(unit(random) * 100);
    const double length = 1 + unit(random) * 40;
    HermiteSegment s{{start, unit(random) * 20 - 10},
                     {start + length, unit(random) * 20 - 10},
                     {unit(random) * 3 * length, unit(random) * 60 - 30},
                     {unit(random) * 3 * length, unit(random) * 60 - 30}};
    if (is_monotonic_segment(s)) return s;
  }
}

TEST(Curve, HermiteBasisMatchesThePapersMatrix) {
  // [u^3 u^2 u 1] * H with H = [[2,-2,1,1],[-3,3,-2,-1],[0,0,1,0],[1,0,0,0]].
  const double h[4][4] = {{2, -2, 1, 1}, {-3, 3, -2, -1}, {0, 0, 1, 0}, {1, 0, 0, 0}};
  for (double u : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    const double powers[4] = {u * u * u, u * u, u, 1};
    const auto basis = hermite_basis(u);
    for (int column = 0; column < 4; ++column) {
      double expected = 0;
      for (int row = 0; row < 4; ++row) expected += powers[row] * h[row][column];
      EXPECT_NEAR(basis[column], expected, 1e-15);
    }
  }
}

TEST(Curve, BezierFormEqualsHermiteForm) {
  std::mt19937_64 random(7);
  for (int trial = 0; trial < 100; ++trial) {
    const HermiteSegment hermite = random_monotonic_segment(random);
    const BezierSegment bezier = BezierSegment::from_hermite(hermite);
    for (double u = 0; u <= 1.0; u += 0.05) {
      EXPECT_NEAR(bezier.at(u).frame, hermite.at(u).frame, 1e-10);
      EXPECT_NEAR(bezier.at(u).value, hermite.at(u).value, 1e-10);
    }
  }
}

TEST(Curve, MonotonicCriterionMatchesTheDerivativeSign) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int monotonic = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double d = 10;
    const HermiteSegment s{{0, 0}, {d, 1}, {unit(random) * 40 - 5, 0}, {unit(random) * 40 - 5, 0}};
    bool positive = s.t0.frame > 0 && s.t1.frame > 0;
    for (double u = 0; u <= 1.0 && positive; u += 1e-4) {
      const double slope = (s.at(std::min(1.0, u + 1e-6)).frame - s.at(u).frame) / 1e-6;
      positive = slope > -1e-6;
    }
    // Near the boundary the sampled test and the closed form may disagree by rounding.
    const double a = s.t0.frame;
    const double b = s.t1.frame;
    if (a > 0 && b > 0 && std::abs(a + b - std::sqrt(a * b) - 3 * d) < 1e-3) continue;
    EXPECT_EQ(is_monotonic_segment(s), positive) << "a=" << a << " b=" << b;
    monotonic += positive;
  }
  EXPECT_GT(monotonic, 100);  // both outcomes were exercised
}

TEST(Curve, SolveParameterInvertsTheFramePart) {
  std::mt19937_64 random(3);
  for (int trial = 0; trial < 200; ++trial) {
    const HermiteSegment s = random_monotonic_segment(random);
    for (double u = 0; u <= 1.0; u += 0.01) {
      const double frame = s.at(u).frame;
      EXPECT_NEAR(s.at(solve_parameter(s, frame)).frame, frame, 1e-9);
    }
  }
}

TEST(Curve, SubdivisionAgreesWithExactEvaluation) {
  std::mt19937_64 random(5);
  for (double tolerance : {1e-2, 1e-3, 1e-5}) {
    double worst_frame_error = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const HermiteSegment s = random_monotonic_segment(random);
      const int first = static_cast<int>(std::ceil(s.p0.frame));
      const int last = static_cast<int>(std::floor(s.p1.frame));
      const int count = last - first + 1;
      std::vector<double> parameters(count);
      subdivide_parameters(s, first, count, tolerance, parameters);
      for (int i = 0; i < count; ++i) {
        const double exact = solve_parameter(s, first + i);
        // The subdivided parameter lands within the tolerance of the frame ...
        const double frame_error = std::abs(s.at(parameters[i]).frame - (first + i));
        worst_frame_error = std::max(worst_frame_error, frame_error);
        // ... so its value is off by at most the curve's slope times that.
        const double du = std::abs(parameters[i] - exact);
        EXPECT_NEAR(s.at(parameters[i]).value, s.at(exact).value,
                    1e-9 + 200 * du);  // value slope per unit u is below 200 here
      }
    }
    EXPECT_LE(worst_frame_error, tolerance);
  }
}

TEST(Curve, EvaluateHoldsOutsideTheKeysAndHitsTheKeys) {
  const std::vector<Key> keys = {
      {0, 1, {2, 0}, {2, 0}}, {6, 4, {6, 3}, {6, 3}}, {12, -2, {6, 0}, {6, 0}}};
  EXPECT_DOUBLE_EQ(evaluate(keys, -5), 1);
  EXPECT_DOUBLE_EQ(evaluate(keys, 0), 1);
  EXPECT_NEAR(evaluate(keys, 6), 4, 1e-12);
  EXPECT_DOUBLE_EQ(evaluate(keys, 12), -2);
  EXPECT_DOUBLE_EQ(evaluate(keys, 20), -2);
  std::vector<double> dense(15);
  sample(keys, dense);
  for (int f = 0; f < 15; ++f) EXPECT_NEAR(dense[f], evaluate(keys, f), 1e-12);
}

TEST(Curve, UniformTimeHandlesGiveTheStandardCubicHermite) {
  // Time handles equal to the interval make frame linear in u: then the value is the
  // textbook cubic Hermite in t with slopes tangent.value / interval.
  const double d = 8;
  const Key a{2, 1, {d, 4}, {d, 4}};
  const Key b{10, 3, {d, -8}, {d, -8}};
  const std::vector<Key> keys = {a, b};
  for (double t = 2; t <= 10; t += 0.5) {
    const double u = (t - 2) / d;
    const auto h = hermite_basis(u);
    EXPECT_NEAR(evaluate(keys, t), h[0] * 1 + h[1] * 3 + h[2] * 4 + h[3] * -8, 1e-10);
  }
}

}  // namespace
}  // namespace keyfit
