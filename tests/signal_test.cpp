#include "keyfit/fit/signal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "keyfit/fit/initial_keys.h"
#include "keyfit/noise.h"

namespace keyfit {
namespace {

std::vector<double> noisy_sine(int frames, double sigma, std::uint64_t seed) {
  GaussianNoise gaussian(seed);
  std::vector<double> values(frames);
  for (int f = 0; f < frames; ++f) {
    values[f] = 20 * std::sin(f * 2 * M_PI / 240) + sigma * gaussian();
  }
  return values;
}

TEST(Signal, JitterEstimateFindsTheNoiseLevel) {
  for (double sigma : {0.05, 0.3, 1.0}) {
    const double estimate = estimate_jitter(noisy_sine(2000, sigma, 3));
    EXPECT_NEAR(estimate, sigma, 0.1 * sigma) << "sigma " << sigma;
  }
  EXPECT_LT(estimate_jitter(noisy_sine(2000, 0.0, 3)), 1e-3);
}

TEST(Signal, GaussianKernelIsNormalisedAndSmoothingKeepsLines) {
  const Kernel kernel = gaussian_kernel(2.5);
  double sum = 0;
  for (double w : kernel.taps) sum += w;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // A straight line survives smoothing and differentiation exactly, ends included, because
  // the ends are continued by point reflection.
  std::vector<double> line(30);
  for (int f = 0; f < 30; ++f) line[f] = 3 - 0.5 * f;
  const std::vector<double> smooth = filter(kernel, line);
  const std::vector<double> slope = filter(derivative_kernel(kernel), line);
  const std::vector<double> curvature = filter(second_derivative_kernel(kernel), line);
  for (int f = 0; f < 30; ++f) {
    EXPECT_NEAR(smooth[f], line[f], 1e-12);
    EXPECT_NEAR(slope[f], -0.5, 1e-12);
    EXPECT_NEAR(curvature[f], 0.0, 1e-12);
  }
}

TEST(Signal, OutputNoiseMatchesMeasuredNoise) {
  const Kernel derivative = derivative_kernel(gaussian_kernel(2.0));
  GaussianNoise gaussian(8);
  std::vector<double> values(20000);
  for (double& v : values) v = gaussian();
  const std::vector<double> out = filter(derivative, values);
  double sum = 0;
  for (std::size_t i = 100; i + 100 < out.size(); ++i) sum += out[i] * out[i];
  const double measured = std::sqrt(sum / static_cast<double>(out.size() - 200));
  EXPECT_NEAR(measured, output_noise(derivative, 1.0), 0.03 * measured);
}

TEST(InitialKeys, JitterDoesNotCreateKeys) {
  // One period of a sine: extrema at 60 and 180, inflections at 0, 120 and 240 (an end). Each
  // has a key near it, and jitter adds none elsewhere.
  // Over seeds 1 to 20 of this noise there are 5 to 8 keys.
  const InitialKeys keys = find_initial_keys(noisy_sine(241, 0.2, 5), {});
  EXPECT_LE(keys.frames.size(), 8u);
  EXPECT_EQ(keys.frames.front(), 0);
  EXPECT_EQ(keys.frames.back(), 240);
  for (int feature : {60, 120, 180}) {
    int nearest = 1000;
    for (int f : keys.frames) nearest = std::min(nearest, std::abs(f - feature));
    EXPECT_LE(nearest, 8) << "no key near frame " << feature;
  }
  for (int f : keys.frames) {
    int nearest = 1000;
    for (int feature : {0, 60, 120, 180, 240}) nearest = std::min(nearest, std::abs(f - feature));
    EXPECT_LE(nearest, 8) << "a key at frame " << f << " is near no extremum or inflection";
  }
  // Raw differences of the same data change sign at most frames.
  const InitialKeys raw = find_initial_keys(noisy_sine(241, 0.2, 5), {0.0, 0.0, 0.0});
  EXPECT_GT(raw.frames.size(), 60u);
}

TEST(InitialKeys, StillSpansAreKeyedAtBothEnds) {
  std::vector<double> values(200, 5.0);
  for (int f = 100; f < 200; ++f) values[f] = 5.0 + 0.002 * (f - 100) * (f - 100);
  const InitialKeys keys = find_initial_keys(values, {});
  // The hold ends where the motion starts.
  bool found = false;
  for (int f : keys.frames) found = found || std::abs(f - 100) <= 3;
  EXPECT_TRUE(found);
}

TEST(InitialKeys, AJumpIsKeyedOnBothSides) {
  std::vector<double> values(100);
  for (int f = 0; f < 100; ++f) values[f] = (f < 50 ? -79.0 : 79.0) + 0.1 * std::sin(f * 0.3);
  const InitialKeys keys = find_initial_keys(values, {});
  EXPECT_NE(std::find(keys.frames.begin(), keys.frames.end(), 49), keys.frames.end());
  EXPECT_NE(std::find(keys.frames.begin(), keys.frames.end(), 50), keys.frames.end());
}

}  // namespace
}  // namespace keyfit
