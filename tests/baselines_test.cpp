// Known-answer tests of the quality benchmark's baselines (bench/baselines.h).
//
// tests/CMakeLists.txt compiles every tests/*_test.cpp into keyfit_tests, which does not link
// the bench library; there this file is empty. bench/CMakeLists.txt builds it for real as
// keyfit_baseline_tests, which links keyfit_baselines and defines KEYFIT_BASELINE_TESTS.
#ifdef KEYFIT_BASELINE_TESTS

#include "baselines.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "keyfit/curve.h"
#include "keyfit/kinematics.h"
#include "keyfit/metrics.h"
#include "keyfit/noise.h"
#include "test_support.h"

namespace keyfit::baselines {
namespace {

std::vector<double> line(int frames, double start, double slope) {
  std::vector<double> values(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) values[static_cast<std::size_t>(f)] = start + slope * f;
  return values;
}

std::vector<double> noisy_wave(int frames, unsigned seed) {
  GaussianNoise gaussian(seed);
  auto noise = [&gaussian] { return 0.3 * gaussian(); };
  std::vector<double> values(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    values[static_cast<std::size_t>(f)] =
        40 * std::sin(f * 0.05) + 10 * std::cos(f * 0.23) + noise();
  }
  return values;
}

// The largest error of keys against data, by keyfit's own evaluation (curve.h).
double max_error(const std::vector<double>& values, const std::vector<Key>& keys) {
  std::vector<double> curve(values.size());
  sample(keys, curve);
  double worst = 0.0;
  for (std::size_t f = 0; f < values.size(); ++f) {
    worst = std::max(worst, std::abs(curve[f] - values[f]));
  }
  return worst;
}

TEST(Baselines, CatmullRomKeysHaveUniformTimeHandlesAndCentralSlopes) {
  const std::vector<double> values{0, 1, 4, 9, 16, 25, 36};
  const std::vector<int> frames{0, 2, 3, 6};
  const std::vector<Key> keys = catmull_rom_keys(values, frames);
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_DOUBLE_EQ(keys[0].out.frame, 2.0);
  EXPECT_DOUBLE_EQ(keys[0].out.value, (4.0 - 0.0) / 2 * 2);  // one-sided slope 2, handle 2
  EXPECT_DOUBLE_EQ(keys[1].in.frame, 2.0);
  EXPECT_DOUBLE_EQ(keys[1].out.frame, 1.0);
  EXPECT_DOUBLE_EQ(keys[1].in.value, (9.0 - 0.0) / 3 * 2);  // central slope 3
  EXPECT_DOUBLE_EQ(keys[1].out.value, 3.0);
  EXPECT_DOUBLE_EQ(keys[2].in.frame, 1.0);
  EXPECT_DOUBLE_EQ(keys[2].out.frame, 3.0);
  EXPECT_DOUBLE_EQ(keys[2].out.value, (36.0 - 4.0) / 4 * 3);
  EXPECT_DOUBLE_EQ(keys[3].in.value, (36.0 - 9.0) / 3 * 3);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    EXPECT_DOUBLE_EQ(keys[k].value, values[static_cast<std::size_t>(frames[k])]);
  }
  // The baseline's fast error equals keyfit's evaluation of the same keys.
  EXPECT_NEAR(catmull_rom_error(values, frames).max, max_error(values, keys), 1e-12);
}

TEST(Baselines, LinearKeysInterpolateLinearly) {
  const std::vector<double> values{0, 5, -1, 7, 2, 2, 3, 9};
  const std::vector<int> frames{0, 3, 7};
  std::vector<double> curve(values.size());
  sample(linear_keys(values, frames), curve);
  for (int f = 0; f < 8; ++f) {
    const double expected = f <= 3 ? 7.0 * f / 3 : 7 + 2.0 * (f - 3) / 4;
    EXPECT_NEAR(curve[static_cast<std::size_t>(f)], expected, 1e-12) << f;
  }
}

TEST(Baselines, RdpCatmullRomMeetsItsToleranceOnNoisyData) {
  const std::vector<double> values = noisy_wave(400, 7);
  for (double tolerance : {0.5, 1.0, 2.0}) {
    const std::vector<Key> keys = rdp_catmull_rom(values, tolerance);
    EXPECT_LE(max_error(values, keys), tolerance + 1e-9) << tolerance;
    EXPECT_LT(keys.size(), values.size() / 2) << tolerance;
    EXPECT_EQ(keys.front().frame, 0.0);
    EXPECT_EQ(keys.back().frame, 399.0);
    const std::vector<Key> greedy = greedy_catmull_rom(values, tolerance);
    EXPECT_LE(max_error(values, greedy), tolerance + 1e-9) << tolerance;
  }
}

TEST(Baselines, StraightLineNeedsTwoKeys) {
  const std::vector<double> values = line(100, 3.0, -0.7);
  EXPECT_EQ(rdp_frames(values, 0.01), (std::vector<int>{0, 99}));
  EXPECT_EQ(rdp_catmull_rom(values, 0.01).size(), 2u);
  EXPECT_EQ(greedy_catmull_rom(values, 0.01).size(), 2u);
  int spacing = 0;
  EXPECT_EQ(uniform_catmull_rom(values, 0.01, &spacing).size(), 2u);
  EXPECT_EQ(spacing, 99);
}

TEST(Baselines, RdpSplitsAtTheFarthestFrame) {
  // A tent: the apex is the only frame off the chord.
  const std::vector<double> values{0, 1, 2, 3, 4, 3, 2, 1, 0};
  EXPECT_EQ(rdp_frames(values, 0.5), (std::vector<int>{0, 4, 8}));
}

TEST(Baselines, UniformSpacingMeetsItsTolerance) {
  const std::vector<double> values = noisy_wave(300, 3);
  int spacing = 0;
  const std::vector<Key> keys = uniform_catmull_rom(values, 1.0, &spacing);
  EXPECT_LE(max_error(values, keys), 1.0 + 1e-9);
  ASSERT_GE(spacing, 1);
  for (std::size_t k = 0; k + 2 < keys.size(); ++k) {
    EXPECT_DOUBLE_EQ(keys[k + 1].frame - keys[k].frame, spacing);
  }
  EXPECT_EQ(keys.back().frame, 299.0);
  // A tolerance of zero keeps every frame.
  EXPECT_EQ(uniform_catmull_rom(values, 0.0).size(), values.size());
}

TEST(Baselines, ReduceBaselineUsesTheToleranceOfEachKind) {
  std::vector<std::vector<double>> values;
  for (unsigned c = 0; c < 6; ++c) values.push_back(noisy_wave(200, c + 1));
  using enum ChannelType;
  const Clip clip = testing::one_joint_clip(
      {x_position, z_rotation, x_rotation, y_rotation, y_position, z_position}, values);
  for (Method method : {Method::rdp, Method::greedy, Method::uniform}) {
    const KeyedClip keyed = reduce_baseline(clip, method, 0.5, 2.0, 2);
    ASSERT_TRUE(validate_keyed_clip(keyed).ok());
    const ClipError error = keyed_error(clip, keyed);
    EXPECT_LE(error.rotation.max, 0.5 + 1e-9);
    EXPECT_LE(error.translation.max, 2.0 + 1e-9);
    EXPECT_GT(error.translation.max, 0.5);  // the looser bound is used, not the tighter one
  }
}

// Every key set of exactly K keys including both ends, and its largest segment error.
double brute_force_minimax(const SalientTable& table, int keys) {
  const int n = table.frames();
  double best = std::numeric_limits<double>::infinity();
  // Interior keys as a bitmask over frames 1 .. n-2.
  for (unsigned mask = 0; mask < (1u << (n - 2)); ++mask) {
    if (std::popcount(mask) != keys - 2) continue;
    double worst = 0.0;
    int previous = 0;
    for (int f = 1; f < n; ++f) {
      if (f == n - 1 || (mask >> (f - 1)) & 1u) {
        worst = std::max(worst, table.at(previous, f));
        previous = f;
      }
    }
    best = std::min(best, worst);
  }
  return best;
}

TEST(Baselines, SalientPosesDynamicProgrammeEqualsBruteForce) {
  // 12 frames of 3 "joints" on random paths.
  const int frames = 12;
  const int joints = 3;
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  std::vector<double> positions(frames * joints * 3);
  for (int f = 1; f < frames; ++f) {
    for (int n = 0; n < joints * 3; ++n) {
      positions[static_cast<std::size_t>(f * joints * 3 + n)] =
          positions[static_cast<std::size_t>((f - 1) * joints * 3 + n)] + step(random);
    }
  }
  for (int max_span : {0, 5}) {
    const SalientTable table(positions, frames, joints, max_span, 1);
    // The table itself, against its definition.
    EXPECT_EQ(table.at(3, 4), 0.0);
    const double t = 1.0 / 3.0;
    double expected = 0.0;
    for (int f = 3; f <= 4; ++f) {
      const double u = (f - 2) * t;
      for (int j = 0; j < joints; ++j) {
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
          const auto at = [&](int g) {
            return positions[static_cast<std::size_t>((g * joints + j) * 3 + a)];
          };
          const double d = at(f) - (at(2) + u * (at(5) - at(2)));
          d2 += d * d;
        }
        expected = std::max(expected, std::sqrt(d2));
      }
    }
    EXPECT_NEAR(table.at(2, 5), expected, 1e-12);

    const std::vector<int> counts{2, 3, 4, 5, 12};
    const std::vector<SalientSelection> selections = salient_poses(table, counts);
    ASSERT_EQ(selections.size(), counts.size());
    for (const SalientSelection& s : selections) {
      const double brute = brute_force_minimax(table, s.keys);
      if (std::isinf(brute)) {
        EXPECT_TRUE(std::isinf(s.error)) << s.keys;
        EXPECT_TRUE(s.frames.empty());
        continue;
      }
      EXPECT_NEAR(s.error, brute, 1e-12) << "K = " << s.keys << ", span " << max_span;
      ASSERT_EQ(s.frames.size(), static_cast<std::size_t>(s.keys));
      EXPECT_EQ(s.frames.front(), 0);
      EXPECT_EQ(s.frames.back(), frames - 1);
      double worst = 0.0;
      for (std::size_t k = 0; k + 1 < s.frames.size(); ++k) {
        ASSERT_LT(s.frames[k], s.frames[k + 1]);
        worst = std::max(worst, table.at(s.frames[k], s.frames[k + 1]));
      }
      EXPECT_DOUBLE_EQ(worst, s.error);
    }
    EXPECT_EQ(selections.back().error, 0.0);  // every frame a key
  }
  // With segments of at most 5 frames, 12 frames need at least 4 keys (3 segments).
  const SalientTable capped(positions, frames, joints, 5, 1);
  const std::vector<int> two{2, 3, 4};
  const auto capped_selection = salient_poses(capped, two);
  EXPECT_TRUE(std::isinf(capped_selection[0].error));
  EXPECT_TRUE(std::isinf(capped_selection[1].error));
  EXPECT_TRUE(std::isfinite(capped_selection[2].error));
}

TEST(Baselines, MaxJointErrorMeasuresWorldDistance) {
  // A root at the origin with a child 10 units along x: rotating the root by 6 degrees about z
  // moves the child by 2 * 10 * sin(3 deg).
  Clip clip;
  Joint root;
  root.name = "Root";
  root.channels = {ChannelType::z_rotation, ChannelType::x_rotation, ChannelType::y_rotation};
  Joint end;
  end.name = "Root_End";
  end.parent = 0;
  end.offset = {10, 0, 0};
  end.end_site = true;
  clip.skeleton.joints = {root, end};
  finalize_skeleton(clip.skeleton);
  clip.frame_count = 2;
  clip.samples.assign(6, 0.0);
  Clip moved = clip;
  moved.channel(0)[1] = 6.0;
  EXPECT_NEAR(max_joint_error(clip, moved), 20 * std::sin(3 * std::numbers::pi / 180), 1e-12);
  EXPECT_EQ(max_joint_error(clip, clip), 0.0);
}

TEST(Baselines, PoseKeysShareFramesAndInterpolateTheData) {
  std::vector<std::vector<double>> values;
  for (unsigned c = 0; c < 3; ++c) values.push_back(noisy_wave(50, c + 5));
  using enum ChannelType;
  const Clip clip = testing::one_joint_clip({x_position, y_position, z_position}, values);
  const std::vector<int> frames{0, 10, 25, 49};
  const KeyedClip keyed = pose_keys_catmull_rom(clip, frames);
  ASSERT_TRUE(validate_keyed_clip(keyed).ok());
  const Clip sampled = sample_keyed_clip(keyed);
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(keyed.channels[static_cast<std::size_t>(c)].keys.size(), 4u);
    for (int f : frames) {
      EXPECT_NEAR(sampled.channel(c)[static_cast<std::size_t>(f)],
                  clip.channel(c)[static_cast<std::size_t>(f)], 1e-12);
    }
  }
}

}  // namespace
}  // namespace keyfit::baselines

#endif  // KEYFIT_BASELINE_TESTS
