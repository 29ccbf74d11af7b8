// Unwrapping Euler angles and differences modulo 360.
#include "keyfit/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "test_support.h"

namespace keyfit {
namespace {

// How far `value` is from a whole number of turns, in degrees.
double off_whole_turns(double value) {
  return std::abs(value - 360.0 * std::round(value / 360.0));
}

std::vector<double> unwrapped(std::vector<double> degrees) {
  unwrap_angles(degrees);
  return degrees;
}

TEST(Rotation, UnwrapRemovesTurnJumps) {
  EXPECT_EQ(unwrapped({170, -170}), (std::vector<double>{170, 190}));
  EXPECT_EQ(unwrapped({0, 359}), (std::vector<double>{0, -1}));
  EXPECT_EQ(unwrapped({10, 370, 730, -350}), (std::vector<double>{10, 10, 10, 10}));
  EXPECT_EQ(unwrapped({-179, 179, -179, 179}), (std::vector<double>{-179, -181, -179, -181}));
  EXPECT_EQ(unwrapped({90, 180, 270, 0, 90}), (std::vector<double>{90, 180, 270, 360, 450}));
  // Steps of up to 180 degrees are motion, not wraps.
  EXPECT_EQ(unwrapped({0, 179, 0, -179}), (std::vector<double>{0, 179, 0, -179}));
}

// A flip by exactly half a turn (Kinect writes 0, -180, 180, -180) is unwrapped upwards, and
// unwrapping the result again changes nothing: reduce() may be given unwrapped clips.
TEST(Rotation, UnwrapOfHalfTurnStepsIsIdempotent) {
  const std::vector<double> flips = {0, -180, 180, -180, 0, 180};
  const std::vector<double> once = unwrapped(flips);
  EXPECT_EQ(once, (std::vector<double>{0, 180, 180, 180, 360, 540}));
  EXPECT_EQ(unwrapped(once), once);
  EXPECT_EQ(unwrapped({360, -180}), (std::vector<double>{360, 540}));
  EXPECT_EQ(unwrapped({360, 540}), (std::vector<double>{360, 540}));
  EXPECT_EQ(unwrapped({360, 180}), (std::vector<double>{360, 540}));
}

TEST(Rotation, UnwrapKeepsTheFirstSampleAndShortInputs) {
  EXPECT_EQ(unwrapped({}), std::vector<double>{});
  EXPECT_EQ(unwrapped({725}), std::vector<double>{725});
  EXPECT_EQ(unwrapped({725, 5}).front(), 725);
  EXPECT_EQ(unwrapped({725, 5}).back(), 725);
}

TEST(Rotation, UnwrapPropertiesOnRandomWrappedWalks) {
  std::mt19937 random(12345);
  std::uniform_real_distribution<double> step(-170, 170);
  std::uniform_int_distribution<int> turns(-3, 3);
  for (int round = 0; round < 200; ++round) {
    std::vector<double> walk = {std::uniform_real_distribution<double>(-180, 180)(random)};
    for (int i = 1; i < 300; ++i) walk.push_back(walk.back() + step(random));
    // Wrapped as a file would store them, plus stray whole turns.
    std::vector<double> stored;
    for (double angle : walk) {
      stored.push_back(std::remainder(angle, 360.0) + 360.0 * turns(random));
    }
    const std::vector<double> result = unwrapped(stored);
    ASSERT_EQ(result.size(), stored.size());
    EXPECT_EQ(result.front(), stored.front());
    const double shift = stored.front() - walk.front();  // a whole number of turns
    for (std::size_t i = 0; i < result.size(); ++i) {
      EXPECT_LT(off_whole_turns(result[i] - stored[i]), 1e-9) << i;
      if (i > 0) {
        EXPECT_LE(std::abs(result[i] - result[i - 1]), 180.0) << i;
      }
      // The walk's steps are under 180, so unwrapping recovers it up to the first sample's turns.
      EXPECT_NEAR(result[i], walk[i] + shift, 1e-9) << i;
    }
  }
}

TEST(Rotation, UnwrapRotationsLeavesTranslationsAlone) {
  using enum ChannelType;
  Clip clip = testing::one_joint_clip(
      {x_position, z_rotation, x_rotation, y_rotation, y_position, z_position},
      {{0, 300, -300},     // x position
       {170, -170, 170},   // z rotation
       {0, 359, 718},      // x rotation
       {10, 20, 30},       // y rotation
       {-179, 179, -179},  // y position
       {720, 0, -720}});   // z position
  unwrap_rotations(clip);
  EXPECT_EQ(clip.samples, (std::vector<double>{0, 300, -300, 170, 190, 170, 0, -1, -2, 10, 20, 30,
                                               -179, 179, -179, 720, 0, -720}));
}

TEST(Rotation, AngleDifferenceExamples) {
  EXPECT_EQ(angle_difference(10, 350), 20);
  EXPECT_EQ(angle_difference(350, 10), -20);
  EXPECT_EQ(angle_difference(0, 0), 0);
  EXPECT_EQ(angle_difference(720.25, 0), 0.25);
  EXPECT_EQ(angle_difference(179.5, -179.5), -1);
  EXPECT_EQ(angle_difference(-179.5, 179.5), 1);
  // Half a turn is -180: the range is [-180, 180).
  EXPECT_EQ(angle_difference(180, 0), -180);
  EXPECT_EQ(angle_difference(0, 180), -180);
  EXPECT_EQ(angle_difference(540, 0), -180);
  EXPECT_EQ(angle_difference(-540, 0), -180);
  EXPECT_EQ(angle_difference(0, 540), -180);
}

TEST(Rotation, AngleDifferenceIsInRangeAndCongruent) {
  std::mt19937 random(99);
  std::uniform_real_distribution<double> angle(-2000, 2000);
  for (int i = 0; i < 100000; ++i) {
    const double a = angle(random);
    const double b =
        i % 10 == 0 ? a + 180.0 * std::uniform_int_distribution<int>(-8, 8)(random) : angle(random);
    const double d = angle_difference(a, b);
    ASSERT_GE(d, -180.0) << a << " " << b;
    ASSERT_LT(d, 180.0) << a << " " << b;
    ASSERT_LT(off_whole_turns(a - b - d), 1e-9) << a << " " << b;
  }
}

}  // namespace
}  // namespace keyfit
