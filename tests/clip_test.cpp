// Clip's invariants that readers of the next formats rely on (clip.h): channel names from the
// skeleton alone, marker channels with gaps, the declared length unit, and a clip made from a
// skeleton read on its own plus its motion.
#include "keyfit/clip.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "test_support.h"

namespace keyfit {
namespace {

using enum ChannelType;

// Hips (6 channels) with a child Spine (3 channels): 9 channels.
Skeleton two_joint_skeleton() {
  Skeleton skeleton;
  Joint hips;
  hips.name = "Hips";
  hips.channels = {x_position, y_position, z_position, z_rotation, x_rotation, y_rotation};
  Joint spine;
  spine.name = "Spine";
  spine.parent = 0;
  spine.channels = {z_rotation, x_rotation, y_rotation};
  skeleton.joints = {hips, spine};
  finalize_skeleton(skeleton);
  return skeleton;
}

// Two markers over three frames, LASI with a gap at frame 1; no skeleton.
Clip marker_clip() {
  Clip clip;
  clip.frame_count = 3;
  clip.markers.names = {"LASI", "RASI"};
  clip.markers.samples = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  clip.markers.valid = {1, 0, 1, 1, 1, 1};
  clip.length_unit = LengthUnit::millimetre;
  return clip;
}

// validate_clip's message, or "valid".
std::string verdict(const Clip& clip) {
  const Status valid = validate_clip(clip);
  return valid ? "valid" : valid.error().message;
}

TEST(Clip, SkeletonNamesChannelsWithoutAClip) {
  const Skeleton skeleton = two_joint_skeleton();
  EXPECT_EQ(skeleton.channel_label(0), "Hips.Xposition");
  EXPECT_EQ(skeleton.channel_label(7), "Spine.Xrotation");
  EXPECT_EQ(skeleton.channel_ref(6).joint, 1);
  EXPECT_EQ(skeleton.channel_ref(6).type, z_rotation);
  EXPECT_EQ(skeleton.channel_kind(2), ChannelKind::translation);
  EXPECT_EQ(skeleton.channel_kind(3), ChannelKind::rotation);
  Clip clip;
  clip.skeleton = skeleton;
  for (int c = 0; c < skeleton.channel_count(); ++c) {
    EXPECT_EQ(clip.channel_label(c), skeleton.channel_label(c));
    EXPECT_EQ(clip.channel_kind(c), skeleton.channel_kind(c));
  }
}

TEST(Clip, MarkerChannelsAreChannelMajorWithGaps) {
  const Clip clip = marker_clip();
  EXPECT_EQ(verdict(clip), "valid");
  EXPECT_EQ(clip.markers.count(), 2);
  EXPECT_EQ(clip.channel_count(), 0);  // marker channels are not joint channels
  EXPECT_EQ(std::vector<double>(clip.marker_channel(0, 1).begin(), clip.marker_channel(0, 1).end()),
            (std::vector<double>{4, 5, 6}));
  EXPECT_EQ(clip.marker_channel(1, 2)[2], 18);
  EXPECT_EQ(clip.marker_valid(0)[1], 0);
  EXPECT_EQ(clip.marker_valid(1)[1], 1);
}

TEST(Clip, ValidateNamesTheBrokenMarkerInvariant) {
  Clip clip = marker_clip();
  clip.markers.names[1] = "";
  EXPECT_EQ(verdict(clip), "marker 1 has no name");
  clip.markers.names[1] = "LASI";
  EXPECT_EQ(verdict(clip), "marker name 'LASI' is used twice");
  clip = marker_clip();
  clip.markers.samples.pop_back();
  EXPECT_EQ(verdict(clip), "17 marker samples for 2 markers x 3 axes x 3 frames");
  clip = marker_clip();
  clip.markers.valid.push_back(1);
  EXPECT_EQ(verdict(clip), "7 marker flags for 2 markers x 3 frames");
  clip = marker_clip();
  clip.markers.samples[13] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(verdict(clip), "marker 'RASI' y at frame 1 is not finite");
  clip = marker_clip();
  clip.markers.valid[5] = 2;
  EXPECT_EQ(verdict(clip), "marker 'RASI' has flag 2 at frame 2; expected 0 (gap) or 1");
  Clip empty;
  empty.frame_count = 1;
  EXPECT_EQ(verdict(empty), "the clip has no joints and no markers");
}

TEST(Clip, MarkersMayGoWithASkeleton) {
  Clip clip = marker_clip();
  clip.skeleton = two_joint_skeleton();
  clip.samples.assign(9 * 3, 0.0);
  EXPECT_EQ(verdict(clip), "valid");
  EXPECT_EQ(clip.channel_count(), 9);
}

TEST(Clip, LengthUnitIsOptionalAndNamed) {
  EXPECT_FALSE(testing::one_joint_clip({x_rotation, y_rotation, z_rotation}, {{0}, {0}, {0}})
                   .length_unit.has_value());
  for (const char* name : {"mm", "cm", "m", "in", "ft"}) {
    const auto unit = length_unit_named(name);
    ASSERT_TRUE(unit.has_value()) << name;
    EXPECT_EQ(unit_name(*unit), name);
  }
  EXPECT_FALSE(length_unit_named("MM").has_value());
  EXPECT_FALSE(length_unit_named("yd").has_value());
  Clip clip = marker_clip();
  clip.length_unit = static_cast<LengthUnit>(9);
  EXPECT_EQ(verdict(clip), "length unit 9 is not one of mm, cm, m, in, ft");
}

TEST(Clip, SkeletonValidatesAlone) {
  Skeleton skeleton = two_joint_skeleton();
  EXPECT_TRUE(validate_skeleton(skeleton).ok());
  EXPECT_EQ(validate_skeleton(Skeleton{}).error().message, "the skeleton has no joints");
  skeleton.joints[1].channel_offset = 5;
  EXPECT_EQ(validate_skeleton(skeleton).error().message,
            "joint 'Spine' has channel_offset 5, expected 6");
}

TEST(Clip, MakeClipFromASkeletonAndItsMotion) {
  std::vector<double> samples(9 * 2);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<double>(i);
  Result<Clip> clip = make_clip(two_joint_skeleton(), 0.01, 2, samples);
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  EXPECT_EQ(clip->frame_time, 0.01);
  EXPECT_EQ(clip->channel(8)[1], 17);
  EXPECT_EQ(clip->channel_label(8), "Spine.Yrotation");
  EXPECT_EQ(make_clip(two_joint_skeleton(), 0.01, 3, samples).error().message,
            "18 samples for 9 channels x 3 frames");
  EXPECT_EQ(make_clip(two_joint_skeleton(), 0.0, 2, samples).error().message,
            "frame time 0 is not a positive finite number");
  Skeleton broken = two_joint_skeleton();
  broken.joints[1].parent = 1;
  EXPECT_EQ(make_clip(broken, 0.01, 2, samples).error().message,
            "joint 1 ('Spine') has parent 1, which is not an earlier joint");
}

}  // namespace
}  // namespace keyfit
