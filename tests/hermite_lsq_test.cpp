// The exact least squares of a channel's keys (src/fit/hermite_lsq.h): curves it can express
// come back exactly, and in general it is the dense normal-equation solve.
#include "fit/hermite_lsq.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

namespace keyfit::fit {
namespace {

KeyLayout layout_of(std::vector<int> frames) {
  KeyLayout layout;
  layout.frames = std::move(frames);
  layout.set_uniform_handles();
  return layout;
}

KeyValues keys_of(std::vector<double> value, std::vector<double> slope) {
  KeyValues values;
  values.value = std::move(value);
  values.slope_in = slope;
  values.slope_out = std::move(slope);
  return values;
}

std::vector<double> curve_of(const KeyLayout& layout, const KeyValues& values) {
  std::vector<double> out(layout.frames.back() - layout.frames.front() + 1);
  evaluate_layout(layout, values, 0, layout.key_count() - 1, out);
  return out;
}

// The weak slope prior is the true slopes, so that it pulls nowhere (with a prior of zero it
// moves slopes by about 1e-7 here).
void expect_recovered(const KeyLayout& layout, const KeyValues& truth) {
  const std::vector<double> data = curve_of(layout, truth);
  std::vector<double> prior(data.size(), 0.0);
  for (int k = 0; k < layout.key_count(); ++k) prior[layout.frames[k]] = truth.slope_in[k];
  KeyValues fitted;
  solve_values(data, layout, prior, {}, 0, layout.key_count() - 1, fitted);
  for (int k = 0; k < layout.key_count(); ++k) {
    EXPECT_NEAR(fitted.value[k], truth.value[k], 1e-9) << "key " << k;
    EXPECT_NEAR(fitted.slope_in[k], truth.slope_in[k], 1e-9) << "key " << k;
    EXPECT_NEAR(fitted.slope_out[k], truth.slope_out[k], 1e-9) << "key " << k;
  }
}

TEST(HermiteLsq, RecoversKeysOfItsOwnCurve) {
  expect_recovered(layout_of({0, 10, 25, 40, 41, 60}),
                   keys_of({1.0, -2.0, 3.5, 0.0, 0.25, 4.0}, {0.3, -0.1, 0.0, 0.2, 0.2, -0.5}));
}

TEST(HermiteLsq, RecoversKeysWithFreeTimeHandles) {
  KeyLayout layout = layout_of({0, 12, 30});
  layout.out_handle = {8.0, 25.0};
  layout.in_handle = {15.0, 10.0};
  layout.refresh_parameters(0);
  layout.refresh_parameters(1);
  ASSERT_FALSE(layout.parameters[0].empty());
  expect_recovered(layout, keys_of({0.0, 5.0, -1.0}, {0.5, 0.1, -0.4}));
}

TEST(HermiteLsq, CornerKeyGetsSeparateSlopes) {
  const KeyLayout layout = layout_of({0, 10, 20});
  std::vector<double> data(21);
  for (int f = 0; f <= 20; ++f) data[f] = std::abs(f - 10.0);
  KeyValues fitted;
  fitted.corner = {0, 1, 0};
  solve_values(data, layout, {}, {}, 0, 2, fitted);
  // The slope prior (zero here) pulls the slopes by about 1e-6 of their size.
  EXPECT_NEAR(fitted.value[1], 0.0, 1e-5);
  EXPECT_NEAR(fitted.slope_in[1], -1.0, 1e-5);
  EXPECT_NEAR(fitted.slope_out[1], 1.0, 1e-5);
  EXPECT_NEAR(fitted.slope_out[0], -1.0, 1e-5);
  EXPECT_NEAR(fitted.slope_in[2], 1.0, 1e-5);
}

TEST(HermiteLsq, FixedKeySplitsTheProblem) {
  const KeyLayout layout = layout_of({0, 10, 20});
  std::vector<double> data(21, 2.0);
  KeyValues left = keys_of({0.0, 30.0, 0.0}, {0.0, 2.0, 0.0});
  FixedKeys fixed;
  fixed.fixed = {0, 1, 0};
  solve_values(data, layout, {}, fixed, 0, 2, left);
  EXPECT_EQ(left.value[1], 30.0);
  EXPECT_EQ(left.slope_in[1], 2.0);
  // With key 1 fixed, the data after it do not move key 0.
  for (int f = 11; f <= 20; ++f) data[f] = -f;
  KeyValues changed = keys_of({0.0, 30.0, 0.0}, {0.0, 2.0, 0.0});
  solve_values(data, layout, {}, fixed, 0, 2, changed);
  EXPECT_DOUBLE_EQ(changed.value[0], left.value[0]);
  EXPECT_DOUBLE_EQ(changed.slope_out[0], left.slope_out[0]);
  EXPECT_NE(changed.value[2], left.value[2]);
}

// The same problem written out densely: a row of Hermite weights per frame, plus the weak
// priors solve_values adds (slopes towards slope_prior, values towards 0), solved from the
// normal equations by Eigen.
Eigen::VectorXd dense_solve(const std::vector<double>& data, const KeyLayout& layout,
                            const std::vector<double>& prior) {
  const int keys = layout.key_count();
  const int frames = layout.frames.back() + 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(frames, 2 * keys);
  for (int k = 0; k + 1 < keys; ++k) {
    const int end = k + 2 == keys ? layout.frames[k + 1] : layout.frames[k + 1] - 1;
    for (int f = layout.frames[k]; f <= end; ++f) {
      const auto h = hermite_basis(segment_parameter(layout, k, f));
      a(f, 2 * k) = h[0];
      a(f, 2 * k + 1) = h[2] * layout.out_handle[k];
      a(f, 2 * k + 2) = h[1];
      a(f, 2 * k + 3) = h[3] * layout.in_handle[k];
    }
  }
  const Eigen::Map<const Eigen::VectorXd> y(data.data(), frames);
  Eigen::MatrixXd normal = a.transpose() * a;
  Eigen::VectorXd rhs = a.transpose() * y;
  for (int k = 0; k < keys; ++k) {
    double handle = 1.0;
    if (k > 0) handle = std::max(handle, layout.in_handle[k - 1]);
    if (k + 1 < keys) handle = std::max(handle, layout.out_handle[k]);
    const double weight = 1e-8 * handle * handle;
    normal(2 * k + 1, 2 * k + 1) += weight;
    rhs(2 * k + 1) += weight * prior[layout.frames[k]];
    normal(2 * k, 2 * k) += 1e-12;
  }
  return normal.ldlt().solve(rhs);
}

TEST(HermiteLsq, MatchesDenseNormalEquationsOnRandomCases) {
  std::mt19937_64 engine(2024);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> gap(1, 9);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<int> frames = {0};
    const int keys = 2 + trial % 5;
    while (static_cast<int>(frames.size()) < keys) frames.push_back(frames.back() + gap(engine));
    const KeyLayout layout = layout_of(frames);
    std::vector<double> data(frames.back() + 1), prior(frames.back() + 1);
    for (double& v : data) v = uniform(engine);
    for (double& v : prior) v = uniform(engine);
    KeyValues fitted;
    solve_values(data, layout, prior, {}, 0, keys - 1, fitted);
    const Eigen::VectorXd expected = dense_solve(data, layout, prior);
    for (int k = 0; k < keys; ++k) {
      EXPECT_NEAR(fitted.value[k], expected(2 * k), 1e-7) << "trial " << trial << " key " << k;
      EXPECT_NEAR(fitted.slope_in[k], expected(2 * k + 1), 1e-7)
          << "trial " << trial << " key " << k;
    }
  }
}

}  // namespace
}  // namespace keyfit::fit
