// The tests' own helpers (test_support.h), where a mistake would silently weaken other tests.
#include "test_support.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <vector>

namespace keyfit {
namespace {

using enum ChannelType;

TEST(TestSupport, OneJointClipKeepsChannelsInFileOrderChannelMajor) {
  const Clip clip = testing::one_joint_clip(
      {y_position, x_rotation, z_position, z_rotation, y_rotation, x_position},
      {{1, 2}, {3, 4}, {5, 6}, {7, 8}, {9, 10}, {11, 12}}, 0.25);
  ASSERT_TRUE(validate_clip(clip).ok()) << validate_clip(clip).error().message;
  ASSERT_EQ(clip.skeleton.joints.size(), 1u);
  const Joint& root = clip.skeleton.joints[0];
  EXPECT_EQ(root.name, "Root");
  EXPECT_EQ(root.parent, -1);
  EXPECT_EQ(root.offset, (std::array<double, 3>{0, 0, 0}));
  EXPECT_FALSE(root.end_site);
  EXPECT_EQ(root.channel_offset, 0);
  EXPECT_EQ(root.rotation_order, (RotationOrder{0, 2, 1}));  // X, Z, Y as listed
  EXPECT_EQ(clip.frame_time, 0.25);
  EXPECT_EQ(clip.frame_count, 2);
  EXPECT_EQ(clip.samples, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
  EXPECT_EQ(clip.channel_ref(3).type, z_rotation);
  EXPECT_EQ(clip.channel(3)[1], 8);
  EXPECT_EQ(
      testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, {{0}, {0}, {0}}).frame_time,
      1.0 / 120);
}

TEST(TestSupport, OneJointClipFailsTheTestOnMismatchedShapes) {
  EXPECT_NONFATAL_FAILURE(
      testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, {{1, 2}, {3, 4}}),
      "one_joint_clip: 3 channels but 2 lists of samples");
  EXPECT_NONFATAL_FAILURE(
      testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, {{1, 2}, {3, 4}, {5}}),
      "one_joint_clip: channel 2 has 1 samples, channel 0 has 2");
  EXPECT_NONFATAL_FAILURE(testing::one_joint_clip({z_rotation, x_rotation}, {{1, 2}, {3, 4}}),
                          "one_joint_clip: joint 'Root' has 2 channels; expected 0, 3 or 6");
}

}  // namespace
}  // namespace keyfit
