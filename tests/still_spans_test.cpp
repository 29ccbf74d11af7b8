// Still-span detection (src/fit/still_spans.h) on synthetic clips whose still spans are known.
#include "fit/still_spans.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit_support.h"
#include "keyfit/noise.h"

namespace keyfit::fit {
namespace {

constexpr double kNoise = 0.01;
constexpr int kMinFrames = 8;
constexpr int kWindow = 9;

using testing::target;

// Motion at one unit per frame, holding its value over each of `holds` ([first, last]), with
// Gaussian noise of deviation kNoise.
std::vector<double> ramp_with_holds(int frames, const std::vector<std::array<int, 2>>& holds,
                                    std::uint64_t seed) {
  GaussianNoise noise(seed);
  std::vector<double> data(frames);
  double value = 0;
  for (int f = 0; f < frames; ++f) {
    bool held = false;
    for (const auto& hold : holds) held = held || (f > hold[0] && f <= hold[1]);
    if (!held) value += 1.0;
    data[f] = value + kNoise * noise();
  }
  return data;
}

std::vector<std::array<int, 2>> spans_of(const std::vector<double>& data, double tolerance) {
  const ChannelTarget channel = target(data, tolerance, kNoise);
  return still_spans(std::span<const ChannelTarget>(&channel, 1), static_cast<int>(data.size()),
                     kMinFrames, kWindow);
}

TEST(StillSpans, FindsAHoldAtItsFrames) {
  const std::vector<double> data = ramp_with_holds(200, {{60, 119}}, 1);
  const auto spans = spans_of(data, 0.5);
  ASSERT_EQ(spans.size(), 1u);
  EXPECT_EQ(spans[0][0], 60);
  EXPECT_EQ(spans[0][1], 119);
}

TEST(StillSpans, FindsTwoHoldsApart) {
  const std::vector<double> data = ramp_with_holds(220, {{30, 70}, {120, 180}}, 2);
  const auto spans = spans_of(data, 0.5);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0], (std::array<int, 2>{30, 70}));
  EXPECT_EQ(spans[1], (std::array<int, 2>{120, 180}));
}

TEST(StillSpans, NoneInMovingData) {
  GaussianNoise noise(3);
  std::vector<double> wave(300);
  for (int f = 0; f < 300; ++f) wave[f] = 10 * std::sin(f / 8.0) + kNoise * noise();
  EXPECT_TRUE(spans_of(wave, 0.5).empty());
  EXPECT_TRUE(spans_of(ramp_with_holds(200, {}, 4), 0.5).empty());
}

TEST(StillSpans, SlowDriftWithinTheToleranceIsNoHold) {
  // A hundredth of a unit per frame stays within the tolerance for 40 frames but is far
  // beyond what the noise explains.
  GaussianNoise noise(5);
  std::vector<double> drift(120);
  for (int f = 0; f < 120; ++f) drift[f] = 0.01 * f + kNoise * noise();
  EXPECT_TRUE(spans_of(drift, 0.5).empty());
}

TEST(StillSpans, HoldShorterThanMinFramesIsNotFound) {
  const std::vector<double> data = ramp_with_holds(100, {{40, 45}}, 6);  // 6 frames
  EXPECT_TRUE(spans_of(data, 0.5).empty());
}

TEST(StillSpans, EveryChannelMustBeStill) {
  const std::vector<double> held = ramp_with_holds(200, {{60, 119}}, 7);
  const std::vector<double> moving = ramp_with_holds(200, {}, 8);
  const ChannelTarget channels[] = {target(held, 0.5, kNoise), target(moving, 0.5, kNoise)};
  EXPECT_TRUE(still_spans(channels, 200, kMinFrames, kWindow).empty());
  const ChannelTarget both_held[] = {target(held, 0.5, kNoise), target(held, 0.5, kNoise)};
  EXPECT_EQ(still_spans(both_held, 200, kMinFrames, kWindow).size(), 1u);
}

}  // namespace
}  // namespace keyfit::fit
