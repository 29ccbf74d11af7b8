// The BVH writer: the exact text it writes, and exact round trips through the reader.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "keyfit/io/bvh.h"

namespace keyfit {
namespace {

std::uint64_t bits(double value) {
  return std::bit_cast<std::uint64_t>(value);
}

// Bitwise equality, so -0 and 0 differ.
void expect_same_clip(const Clip& a, const Clip& b) {
  ASSERT_EQ(a.skeleton.joints.size(), b.skeleton.joints.size());
  for (std::size_t j = 0; j < a.skeleton.joints.size(); ++j) {
    const Joint& x = a.skeleton.joints[j];
    const Joint& y = b.skeleton.joints[j];
    SCOPED_TRACE("joint " + std::to_string(j) + " '" + x.name + "'");
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.end_site, y.end_site);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(bits(x.offset[i]), bits(y.offset[i])) << x.offset[i];
    EXPECT_EQ(x.channels, y.channels);
    if (!x.channels.empty()) {
      EXPECT_EQ(x.rotation_order, y.rotation_order);
    }
    EXPECT_EQ(x.channel_offset, y.channel_offset);
  }
  EXPECT_EQ(bits(a.frame_time), bits(b.frame_time));
  EXPECT_EQ(a.frame_count, b.frame_count);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(bits(a.samples[i]), bits(b.samples[i])) << "sample " << i << ": " << a.samples[i];
  }
}

Joint make_joint(std::string name, int parent, std::array<double, 3> offset,
                 std::vector<ChannelType> channels, bool end_site = false) {
  Joint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.offset = offset;
  joint.channels = std::move(channels);
  joint.end_site = end_site;
  return joint;
}

Clip small_clip() {
  using enum ChannelType;
  Clip clip;
  auto& joints = clip.skeleton.joints;
  joints.push_back(
      make_joint("Hips", -1, {0, 0.5, -1},
                 {x_position, y_position, z_position, z_rotation, x_rotation, y_rotation}));
  joints.push_back(make_joint("Spine", 0, {0, 10, 0}, {y_rotation, x_rotation, z_rotation}));
  joints.push_back(make_joint("Spine_End", 1, {0, 5, 0}, {}, true));
  joints.push_back(make_joint("Leg", 0, {1, -1, 0}, {}));
  joints.push_back(make_joint("Leg_End", 3, {0, -1, 0}, {}, true));
  finalize_skeleton(clip.skeleton);
  clip.frame_time = 1.0 / 30.0;
  clip.frame_count = 2;
  // Channel-major: channel c holds {c + 0.5, -c}.
  for (int c = 0; c < 9; ++c) {
    clip.samples.push_back(c + 0.5);
    clip.samples.push_back(-c);
  }
  return clip;
}

TEST(BvhWriter, WritesTheExpectedText) {
  const Clip clip = small_clip();
  ASSERT_TRUE(validate_clip(clip).ok());
  EXPECT_EQ(bvh::format(clip),
            "HIERARCHY\n"
            "ROOT Hips\n"
            "{\n"
            "\tOFFSET 0 0.5 -1\n"
            "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
            "\tJOINT Spine\n"
            "\t{\n"
            "\t\tOFFSET 0 10 0\n"
            "\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n"
            "\t\tEnd Site\n"
            "\t\t{\n"
            "\t\t\tOFFSET 0 5 0\n"
            "\t\t}\n"
            "\t}\n"
            "\tJOINT Leg\n"
            "\t{\n"
            "\t\tOFFSET 1 -1 0\n"
            "\t\tCHANNELS 0\n"
            "\t\tEnd Site\n"
            "\t\t{\n"
            "\t\t\tOFFSET 0 -1 0\n"
            "\t\t}\n"
            "\t}\n"
            "}\n"
            "MOTION\n"
            "Frames: 2\n"
            "Frame Time: 0.03333333333333333\n"
            "0.5 1.5 2.5 3.5 4.5 5.5 6.5 7.5 8.5\n"
            "0 -1 -2 -3 -4 -5 -6 -7 -8\n");
}

TEST(BvhWriter, RoundTripIsExact) {
  const Clip clip = small_clip();
  Result<Clip> back = bvh::parse(bvh::format(clip), "out.bvh");
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_same_clip(clip, *back);
}

TEST(BvhWriter, RoundTripKeepsAwkwardDoublesBitForBit) {
  Clip clip = small_clip();
  const double awkward[] = {1.0 / 3.0,
                            0.1 + 0.2,
                            -0.0,
                            1e-300,
                            5e-324,  // the smallest denormal
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            1e21,
                            123456789012345678.0,
                            -2.5e-7,
                            359.99999999999994,
                            std::nextafter(180.0, 0.0),
                            1e16 + 2,
                            0.007,
                            -1e100,
                            3.141592653589793,
                            6.02214076e23};
  for (std::size_t i = 0; i < clip.samples.size(); ++i) {
    clip.samples[i] = awkward[i % std::size(awkward)];
  }
  clip.skeleton.joints[1].offset = {-0.0, 1.0 / 7.0, 1e-310};
  clip.frame_time = 0.008333333333333333;
  Result<Clip> back = bvh::parse(bvh::format(clip), "out.bvh");
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_same_clip(clip, *back);
}

// Random skeletons in depth-first order with every channel layout the reader accepts.
Clip random_clip(std::mt19937& random) {
  using enum ChannelType;
  const auto uniform = [&](int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(random);
  };
  const auto value = [&]() -> double {
    switch (uniform(0, 5)) {
      case 0:
        return uniform(-400, 400);
      case 1:
        return std::uniform_real_distribution<double>(-1e-6, 1e-6)(random);
      case 2:
        return std::ldexp(std::uniform_real_distribution<double>(-1, 1)(random),
                          uniform(-1000, 1000));
      default:
        return std::uniform_real_distribution<double>(-720, 720)(random);
    }
  };
  Clip clip;
  auto& joints = clip.skeleton.joints;
  std::vector<int> path;  // open joints from the root down
  std::vector<bool> has_end_site;
  const int count = uniform(1, 30);
  for (int j = 0; j < count; ++j) {
    if (!path.empty())
      path.resize(static_cast<std::size_t>(uniform(1, static_cast<int>(path.size()))));
    const int parent = path.empty() ? -1 : path.back();
    if (parent >= 0 && !has_end_site[static_cast<std::size_t>(parent)] && uniform(0, 3) == 0) {
      has_end_site[static_cast<std::size_t>(parent)] = true;
      joints.push_back(make_joint(joints[static_cast<std::size_t>(parent)].name + "_End", parent,
                                  {value(), value(), value()}, {}, true));
      has_end_site.push_back(false);
      continue;
    }
    std::vector<ChannelType> rotations = {x_rotation, y_rotation, z_rotation};
    std::vector<ChannelType> translations = {x_position, y_position, z_position};
    std::shuffle(rotations.begin(), rotations.end(), random);
    std::shuffle(translations.begin(), translations.end(), random);
    std::vector<ChannelType> channels;
    switch (uniform(0, 3)) {
      case 0:
        break;
      case 1:
        channels = rotations;
        break;
      case 2:
        channels = translations;
        break;
      default:
        channels = {translations[0], translations[1], translations[2],
                    rotations[0],    rotations[1],    rotations[2]};
        std::shuffle(channels.begin(), channels.end(), random);
    }
    joints.push_back(
        make_joint(fmt::format("J{}", j), parent, {value(), value(), value()}, channels));
    has_end_site.push_back(false);
    path.push_back(static_cast<int>(joints.size()) - 1);
  }
  // At least one channel, or there is no motion to write.
  if (clip.skeleton.channel_count() == 0) joints[0].channels = {x_rotation, z_rotation, y_rotation};
  finalize_skeleton(clip.skeleton);
  clip.frame_time =
      std::ldexp(std::uniform_real_distribution<double>(0.5, 1)(random), uniform(-12, 0));
  clip.frame_count = uniform(1, 20);
  clip.samples.resize(static_cast<std::size_t>(clip.channel_count() * clip.frame_count));
  for (double& sample : clip.samples) sample = value();
  return clip;
}

TEST(BvhWriter, RandomClipsRoundTripExactly) {
  std::mt19937 random(20240613);
  for (int round = 0; round < 200; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const Clip clip = random_clip(random);
    ASSERT_TRUE(validate_clip(clip).ok()) << validate_clip(clip).error().message;
    const std::string text = bvh::format(clip);
    Result<Clip> back = bvh::parse(text, "random.bvh");
    ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
    expect_same_clip(clip, *back);
    EXPECT_EQ(bvh::format(*back), text);
  }
}

TEST(BvhWriter, UsesLfTabsAndSingleSpaces) {
  std::mt19937 random(7);
  const std::string text = bvh::format(random_clip(random));
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_EQ(text.find("  "), std::string::npos);
  EXPECT_EQ(text.find(" \n"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
}

TEST(BvhWriter, FormatOfAParsedFileIsStable) {
  constexpr std::string_view kText =
      "hierarchy\r\nroot Hips\r\n{\r\n  OFFSET 0.0000 1.50 -0\r\n"
      "  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\r\n"
      "  END SITE\r\n  {\r\n    OFFSET 0 +1e1 0\r\n  }\r\n}\r\n"
      "MOTION\r\nFrames:\t2\r\nFrame Time:\t.0083333\r\n"
      "1.000 2 3 4 5 6\r\n-0.0 1E2 +3 .4 5.50 6e-1\r\n";
  Result<Clip> first = bvh::parse(kText, "in.bvh");
  ASSERT_TRUE(first.ok()) << first.error().message;
  const std::string text = bvh::format(*first);
  EXPECT_EQ(text,
            "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 1.5 -0\n"
            "\tCHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n"
            "\tEnd Site\n\t{\n\t\tOFFSET 0 10 0\n\t}\n}\n"
            "MOTION\nFrames: 2\nFrame Time: 0.0083333\n1 2 3 4 5 6\n-0 100 3 0.4 5.5 0.6\n");
  Result<Clip> second = bvh::parse(text, "out.bvh");
  ASSERT_TRUE(second.ok()) << second.error().message;
  expect_same_clip(*first, *second);
}

}  // namespace
}  // namespace keyfit
