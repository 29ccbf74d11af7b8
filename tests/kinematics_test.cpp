#include "keyfit/kinematics.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "keyfit/sample.h"

namespace keyfit {
namespace {

constexpr double kTolerance = 1e-9;

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, kTolerance)
      << "actual (" << actual.transpose() << "), expected (" << expected.transpose() << ")";
}

// A root "A" with position and rotation channels in the given rotation order, a child "B"
// 10 units up with ZXY rotations, and an end site 5 units further up.
Skeleton two_joint_chain(const std::array<ChannelType, 3>& root_rotations,
                         std::array<double, 3> root_offset = {0, 0, 0}) {
  Skeleton skeleton;
  Joint a;
  a.name = "A";
  a.offset = root_offset;
  a.channels = {ChannelType::x_position, ChannelType::y_position, ChannelType::z_position,
                root_rotations[0],       root_rotations[1],       root_rotations[2]};
  Joint b;
  b.name = "B";
  b.parent = 0;
  b.offset = {0, 10, 0};
  b.channels = {ChannelType::z_rotation, ChannelType::x_rotation, ChannelType::y_rotation};
  Joint end;
  end.name = "B_End";
  end.parent = 1;
  end.offset = {0, 5, 0};
  end.end_site = true;
  skeleton.joints = {a, b, end};
  finalize_skeleton(skeleton);
  return skeleton;
}

constexpr std::array<ChannelType, 3> kZxy{ChannelType::z_rotation, ChannelType::x_rotation,
                                          ChannelType::y_rotation};
constexpr std::array<ChannelType, 3> kXyz{ChannelType::x_rotation, ChannelType::y_rotation,
                                          ChannelType::z_rotation};

// Channel values of the chain: root position, root rotations in channel order, B's Z X Y.
std::vector<double> frame(std::array<double, 3> position, std::array<double, 3> root_rotations,
                          std::array<double, 3> b_zxy = {0, 0, 0}) {
  return {position[0],       position[1], position[2], root_rotations[0], root_rotations[1],
          root_rotations[2], b_zxy[0],    b_zxy[1],    b_zxy[2]};
}

TEST(Kinematics, SingleAxisRotationsFollowTheRightHandRule) {
  const RotationOrder zxy{2, 0, 1};
  expect_near(euler_to_matrix(zxy, {90, 0, 0}) * Eigen::Vector3d::UnitY(),
              Eigen::Vector3d::UnitZ());
  expect_near(euler_to_matrix(zxy, {0, 90, 0}) * Eigen::Vector3d::UnitZ(),
              Eigen::Vector3d::UnitX());
  expect_near(euler_to_matrix(zxy, {0, 0, 90}) * Eigen::Vector3d::UnitX(),
              Eigen::Vector3d::UnitY());
}

TEST(Kinematics, EulerAnglesApplyInListedOrder) {
  // R = R_first * R_second * R_third: the last listed axis acts on the vector first.
  const Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  const std::array<double, 3> x90_z90{90, 0, 90};
  expect_near(euler_to_matrix({2, 0, 1}, x90_z90) * v, Eigen::Vector3d::UnitZ());   // Rz Rx
  expect_near(euler_to_matrix({0, 1, 2}, x90_z90) * v, -Eigen::Vector3d::UnitX());  // Rx Rz
}

TEST(Kinematics, MatrixToEulerRoundTripsEveryOrder) {
  const std::array<RotationOrder, 6> orders{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  const std::array<std::array<double, 3>, 4> angles{
      {{10, -20, 30}, {-170, 45, 100}, {0, 0, 0}, {179, -89, -60}}};
  for (const RotationOrder& order : orders) {
    for (const auto& by_position : angles) {
      // by_position lists the angles in `order`; the API wants them by axis.
      std::array<double, 3> by_axis{};
      for (int n = 0; n < 3; ++n) by_axis[order[n]] = by_position[n];
      const Eigen::Matrix3d rotation = euler_to_matrix(order, by_axis);
      const std::array<double, 3> back = matrix_to_euler(order, rotation);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(back[axis], by_axis[axis], 1e-7)
            << "order " << int{order[0]} << int{order[1]} << int{order[2]} << " axis " << axis;
      }
    }
  }
}

TEST(Kinematics, MatrixToEulerAtGimbalLockStillGivesTheRotation) {
  const std::array<RotationOrder, 2> orders{{{2, 0, 1}, {0, 2, 1}}};
  for (const RotationOrder& order : orders) {
    std::array<double, 3> by_axis{};
    by_axis[order[0]] = 30;
    by_axis[order[1]] = 90;
    by_axis[order[2]] = 20;
    const Eigen::Matrix3d rotation = euler_to_matrix(order, by_axis);
    const Eigen::Matrix3d back = euler_to_matrix(order, matrix_to_euler(order, rotation));
    EXPECT_NEAR((back - rotation).norm(), 0.0, 1e-9);
  }
}

TEST(Kinematics, RestPoseIsTheSumOfOffsetsBelowTheRoot) {
  const Skeleton chain = two_joint_chain(kZxy, {7, 0, 0});
  std::vector<Eigen::Vector3d> world;
  joint_positions(chain, frame({100, 0, 0}, {0, 0, 0}), world);
  ASSERT_EQ(world.size(), 3u);
  expect_near(world[0], {100, 0, 0});
  expect_near(world[1], {100, 10, 0});
  expect_near(world[2], {100, 15, 0});
}

// As Blender imports it, and as MotionBuilder writes joints with six channels (the position
// channels repeat the offset).
TEST(Kinematics, PositionChannelsReplaceTheOffset) {
  const Skeleton chain = two_joint_chain(kZxy, {100, 0, 0});
  std::vector<Eigen::Vector3d> world;
  joint_positions(chain, frame({1, 2, 3}, {0, 0, 0}), world);
  expect_near(world[0], {1, 2, 3});
  expect_near(world[1], {1, 12, 3});
  expect_near(world[2], {1, 17, 3});
}

TEST(Kinematics, RootRotationTurnsTheWholeChain) {
  const Skeleton chain = two_joint_chain(kZxy);
  std::vector<Eigen::Vector3d> world;
  joint_positions(chain, frame({0, 0, 0}, {90, 0, 0}), world);  // Zrotation 90
  expect_near(world[1], {-10, 0, 0});
  expect_near(world[2], {-15, 0, 0});
}

TEST(Kinematics, RotationOrderOfTheChannelsMatters) {
  std::vector<Eigen::Vector3d> world;
  // Z = 90 and X = 90 in both; only the order of the channels differs.
  joint_positions(two_joint_chain(kZxy), frame({0, 0, 0}, {90, 90, 0}), world);  // Rz Rx
  expect_near(world[1], {0, 0, 10});
  joint_positions(two_joint_chain(kXyz), frame({0, 0, 0}, {90, 0, 90}), world);  // Rx Rz
  expect_near(world[1], {-10, 0, 0});
}

TEST(Kinematics, ChildRotationComposesWithItsParent) {
  const Skeleton chain = two_joint_chain(kZxy, {0, 0, 0});
  std::vector<Eigen::Vector3d> world;
  // B bends 90 degrees about X: its end site goes from +Y to +Z.
  joint_positions(chain, frame({0, 0, 0}, {0, 0, 0}, {0, 90, 0}), world);
  expect_near(world[1], {0, 10, 0});
  expect_near(world[2], {0, 10, 5});
  // The root turns 90 about Y as well: +Z becomes +X, and B itself sits on the Y axis.
  joint_positions(chain, frame({0, 0, 0}, {0, 0, 90}, {0, 90, 0}), world);
  expect_near(world[1], {0, 10, 0});
  expect_near(world[2], {5, 10, 0});
}

TEST(Kinematics, TransformsCarryTheWorldRotation) {
  const Skeleton chain = two_joint_chain(kZxy);
  std::vector<JointTransform> world;
  joint_transforms(chain, frame({0, 0, 0}, {0, 0, 90}, {0, 90, 0}), world);
  ASSERT_EQ(world.size(), 3u);
  const Eigen::Matrix3d expected =
      euler_to_matrix({2, 0, 1}, {0, 90, 0}) * euler_to_matrix({2, 0, 1}, {90, 0, 0});
  EXPECT_NEAR((world[1].rotation - expected).norm(), 0.0, kTolerance);
  EXPECT_NEAR((world[2].rotation - expected).norm(), 0.0, kTolerance);  // end sites inherit
}

TEST(Kinematics, ClipFrameMatchesTheValuesForm) {
  Clip clip;
  clip.skeleton = two_joint_chain(kZxy, {5, 0, 0});
  clip.frame_time = 0.5;
  clip.frame_count = 2;
  const std::vector<double> first = frame({0, 0, 0}, {0, 0, 0});
  const std::vector<double> second = frame({1, 2, 3}, {30, -20, 45}, {10, 20, -30});
  clip.samples.resize(first.size() * 2);
  for (std::size_t c = 0; c < first.size(); ++c) {  // channel-major
    clip.samples[c * 2] = first[c];
    clip.samples[c * 2 + 1] = second[c];
  }
  ASSERT_TRUE(validate_clip(clip).ok());

  std::vector<double> gathered;
  gather_frame(clip, 1, gathered);
  EXPECT_EQ(gathered, second);

  std::vector<Eigen::Vector3d> from_clip;
  std::vector<Eigen::Vector3d> from_values;
  joint_positions(clip, 1, from_clip);
  joint_positions(clip.skeleton, second, from_values);
  ASSERT_EQ(from_clip.size(), from_values.size());
  for (std::size_t j = 0; j < from_clip.size(); ++j) expect_near(from_clip[j], from_values[j]);
  EXPECT_GT((from_clip[2] - Eigen::Vector3d(5, 15, 0)).norm(), 1.0);  // it did move
}

TEST(Kinematics, BodySizeIsTheRestPoseLargestExtent) {
  EXPECT_EQ(body_size(Skeleton{}), 0.0);
  Skeleton skeleton;
  const auto add = [&skeleton](const char* name, int parent, std::array<double, 3> offset) {
    Joint joint;
    joint.name = name;
    joint.parent = parent;
    joint.offset = offset;
    skeleton.joints.push_back(joint);
  };
  add("Hips", -1, {0, 90, 0});
  add("Head", 0, {0, 80, 0});
  add("Foot", 0, {10, -85, 5});
  add("Hand", 1, {-60, -10, 0});
  EXPECT_DOUBLE_EQ(body_size(skeleton), 165.0);  // y from 5 (Foot) to 170 (Head)
  EXPECT_NEAR(body_size(make_sample_skeleton()), 175.0, 10.0);

  // A reference root far from the body (at the origin, the hips 400 away) is not the body.
  Skeleton referenced;
  Joint reference;
  reference.name = "Reference";
  referenced.joints.push_back(reference);
  for (Joint joint : skeleton.joints) {
    joint.parent += 1;
    if (joint.parent == 0) joint.offset = {0, 90, -400};
    referenced.joints.push_back(joint);
  }
  EXPECT_DOUBLE_EQ(body_size(referenced), 165.0);
}

}  // namespace
}  // namespace keyfit
