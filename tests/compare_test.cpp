// compare_clips (keyfit/compare.h) against answers worked out by hand.
#include "keyfit/compare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "test_support.h"

namespace keyfit {
namespace {

using testing::one_joint_clip;

constexpr ChannelType kPositions[] = {ChannelType::x_position, ChannelType::y_position,
                                      ChannelType::z_position};
constexpr ChannelType kRotations[] = {ChannelType::z_rotation, ChannelType::x_rotation,
                                      ChannelType::y_rotation};

Joint joint(const char* name, int parent, std::array<double, 3> offset, bool positions,
            bool rotations, bool end_site = false) {
  Joint j;
  j.name = name;
  j.parent = parent;
  j.offset = offset;
  j.end_site = end_site;
  if (positions) j.channels.assign(std::begin(kPositions), std::end(kPositions));
  if (rotations) j.channels.insert(j.channels.end(), std::begin(kRotations), std::end(kRotations));
  return j;
}

// Hips (6 channels) -> Arm (3 rotations, 10 units up) -> Arm_End (5 units up): 9 channels,
// `frames` frames, channel c at frame f holds c * 10 + f (a rotation of 350 deg and more at f = 0
// would be fine too: only differences matter).
Clip two_joint_clip(int frames, double frame_time = 0.04) {
  Clip clip;
  clip.skeleton.joints = {joint("Hips", -1, {0, 0, 0}, true, true),
                          joint("Arm", 0, {0, 10, 0}, false, true),
                          joint("Arm_End", 1, {0, 5, 0}, false, false, true)};
  finalize_skeleton(clip.skeleton);
  clip.frame_time = frame_time;
  clip.frame_count = frames;
  for (int c = 0; c < clip.channel_count(); ++c) {
    for (int f = 0; f < frames; ++f) clip.samples.push_back(c * 10.0 + f);
  }
  EXPECT_TRUE(validate_clip(clip)) << validate_clip(clip).error().message;
  return clip;
}

ClipComparison compared(const Clip& a, const Clip& b) {
  Result<ClipComparison> result = compare_clips(a, b);
  EXPECT_TRUE(result) << result.error().message;
  return result ? *result : ClipComparison{};
}

std::string refusal(const Clip& a, const Clip& b) {
  Result<ClipComparison> result = compare_clips(a, b);
  EXPECT_FALSE(result);
  return result ? std::string() : result.error().message;
}

TEST(CompareClips, ClipAgainstItselfIsAllZeros) {
  const Clip clip = two_joint_clip(12);
  const ClipComparison c = compared(clip, clip);
  EXPECT_EQ(c.frames, 12);
  ASSERT_EQ(c.channels.size(), 9u);
  ASSERT_EQ(c.joints.size(), 3u);
  for (const ChannelComparison& channel : c.channels) {
    EXPECT_EQ(channel.error.max, 0.0);
    EXPECT_EQ(channel.error.rms, 0.0);
  }
  for (const JointComparison& j : c.joints) {
    EXPECT_EQ(j.error.max, 0.0);
    EXPECT_EQ(j.offset_difference, 0.0);
  }
  EXPECT_EQ(c.rotation.count, 6);
  EXPECT_EQ(c.translation.count, 3);
  EXPECT_EQ(c.world.count, 3);
  EXPECT_EQ(c.rotation.max, 0.0);
  EXPECT_EQ(c.translation.rms, 0.0);
  EXPECT_EQ(c.world.max, 0.0);
  EXPECT_EQ(c.max_offset_joint, -1);
  EXPECT_TRUE(c.markers.empty());
  EXPECT_TRUE(c.warnings.empty());
}

TEST(CompareClips, OffsetOnKnownFramesGivesExactMaxRmsAndFrame) {
  const Clip a = two_joint_clip(10);
  Clip b = a;
  b.channel(0)[3] += 2.0;  // Hips.Xposition
  b.channel(0)[7] -= 3.0;
  const ClipComparison c = compared(a, b);
  EXPECT_EQ(c.channels[0].error.max, 3.0);
  EXPECT_EQ(c.channels[0].error.max_frame, 7);
  EXPECT_DOUBLE_EQ(c.channels[0].error.rms, std::sqrt((4.0 + 9.0) / 10.0));
  EXPECT_EQ(c.channels[0].a_at_max, 7.0);
  EXPECT_EQ(c.channels[0].b_at_max, 4.0);
  for (std::size_t i = 1; i < c.channels.size(); ++i) EXPECT_EQ(c.channels[i].error.max, 0.0);
  // Totals: the RMS is over the 3 translation channels' 30 samples.
  EXPECT_EQ(c.translation.max, 3.0);
  EXPECT_EQ(c.translation.max_item, 0);
  EXPECT_EQ(c.translation.max_frame, 7);
  EXPECT_DOUBLE_EQ(c.translation.rms, std::sqrt(13.0 / 30.0));
  EXPECT_EQ(c.rotation.max, 0.0);
  // The root's move carries every joint with it, by the same 3 units at frame 7.
  for (const JointComparison& j : c.joints) {
    EXPECT_NEAR(j.error.max, 3.0, 1e-12);
    EXPECT_EQ(j.error.max_frame, 7);
    EXPECT_NEAR(j.error.rms, std::sqrt(13.0 / 10.0), 1e-12);
  }
  EXPECT_NEAR(c.world.max, 3.0, 1e-12);
}

TEST(CompareClips, RotationsAreComparedModulo360) {
  const Clip a = one_joint_clip({kRotations[0], kRotations[1], kRotations[2]},
                                {{350, 179, 0}, {0, 0, 0}, {720, -540, 10}});
  const Clip b = one_joint_clip({kRotations[0], kRotations[1], kRotations[2]},
                                {{-10, -179, 0}, {0, 0, 0}, {0, 180, 10}});
  const ClipComparison c = compared(a, b);
  // Root.Zrotation: 350 vs -10 is the same angle; 179 vs -179 is 2 degrees apart.
  EXPECT_EQ(c.channels[0].error.max, 2.0);
  EXPECT_EQ(c.channels[0].error.max_frame, 1);
  EXPECT_DOUBLE_EQ(c.channels[0].error.rms, std::sqrt(4.0 / 3.0));
  // Root.Yrotation: 720 vs 0 and -540 vs 180 are whole turns apart.
  EXPECT_EQ(c.channels[2].error.max, 0.0);
  EXPECT_EQ(c.rotation.max, 2.0);
  EXPECT_EQ(c.rotation.max_item, 0);
}

TEST(CompareClips, WorldDistanceIsTheChordOfTheRotationDifference) {
  Clip a = two_joint_clip(1);
  std::fill(a.samples.begin(), a.samples.end(), 0.0);  // the arm straight up, along y
  Clip b = a;
  b.channel(3)[0] = 30.0;  // Hips.Zrotation: the arm swings 30 degrees about the hips
  const ClipComparison c = compared(a, b);
  const double chord = 2.0 * std::sin(15.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(c.joints[0].error.max, 0.0, 1e-12);           // Hips: on the axis
  EXPECT_NEAR(c.joints[1].error.max, 10.0 * chord, 1e-12);  // Arm, 10 from the hips
  EXPECT_NEAR(c.joints[2].error.max, 15.0 * chord, 1e-12);  // Arm_End, 15 from the hips
  EXPECT_EQ(c.world.max_item, 2);
  EXPECT_NEAR(c.world.rms, std::sqrt((100.0 + 225.0) * chord * chord / 3.0), 1e-12);
  EXPECT_EQ(c.rotation.max, 30.0);
}

TEST(CompareClips, DifferentOffsetsAreComparedInWorldSpaceWithAWarning) {
  const Clip a = two_joint_clip(4);
  Clip b = a;
  b.skeleton.joints[2].offset = {0, 8, 4};  // Arm_End: 5 up in A, (0, 8, 4) in B
  const ClipComparison c = compared(a, b);
  EXPECT_DOUBLE_EQ(c.joints[2].offset_difference, 5.0);
  EXPECT_EQ(c.joints[1].offset_difference, 0.0);
  EXPECT_EQ(c.max_offset_joint, 2);
  EXPECT_DOUBLE_EQ(c.max_offset_difference, 5.0);
  // The end site sits 5 units from where A has it whatever the pose.
  EXPECT_NEAR(c.joints[2].error.max, 5.0, 1e-9);
  EXPECT_NEAR(c.joints[2].error.rms, 5.0, 1e-9);
  EXPECT_NEAR(c.joints[1].error.max, 0.0, 1e-12);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_EQ(c.warnings[0],
            "joint offsets differ (most: Arm_End, by 5 units); world positions pose each clip "
            "with its own offsets");
}

TEST(CompareClips, DifferentFrameTimesAreComparedFrameByFrameWithAWarning) {
  const Clip a = two_joint_clip(3, 1.0 / 120);
  const Clip b = two_joint_clip(3, 1.0 / 30);
  const ClipComparison c = compared(a, b);
  EXPECT_EQ(c.rotation.max, 0.0);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_EQ(c.warnings[0],
            "frame times differ: A 0.00833333333 s (120 fps), B 0.0333333333 s (30 fps); "
            "compared frame by frame");
}

TEST(CompareClips, DifferentFrameCountsAreRefused) {
  EXPECT_EQ(refusal(two_joint_clip(10), two_joint_clip(9)), "A has 10 frames, B 9");
}

TEST(CompareClips, MissingJointIsNamed) {
  const Clip a = two_joint_clip(2);
  // B: Hips -> Hips_End only.
  Clip b;
  b.skeleton.joints = {joint("Hips", -1, {0, 0, 0}, true, true),
                       joint("Hips_End", 0, {0, 5, 0}, false, false, true)};
  finalize_skeleton(b.skeleton);
  b.frame_time = a.frame_time;
  b.frame_count = 2;
  b.samples.assign(12, 0.0);
  ASSERT_TRUE(validate_clip(b));
  EXPECT_EQ(refusal(a, b), "A has 2 joints, B 1: B lacks joint Arm");
  EXPECT_EQ(refusal(b, a), "A has 1 joints, B 2: A lacks joint Arm");
}

TEST(CompareClips, SkeletonDifferencesNameTheFirstJointThatDiffers) {
  const Clip a = two_joint_clip(2);
  Clip renamed = a;
  renamed.skeleton.joints[1].name = "Elbow";
  EXPECT_EQ(refusal(a, renamed), "B lacks joint Arm (A's joint 1; B has Elbow there)");

  Clip reordered = a;
  reordered.skeleton.joints[0].channels = {kRotations[0], kRotations[1], kRotations[2],
                                           kPositions[0], kPositions[1], kPositions[2]};
  finalize_skeleton(reordered.skeleton);
  EXPECT_EQ(refusal(a, reordered),
            "joint Hips: channels differ: A Xposition Yposition Zposition Zrotation Xrotation "
            "Yrotation, B Zrotation Xrotation Yrotation Xposition Yposition Zposition");

  Clip reparented = a;
  reparented.skeleton.joints[2].parent = 0;
  EXPECT_EQ(refusal(a, reparented), "joint Arm_End: parents differ: A Arm, B Hips");
}

Clip marker_clip(const std::vector<std::string>& names, const std::vector<double>& samples,
                 const std::vector<std::uint8_t>& valid, int frames) {
  Clip clip;
  clip.frame_count = frames;
  clip.markers.names = names;
  clip.markers.samples = samples;
  clip.markers.valid = valid;
  EXPECT_TRUE(validate_clip(clip)) << validate_clip(clip).error().message;
  return clip;
}

TEST(CompareClips, MarkersAreComparedWhereBothSawThem) {
  // Two markers, 4 frames; stored x of every frame, then y, then z, marker by marker.
  const Clip a = marker_clip({"LASI", "RASI"}, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,  //
                                                1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1},
                             {1, 1, 0, 0, 1, 1, 1, 1}, 4);
  // B lists RASI first (matched by name); LASI moves by (3, 4, 0) at frame 1, and B lacks it
  // at frame 0; RASI moves by 2 in z at frame 3.
  const Clip b = marker_clip({"RASI", "LASI"}, {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 3,  //
                                                0, 3, 0, 0, 0, 4, 0, 0, 0, 0, 0, 0},
                             {1, 1, 1, 1, 0, 1, 1, 0}, 4);
  const ClipComparison c = compared(a, b);
  EXPECT_TRUE(c.channels.empty());
  EXPECT_TRUE(c.joints.empty());
  ASSERT_EQ(c.markers.size(), 2u);
  const MarkerComparison& lasi = c.markers[0];
  EXPECT_EQ(lasi.name, "LASI");
  EXPECT_EQ(lasi.b_index, 1);
  EXPECT_EQ(lasi.frames_compared, 1);  // frame 1 only
  EXPECT_EQ(lasi.gaps_only_in_b, 1);   // frame 0
  EXPECT_EQ(lasi.gaps_only_in_a, 1);   // frame 2
  EXPECT_EQ(lasi.gaps_in_both, 1);     // frame 3
  EXPECT_EQ(lasi.error.max, 5.0);
  EXPECT_EQ(lasi.error.max_frame, 1);
  EXPECT_EQ(lasi.error.rms, 5.0);
  const MarkerComparison& rasi = c.markers[1];
  EXPECT_EQ(rasi.frames_compared, 4);
  EXPECT_EQ(rasi.error.max, 2.0);
  EXPECT_EQ(rasi.error.max_frame, 3);
  EXPECT_DOUBLE_EQ(rasi.error.rms, 1.0);  // sqrt(4 / 4)
  EXPECT_EQ(c.marker.count, 2);
  EXPECT_EQ(c.marker.max, 5.0);
  EXPECT_EQ(c.marker.max_item, 0);
  EXPECT_DOUBLE_EQ(c.marker.rms, std::sqrt((25.0 + 4.0) / 5.0));  // 5 samples compared
}

TEST(CompareClips, MarkerAndSkeletonMismatchesAreRefused) {
  const Clip markers = marker_clip({"LASI"}, {0, 0, 0}, {1}, 1);
  const Clip other = marker_clip({"RASI"}, {0, 0, 0}, {1}, 1);
  EXPECT_EQ(refusal(markers, other), "B lacks marker LASI");
  const Clip two = marker_clip({"LASI", "RASI"}, {0, 0, 0, 0, 0, 0}, {1, 1}, 1);
  EXPECT_EQ(refusal(two, markers), "A has 2 markers, B 1: B lacks marker RASI");
  EXPECT_EQ(refusal(markers, two_joint_clip(1)),
            "A has no skeleton (markers only), B has 2 joints");
}

TEST(CompareClips, JointOrderMustMatch) {
  Clip a;
  a.skeleton.joints = {
      joint("Hips", -1, {0, 0, 0}, true, true), joint("Arm", 0, {0, 10, 0}, false, true),
      joint("Arm_End", 1, {0, 5, 0}, false, false, true), joint("Leg", 0, {0, -10, 0}, false, true),
      joint("Leg_End", 3, {0, -5, 0}, false, false, true)};
  finalize_skeleton(a.skeleton);
  a.frame_count = 1;
  a.samples.assign(12, 0.0);
  ASSERT_TRUE(validate_clip(a));
  Clip b = a;  // the same tree, Leg listed before Arm
  b.skeleton.joints = {a.skeleton.joints[0], a.skeleton.joints[3], a.skeleton.joints[4],
                       a.skeleton.joints[1], a.skeleton.joints[2]};
  b.skeleton.joints[2].parent = 1;
  b.skeleton.joints[4].parent = 3;
  finalize_skeleton(b.skeleton);
  ASSERT_TRUE(validate_clip(b));
  EXPECT_EQ(refusal(a, b), "joint 1 is Arm in A, Leg in B: the joints must come in the same order");
}

TEST(CompareClips, DifferentDeclaredUnitsGiveAWarning) {
  Clip a = two_joint_clip(2);
  Clip b = a;
  a.length_unit = LengthUnit::millimetre;
  b.length_unit = LengthUnit::centimetre;
  const ClipComparison c = compared(a, b);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_EQ(c.warnings[0],
            "length units differ: A declares mm, B cm; lengths are compared as the files store "
            "them");
  b.length_unit.reset();  // only two declared units that differ give a warning
  EXPECT_TRUE(compared(a, b).warnings.empty());
}

TEST(CompareClips, InvalidClipIsRefusedNotRead) {
  const Clip a = two_joint_clip(3);
  Clip b = a;
  b.samples.pop_back();  // one sample short of 9 channels x 3 frames
  const std::string message = refusal(a, b);
  EXPECT_EQ(message.rfind("B: ", 0), 0u) << message;
}

}  // namespace
}  // namespace keyfit
