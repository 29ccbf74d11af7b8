// conform_to and scaled_lengths (keyfit/conform.h): one clip's motion in another's channels.
#include "keyfit/conform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "keyfit/kinematics.h"
#include "test_support.h"

namespace keyfit {
namespace {

using enum ChannelType;
using testing::one_joint_clip;

TEST(Conform, RotationsTakeTheLayoutsOrderAndTheNearestSolution) {
  // B: X Y Z rotations; A: Z X Y, its angles the equivalent solution far from matrix_to_euler's.
  const Clip b = one_joint_clip({x_rotation, y_rotation, z_rotation},
                                {{10, 170, -30}, {20, 40, 100}, {30, -60, 45}});
  Clip a = one_joint_clip({z_rotation, x_rotation, y_rotation}, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
  const RotationOrder xyz{0, 1, 2};
  for (int f = 0; f < 3; ++f) {
    const auto i = static_cast<std::size_t>(f);
    const Eigen::Matrix3d r =
        euler_to_matrix(xyz, {b.channel(0)[i], b.channel(1)[i], b.channel(2)[i]});
    // The other solution of Z X Y: first (z) + 180, middle (x) 180 - x, last (y) + 180.
    const std::array<double, 3> by_axis = matrix_to_euler(a.skeleton.joints[0].rotation_order, r);
    a.channel(0)[i] = by_axis[2] + 180 + 360;  // and a whole turn
    a.channel(1)[i] = 180 - by_axis[0];
    a.channel(2)[i] = by_axis[1] + 180;
  }
  std::vector<std::string> dropped;
  Result<Clip> conformed = conform_to(b, a, &dropped);
  ASSERT_TRUE(conformed) << conformed.error().message;
  EXPECT_TRUE(dropped.empty());
  EXPECT_EQ(conformed->skeleton.joints[0].channels, a.skeleton.joints[0].channels);
  for (int c = 0; c < 3; ++c) {
    for (int f = 0; f < 3; ++f) {
      const auto i = static_cast<std::size_t>(f);
      EXPECT_NEAR(conformed->channel(c)[i], a.channel(c)[i], 1e-9) << c << " " << f;
    }
  }
}

TEST(Conform, MotionWithoutAChannelIsReportedAndLengthsScale) {
  const Clip b =
      one_joint_clip({x_position, y_position, z_position, z_rotation, x_rotation, y_rotation},
                     {{1, 2}, {3, 4}, {5, 6}, {0, 0}, {0, 0}, {0, 0}});
  const Clip a = one_joint_clip({z_rotation, x_rotation, y_rotation}, {{0, 0}, {0, 0}, {0, 0}});
  std::vector<std::string> dropped;
  Result<Clip> conformed = conform_to(b, a, &dropped);
  ASSERT_TRUE(conformed);
  EXPECT_EQ(dropped,
            std::vector<std::string>{"joint Root: B moves it in ways A has no channels for"});
  const Clip scaled = scaled_lengths(b, 100);
  EXPECT_EQ(scaled.channel(1)[1], 400);
  EXPECT_EQ(scaled.channel(3)[1], 0);  // rotations stay
  Clip other = a;
  other.skeleton.joints[0].name = "Hips";
  Result<Clip> refused = conform_to(b, other, nullptr);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "joint 0 differs: A Hips (parent -1), B Root (parent -1)");
}

}  // namespace
}  // namespace keyfit
