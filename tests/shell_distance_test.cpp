// The shell distance (Bounds::shell): with a joint tolerance, the points at the shell distance
// along every joint's three axes are held to it too, which bounds the end joints' own rotation
// error as the geometry implies, where joint positions alone cannot see it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "keyfit/io/formats.h"
#include "keyfit/kinematics.h"
#include "keyfit/reduce.h"
#include "test_support.h"

namespace keyfit {
namespace {

// The largest world rotation error, in radians, of the joints with rotation channels and no
// child that has channels (the end joints: hands, feet, head).
double end_joint_rotation_error(const Reduction& reduction) {
  const Skeleton& skeleton = reduction.target.skeleton;
  std::vector<unsigned char> end(skeleton.joints.size(), 0);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    end[j] = skeleton.joints[j].has(ChannelKind::rotation);
  }
  for (const Joint& joint : skeleton.joints) {
    if (joint.parent >= 0 && !joint.channels.empty()) end[joint.parent] = 0;
  }
  const Clip fitted = sample_keyed_clip(reduction.keyed);
  std::vector<double> values;
  std::vector<JointTransform> a;
  std::vector<JointTransform> b;
  double worst = 0;
  for (int f = 0; f < reduction.target.frame_count; ++f) {
    gather_frame(reduction.target, f, values);
    joint_transforms(skeleton, values, a);
    gather_frame(fitted, f, values);
    joint_transforms(skeleton, values, b);
    for (std::size_t j = 0; j < end.size(); ++j) {
      if (!end[j]) continue;
      const double cosine = ((a[j].rotation.transpose() * b[j].rotation).trace() - 1) / 2;
      worst = std::max(worst, std::acos(std::clamp(cosine, -1.0, 1.0)));
    }
  }
  return worst;
}

Result<Reduction> reduce_walk(std::optional<double> shell) {
  const Result<Clip> clip = read_clip(testing::mocap_dir("bvh") / "cmu_131_01.bvh");
  if (!clip) return clip.error();
  ReduceSettings settings;
  settings.contacts.keep = false;
  settings.bounds.joint = 0.5;
  settings.bounds.shell = shell;
  return reduce(*clip, settings);
}

// A point at distance D moves by 2 D sin(a / 2) |n x e| under a rotation by a about n, and for
// some axis e of the three |n x e| >= sqrt(2 / 3); the point's error is at most the joint
// tolerance J plus the joint's own, J: a <= 2 asin(J / (D sqrt(2 / 3))).
TEST(ShellDistance, BoundsTheEndJointsRotation) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const double shell = 6.0;  // in cmu_131_01's units
  const double bound = 2 * std::asin(0.5 / (shell * std::sqrt(2.0 / 3.0)));
  const Result<Reduction> with = reduce_walk(shell);
  const Result<Reduction> without = reduce_walk(std::nullopt);
  ASSERT_TRUE(with && without);
  EXPECT_LE(with->max_joint_error, 0.5 * (1 + 1e-9));
  EXPECT_LE(end_joint_rotation_error(*with), bound);
  EXPECT_GT(end_joint_rotation_error(*without), bound);  // joint positions cannot see it
}

TEST(ShellDistance, NeedsAJointTolerance) {
  Bounds bounds;
  bounds.shell = 3.0;
  const Status status = bounds.validate();
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("bounds.joint"), std::string::npos);
  bounds.joint = 0.5;
  EXPECT_TRUE(bounds.validate());
  bounds.shell = -1.0;
  EXPECT_FALSE(bounds.validate());
}

// The program: --shell-distance alone fails naming --joint-tolerance, with no output; with it
// the run succeeds and holds the joint tolerance.
TEST(ShellDistance, CommandLine) {
  const std::filesystem::path dir = testing::scratch_dir();
  const std::string walk = (dir / "walk.bvh").string();
  const std::string out = (dir / "out.json").string();
  ASSERT_EQ(testing::run_keyfit({"sample", "--duration", "2", walk}).exit_code, 0);
  const testing::RunResult alone =
      testing::run_keyfit({"reduce", walk, "--shell-distance", "3", "-o", out});
  EXPECT_NE(alone.exit_code, 0);
  EXPECT_NE(alone.err.find("--joint-tolerance"), std::string::npos) << testing::describe(alone);
  EXPECT_FALSE(std::filesystem::exists(out));
  const testing::RunResult both = testing::run_keyfit(
      {"reduce", walk, "--shell-distance", "3", "--joint-tolerance", "0.5", "-o", out});
  EXPECT_EQ(both.exit_code, 0) << testing::describe(both);
  EXPECT_NE(both.out.find("joint error:"), std::string::npos);
}

}  // namespace
}  // namespace keyfit
