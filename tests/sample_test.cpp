#include "keyfit/sample.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "keyfit/kinematics.h"

namespace keyfit {
namespace {

SampleOptions clean_options() {
  SampleOptions options;
  options.jitter_degrees = 0.0;
  options.jitter_units = 0.0;
  return options;
}

int joint_index(const Clip& clip, const std::string& name) {
  const auto& joints = clip.skeleton.joints;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return static_cast<int>(j);
  }
  ADD_FAILURE() << "no joint " << name;
  return 0;
}

int channel_index(const Clip& clip, const std::string& label) {
  for (int c = 0; c < clip.channel_count(); ++c) {
    if (clip.channel_label(c) == label) return c;
  }
  ADD_FAILURE() << "no channel " << label;
  return 0;
}

// Root-mean-square of the second differences of the channels: white noise of standard deviation
// sigma gives sqrt(6) sigma, a smooth signal at 120 fps next to nothing.
double second_difference_rms(const Clip& clip, const std::vector<std::string>& labels) {
  double sum = 0.0;
  int count = 0;
  for (const std::string& label : labels) {
    const auto samples = clip.channel(channel_index(clip, label));
    for (std::size_t f = 1; f + 1 < samples.size(); ++f) {
      const double d = samples[f + 1] - 2 * samples[f] + samples[f - 1];
      sum += d * d;
      ++count;
    }
  }
  return std::sqrt(sum / count);
}

const std::vector<std::string> kSmoothRotations{"Spine.Yrotation", "Neck.Xrotation",
                                                "Head.Zrotation", "LeftArm.Yrotation",
                                                "RightForeArm.Yrotation"};
const std::vector<std::string> kSmoothTranslations{"Hips.Xposition", "Hips.Zposition"};

TEST(Sample, IsAValidClip) {
  const Clip clip = make_sample_clip();
  const Status status = validate_clip(clip);
  EXPECT_TRUE(status.ok()) << status.error().message;
}

TEST(Sample, IsAHumanoidOfAboutTwentyJoints) {
  const Clip clip = make_sample_clip();
  const auto& joints = clip.skeleton.joints;
  const auto end_sites = std::count_if(joints.begin(), joints.end(),
                                       [](const Joint& joint) { return joint.end_site; });
  const auto moving = static_cast<long>(joints.size()) - end_sites;
  EXPECT_GE(moving, 18);
  EXPECT_LE(moving, 26);
  EXPECT_EQ(end_sites, 5);  // head, hands, toes
  EXPECT_EQ(joints[0].name, "Hips");
  EXPECT_EQ(joints[0].channels,
            (std::vector<ChannelType>{ChannelType::x_position, ChannelType::y_position,
                                      ChannelType::z_position, ChannelType::z_rotation,
                                      ChannelType::x_rotation, ChannelType::y_rotation}));
  for (const char* name :
       {"Spine", "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
        "RightHand", "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "RightToeBase"}) {
    const Joint& joint = joints[static_cast<std::size_t>(joint_index(clip, name))];
    EXPECT_EQ(joint.channels,
              (std::vector<ChannelType>{ChannelType::z_rotation, ChannelType::x_rotation,
                                        ChannelType::y_rotation}))
        << name;
  }
  EXPECT_EQ(make_sample_skeleton().joints.size(), joints.size());
}

TEST(Sample, DefaultsToTenSecondsAt120Fps) {
  const Clip clip = make_sample_clip();
  EXPECT_DOUBLE_EQ(clip.frame_time, 1.0 / 120.0);
  EXPECT_EQ(clip.frame_count, 1200);
}

TEST(Sample, FollowsDurationAndFrameRate) {
  SampleOptions options;
  options.duration_seconds = 3.0;
  options.frames_per_second = 30.0;
  const Clip clip = make_sample_clip(options);
  EXPECT_TRUE(validate_clip(clip).ok());
  EXPECT_EQ(clip.frame_count, 90);
  EXPECT_DOUBLE_EQ(clip.frame_time, 1.0 / 30.0);
}

TEST(Sample, IsDeterministic) {
  const Clip first = make_sample_clip();
  const Clip second = make_sample_clip();
  EXPECT_EQ(first.samples, second.samples);  // bit for bit

  SampleOptions other_seed;
  other_seed.seed = 2;
  const Clip third = make_sample_clip(other_seed);
  ASSERT_EQ(third.samples.size(), first.samples.size());
  EXPECT_NE(third.samples, first.samples);
}

TEST(Sample, JitterIsWhiteNoiseOfTheRequestedSize) {
  const Clip clean = make_sample_clip(clean_options());
  for (const auto& [degrees, units] : {std::pair{0.25, 0.05}, std::pair{1.0, 0.3}}) {
    SampleOptions options;
    options.jitter_degrees = degrees;
    options.jitter_units = units;
    const Clip noisy = make_sample_clip(options);

    // Exactly: the difference from the clean clip, per kind of channel.
    std::array<double, 2> sum{};
    std::array<int, 2> count{};
    for (int c = 0; c < noisy.channel_count(); ++c) {
      const auto kind = static_cast<std::size_t>(noisy.channel_kind(c));
      for (int f = 0; f < noisy.frame_count; ++f) {
        const double d = noisy.channel(c)[static_cast<std::size_t>(f)] -
                         clean.channel(c)[static_cast<std::size_t>(f)];
        sum[kind] += d * d;
        ++count[kind];
      }
    }
    const double translation_sigma = std::sqrt(sum[0] / count[0]);
    const double rotation_sigma = std::sqrt(sum[1] / count[1]);
    EXPECT_NEAR(rotation_sigma, degrees, 0.03 * degrees);
    EXPECT_NEAR(translation_sigma, units, 0.05 * units);

    // As a user would estimate it: second differences of channels that move smoothly.
    const double sqrt6 = std::sqrt(6.0);
    EXPECT_NEAR(second_difference_rms(noisy, kSmoothRotations) / sqrt6, degrees, 0.3 * degrees);
    EXPECT_NEAR(second_difference_rms(noisy, kSmoothTranslations) / sqrt6, units, 0.3 * units);
  }
  // Without jitter those channels are smooth: far below the noise at the smallest sigma.
  EXPECT_LT(second_difference_rms(clean, kSmoothRotations), 0.1 * 0.25);
  EXPECT_LT(second_difference_rms(clean, kSmoothTranslations), 0.2 * 0.05);
}

TEST(Sample, StartsAndEndsStandingStill) {
  const Clip clean = make_sample_clip(clean_options());
  const SampleOptions options;
  const Clip noisy = make_sample_clip(options);
  const auto still = static_cast<int>(0.8 / clean.frame_time);
  for (int c = 0; c < clean.channel_count(); ++c) {
    const auto samples = clean.channel(c);
    for (int f = 1; f < still; ++f) {
      ASSERT_EQ(samples[static_cast<std::size_t>(f)], samples[0])
          << clean.channel_label(c) << " moves at frame " << f;
      const auto from_end = static_cast<std::size_t>(clean.frame_count - 1 - f);
      ASSERT_EQ(samples[from_end], samples.back())
          << clean.channel_label(c) << " moves " << f << " frames before the end";
    }
    // With jitter, every sample stays near the mean of the span. 5 sigma rather than 4: over
    // 66 channels x 96 frames a 4-sigma excursion happens by chance about one time in three.
    const double sigma = noisy.channel_kind(c) == ChannelKind::rotation ? options.jitter_degrees
                                                                        : options.jitter_units;
    const auto span = noisy.channel(c).first(static_cast<std::size_t>(still));
    double mean = 0.0;
    for (double v : span) mean += v;
    mean /= static_cast<double>(span.size());
    for (double v : span) EXPECT_LE(std::abs(v - mean), 5 * sigma) << noisy.channel_label(c);
  }
}

TEST(Sample, WalksSeveralMetresUprightAboveTheFloor) {
  const Clip clip = make_sample_clip(clean_options());
  const int head = joint_index(clip, "Head");
  std::vector<Eigen::Vector3d> world;
  double lowest = std::numeric_limits<double>::infinity();
  Eigen::Vector3d first_hips = Eigen::Vector3d::Zero();
  for (int f = 0; f < clip.frame_count; ++f) {
    joint_positions(clip, f, world);
    if (f == 0) first_hips = world[0];
    ASSERT_GT(world[static_cast<std::size_t>(head)].y(), world[0].y() + 50) << "frame " << f;
    for (const Eigen::Vector3d& p : world) lowest = std::min(lowest, p.y());
  }
  const Eigen::Vector3d travelled = world[0] - first_hips;
  EXPECT_GT(std::hypot(travelled.x(), travelled.z()), 400.0);  // cm
  // Joints stay above the floor: toe joints sit 2 cm above the sole.
  EXPECT_GT(lowest, 1.0);
  EXPECT_LT(lowest, 3.0);
  // Facing +X after the 90 degree turn to the left.
  EXPECT_NEAR(clip.channel(channel_index(clip, "Hips.Yrotation")).back(), 90.0, 1.0);
}

TEST(Sample, WalksAtAboutOnePointThreeMetresPerSecondWithAPlausibleGait) {
  const Clip clip = make_sample_clip(clean_options());
  // Full speed from 2.5 s; the turn starts at 3.5 s. One gait cycle is 1.1 s.
  const auto begin = static_cast<std::size_t>(2.5 / clip.frame_time);
  const auto end = static_cast<std::size_t>(3.6 / clip.frame_time);
  const auto x = clip.channel(channel_index(clip, "Hips.Xposition"));
  const auto z = clip.channel(channel_index(clip, "Hips.Zposition"));
  const double speed = std::hypot(x[end] - x[begin], z[end] - z[begin]) / 1.1;
  EXPECT_NEAR(speed, 130.0, 10.0);  // cm/s

  const auto cycle = [&](const std::string& label) {
    const auto all = clip.channel(channel_index(clip, label));
    return std::vector<double>(all.begin() + static_cast<long>(begin),
                               all.begin() + static_cast<long>(end));
  };
  const auto range = [](const std::vector<double>& v) {
    return std::pair{*std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
  };
  const auto [knee_min, knee_max] = range(cycle("LeftLeg.Xrotation"));  // + is flexion
  EXPECT_GE(knee_min, 0.0);
  EXPECT_LT(knee_min, 15.0);
  EXPECT_GT(knee_max, 50.0);
  EXPECT_LT(knee_max, 75.0);
  const auto [hip_min, hip_max] = range(cycle("LeftUpLeg.Xrotation"));  // - is flexion
  EXPECT_LT(hip_min, -20.0);
  EXPECT_GT(hip_max, 10.0);
  const auto [bob_min, bob_max] = range(cycle("Hips.Yposition"));
  EXPECT_GT(bob_max - bob_min, 2.0);
  EXPECT_LT(bob_max - bob_min, 6.0);
  // The arms swing against the legs: the left arm is forward (negative Y) while the left hip
  // extends (positive X).
  const auto arm = cycle("LeftArm.Yrotation");
  const auto hip = cycle("LeftUpLeg.Xrotation");
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  const double arm_mean = mean(arm);
  const double hip_mean = mean(hip);
  double covariance = 0.0;
  for (std::size_t f = 0; f < arm.size(); ++f) {
    covariance += (arm[f] - arm_mean) * (hip[f] - hip_mean);
  }
  EXPECT_LT(covariance, 0.0);
}

TEST(Sample, OptionsAreChecked) {
  EXPECT_TRUE(validate_sample_options({}).ok());
  SampleOptions options;
  options.duration_seconds = -1.0;
  EXPECT_FALSE(validate_sample_options(options).ok());
  options = {};
  options.frames_per_second = 0.0;
  EXPECT_FALSE(validate_sample_options(options).ok());
  options = {};
  options.frames_per_second = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(validate_sample_options(options).ok());
  options = {};
  options.jitter_degrees = -0.1;
  const Status status = validate_sample_options(options);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.error().message.find("jitter_degrees"), std::string::npos);
  options = {};
  options.jitter_units = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(validate_sample_options(options).ok());
  options = {};
  options.duration_seconds = 1e6;
  EXPECT_FALSE(validate_sample_options(options).ok());  // too many frames
}

}  // namespace
}  // namespace keyfit
