#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "keyfit/fit/signal.h"
#include "keyfit/noise.h"

namespace keyfit {
namespace {

void add_noise(std::vector<double>& values, double sigma, std::uint64_t seed) {
  GaussianNoise noise(seed);
  for (double& v : values) v += sigma * noise();
}

// The default method's automatic tolerance (README): (sqrt(2 ln N) + 0.5) jitter deviations.
double automatic_tolerance(std::size_t frames, double jitter) {
  return (std::sqrt(2 * std::log(static_cast<double>(frames))) + 0.5) * jitter;
}

// A continuous piecewise linear signal starting at 0 with slope `slope`, whose slope changes
// by change[i] at frame corner[i].
std::vector<double> piecewise_linear(int frames, double slope, const std::vector<int>& corner,
                                     const std::vector<double>& change) {
  std::vector<double> values(frames);
  for (int f = 0; f < frames; ++f) {
    double v = slope * f;
    for (std::size_t i = 0; i < corner.size(); ++i) v += change[i] * std::max(0, f - corner[i]);
    values[f] = v;
  }
  return values;
}

std::vector<double> v_shape(int frames, int apex) {
  std::vector<double> values(frames);
  for (int f = 0; f < frames; ++f) values[f] = std::abs(f - apex);
  return values;
}

TEST(Corners, CleanVShapeGivesExactlyItsApex) {
  const std::vector<double> values = v_shape(200, 100);
  for (int w : {3, 6, 8, 10, 12}) {
    EXPECT_EQ(find_corners(values, 0.0, 0.1, w), std::vector<int>{100}) << "w " << w;
  }
  // Tolerance 0: the noise floor is rounding (1e-9 of the largest value), the corner stays.
  EXPECT_EQ(find_corners(values, 0.0, 0.0, 8), std::vector<int>{100});
}

TEST(Corners, NoisyVShapeGivesItsApexWithinOneFrame) {
  // Slope change 2 per frame in noise of 0.1: the hinge coefficient's standard error at w = 8
  // is 1.48 x 0.1, so the corner is 13.5 standard errors strong. In clean data the score one
  // frame off the apex is 23% of the peak's (w = 8), so noise this small should not move it:
  // 200 of 200 seeds give exactly 100 (measured once, seeds 1 to 200). The contract under
  // noise is one frame (a weaker or rounded corner may move), asserted for every seed here,
  // with most seeds exact.
  int exact = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::vector<double> values = v_shape(200, 100);
    add_noise(values, 0.1, seed);
    const double jitter = estimate_jitter(values);
    const std::vector<int> corners =
        find_corners(values, jitter, automatic_tolerance(values.size(), jitter), 8);
    ASSERT_EQ(corners.size(), 1u) << "seed " << seed;
    EXPECT_LE(std::abs(corners[0] - 100), 1) << "seed " << seed;
    exact += corners[0] == 100;
  }
  EXPECT_GE(exact, 18);
}

TEST(Corners, SmoothSinesHaveNone) {
  // 1 Hz at 120 fps, amplitude 30, with capture-like noise: the curvature (up to 0.08 per
  // frame^2) is far above the noise, but no slope breaks.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::vector<double> values(1200);
    for (int f = 0; f < 1200; ++f) values[f] = 30 * std::sin(2 * M_PI * f / 120.0);
    add_noise(values, 0.25, seed);
    const double jitter = estimate_jitter(values);
    for (int w : {6, 8, 12}) {
      EXPECT_TRUE(
          find_corners(values, jitter, automatic_tolerance(values.size(), jitter), w).empty())
          << "seed " << seed << " w " << w;
    }
  }
  // Clean sines of 1 and 3 Hz held to half a unit: at w = 8 the quartic leaves an apparent
  // slope change of 0.017 per frame at 3 Hz (0.135 over the window), under the tolerance.
  for (double hz : {1.0, 3.0}) {
    std::vector<double> values(1200);
    for (int f = 0; f < 1200; ++f) values[f] = 30 * std::sin(2 * M_PI * hz * f / 120.0);
    EXPECT_TRUE(find_corners(values, 0.0, 0.5, 8).empty()) << hz << " Hz";
  }
}

TEST(Corners, ParabolaHasNone) {
  std::vector<double> values(200);
  for (int f = 0; f < 200; ++f) values[f] = 0.02 * (f - 100) * (f - 100);
  EXPECT_TRUE(find_corners(values, 0.0, 0.1, 8).empty());
  EXPECT_TRUE(find_corners(values, 0.0, 0.0, 8).empty());
  add_noise(values, 0.1, 7);
  const double jitter = estimate_jitter(values);
  EXPECT_TRUE(find_corners(values, jitter, automatic_tolerance(values.size(), jitter), 8).empty());
}

// A C1 spline (keys with shared tangents every 30 frames) has slope everywhere continuous but
// curvature jumps at its keys: those are bends, not corners, even at a tolerance of 1e-6.
TEST(Corners, CurvatureJumpsOfASmoothSplineAreNone) {
  std::vector<double> values(121);
  const double key_values[] = {0, 12, -3, 7, 1};
  const double slopes[] = {0.2, 0, -0.4, 0.3, 0};
  for (int f = 0; f <= 120; ++f) {
    const int k = std::min(f / 30, 3);
    const double u = (f - 30.0 * k) / 30;
    const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    values[f] = h00 * key_values[k] + h10 * 30 * slopes[k] + h01 * key_values[k + 1] +
                h11 * 30 * slopes[k + 1];
  }
  for (int w : {6, 8, 12}) EXPECT_TRUE(find_corners(values, 0.0, 1e-6, w).empty()) << w;
  // The same spline with one broken tangent at frame 60 has exactly that corner.
  for (int f = 60; f <= 120; ++f) values[f] += 0.5 * (f - 60);
  EXPECT_EQ(find_corners(values, 0.0, 1e-6, 8), std::vector<int>{60});
}

TEST(Corners, FindsEveryCornerOfAPiecewiseLine) {
  const std::vector<int> corner = {80, 200, 310};
  const std::vector<double> change = {0.6, -1.5, 3.0};
  std::vector<double> values = piecewise_linear(400, 0.3, corner, change);
  EXPECT_EQ(find_corners(values, 0.0, 0.2, 8), corner);
  // In noise of 0.05 the weakest corner is 0.6 / (1.48 x 0.05) = 8 standard errors strong.
  add_noise(values, 0.05, 11);
  const double jitter = estimate_jitter(values);
  const std::vector<int> noisy =
      find_corners(values, jitter, automatic_tolerance(values.size(), jitter), 8);
  ASSERT_EQ(noisy.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(noisy[i] - corner[i]), 1) << "corner " << i;
}

TEST(Corners, IgnoresCornersSmallerThanTheTolerance) {
  // Slope change x w against the tolerance 1 at w = 8: 0.1 x 8 = 0.8 is ignored, 0.15 x 8 =
  // 1.2 is not, though both are far beyond the noise floor (a hundredth of the tolerance).
  EXPECT_TRUE(find_corners(piecewise_linear(200, 0.5, {100}, {0.1}), 0.0, 1.0, 8).empty());
  EXPECT_EQ(find_corners(piecewise_linear(200, 0.5, {100}, {0.15}), 0.0, 1.0, 8),
            std::vector<int>{100});
}

TEST(Corners, NoCornerNextToAJump) {
  // A line with a step of 50 between frames 100 and 101 and a corner at 160: the jump is
  // find_jumps' (as the default method finds it), and only the corner is reported.
  std::vector<double> values = piecewise_linear(240, 0.2, {160}, {-1.0});
  for (int f = 101; f < 240; ++f) values[f] += 50;
  ASSERT_EQ(find_jumps(values, 4.0, 0.0, 0.2), std::vector<int>{100});
  EXPECT_EQ(find_corners(values, 0.0, 0.1, 8), std::vector<int>{160});
  // A corner within 8 frames of the jump's frames is dropped, one a frame further is kept.
  for (int apex : {93, 108}) {
    std::vector<double> near = piecewise_linear(240, 0.2, {apex}, {-1.0});
    for (int f = 101; f < 240; ++f) near[f] += 50;
    EXPECT_TRUE(find_corners(near, 0.0, 0.1, 8).empty()) << "apex " << apex;
  }
  for (int apex : {91, 110}) {
    std::vector<double> near = piecewise_linear(240, 0.2, {apex}, {-1.0});
    for (int f = 101; f < 240; ++f) near[f] += 50;
    EXPECT_EQ(find_corners(near, 0.0, 0.1, 8), std::vector<int>{apex}) << "apex " << apex;
  }
  add_noise(values, 0.05, 3);
  const double jitter = estimate_jitter(values);
  const std::vector<int> noisy =
      find_corners(values, jitter, automatic_tolerance(values.size(), jitter), 8);
  ASSERT_EQ(noisy.size(), 1u);
  EXPECT_LE(std::abs(noisy[0] - 160), 1);
}

TEST(Corners, NoneWhereTheWindowLeavesTheClip) {
  const int w = 8;
  // 2w + 3 frames: the one frame more than w from both ends is w + 1.
  EXPECT_EQ(find_corners(v_shape(2 * w + 3, w + 1), 0.0, 0.1, w), std::vector<int>{w + 1});
  EXPECT_TRUE(find_corners(v_shape(2 * w + 2, w + 1), 0.0, 0.1, w).empty());
  EXPECT_TRUE(find_corners(v_shape(2 * w + 1, w), 0.0, 0.1, w).empty());
  EXPECT_TRUE(find_corners(v_shape(5, 2), 0.0, 0.1, w).empty());
  EXPECT_TRUE(find_corners({}, 0.0, 0.1, w).empty());
  // A corner within w frames of either end is not reported, nor moved to the first frame the
  // window allows; one frame further in, it is.
  for (int apex : {w - 1, w, 199 - w, 200 - w}) {
    EXPECT_TRUE(find_corners(v_shape(200, apex), 0.0, 0.1, w).empty()) << "apex " << apex;
  }
  EXPECT_EQ(find_corners(v_shape(200, w + 1), 0.0, 0.1, w), std::vector<int>{w + 1});
  EXPECT_EQ(find_corners(v_shape(200, 198 - w), 0.0, 0.1, w), std::vector<int>{198 - w});
  // Fewer frames in a window than parameters of the model.
  EXPECT_TRUE(find_corners(v_shape(200, 100), 0.0, 0.1, 2).empty());
}

TEST(Corners, ConstantHasNone) {
  std::vector<double> values(300, 12.5);
  EXPECT_TRUE(find_corners(values, 0.0, 0.1, 8).empty());
  EXPECT_TRUE(find_corners(values, 0.0, 0.0, 8).empty());
  EXPECT_TRUE(find_corners(std::vector<double>(300, 0.0), 0.0, 0.0, 8).empty());
  add_noise(values, 0.1, 5);
  const double jitter = estimate_jitter(values);
  EXPECT_TRUE(find_corners(values, jitter, automatic_tolerance(values.size(), jitter), 8).empty());
}

}  // namespace
}  // namespace keyfit
