#include "keyfit/fit/paper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "keyfit/io/bvh.h"
#include "keyfit/noise.h"
#include "keyfit/rotation.h"
#include "test_support.h"

namespace keyfit {
namespace {

// A curve through extrema at `frames` with `values` and flat tangents, uniform time handles.
std::vector<Key> extremum_keys(const std::vector<double>& frames,
                               const std::vector<double>& values) {
  std::vector<Key> keys;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double left = k > 0 ? frames[k] - frames[k - 1] : frames[k + 1] - frames[k];
    const double right = k + 1 < frames.size() ? frames[k + 1] - frames[k] : left;
    (void)right;
    keys.push_back({frames[k], values[k], {left, 0}, {left, 0}});
  }
  return keys;
}

std::vector<double> sampled(const std::vector<Key>& keys, int frames) {
  std::vector<double> values(frames);
  sample(keys, values);
  return values;
}

double max_error(const std::vector<Key>& keys, const std::vector<double>& values) {
  const std::vector<double> fitted = sampled(keys, static_cast<int>(values.size()));
  double worst = 0;
  for (std::size_t f = 0; f < values.size(); ++f) {
    worst = std::max(worst, std::abs(fitted[f] - values[f]));
  }
  return worst;
}

TEST(PaperMethod, RecoversExactHermiteSegmentsWithTheSameKeys) {
  // Extrema every 30 frames with flat tangents and equal time handles: each segment
  // between two extrema has one inflection, at its middle. The data's keys are exactly its
  // extrema and inflections: 5 extrema, 4 inflections.
  const std::vector<Key> truth = extremum_keys({0, 30, 60, 90, 120}, {0.0, 10.0, -5.0, 8.0, 1.0});
  const std::vector<double> values = sampled(truth, 121);

  PaperOptions options;
  options.threads = 1;
  options.subdivision_tolerance = 1e-4;  // the evaluation's accuracy bounds the recovery's
  const PaperChannelFit fit = fit_channel_paper(values, options);
  EXPECT_EQ(fit.initial_keys, 9);
  ASSERT_EQ(fit.keys.size(), 9u);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(fit.keys[k].frame, 15.0 * k, 1.0) << "key " << k;
  // Negligible against the curve's range of 15: the search stops at a step of 0.05 frames.
  EXPECT_LT(max_error(fit.keys, values), 0.05);
  EXPECT_LT(fit.total_error.back(), 5e-3);
}

TEST(PaperMethod, InitialKeysOfExactSegmentsSitAtExtremaAndInflections) {
  const std::vector<Key> truth = extremum_keys({0, 40, 80, 120}, {2.0, -6.0, 4.0, 0.0});
  const PaperStart start = paper_start(sampled(truth, 121), {});
  const std::vector<int> expected = {0, 20, 40, 60, 80, 100, 120};
  std::vector<int> found;
  for (const Key& key : start.keys) found.push_back(static_cast<int>(key.frame));
  EXPECT_EQ(found, expected);
}

// The least total error over every combination of choices, by enumeration.
double brute_force(std::span<const double> values, const std::vector<Key>& keys,
                   const PaperSteps& steps, double tolerance, std::vector<Key>& best) {
  const int n = static_cast<int>(keys.size());
  std::vector<int> choice(n, 0);
  double least = std::numeric_limits<double>::infinity();
  std::vector<Key> candidate(n);
  for (;;) {
    bool valid = true;
    for (int k = 0; k < n && valid; ++k) {
      valid = paper_candidate(keys[k], choice[k], steps, k == 0 || k == n - 1, candidate[k]);
    }
    if (valid) {
      bool monotonic = true;
      for (int k = 0; k + 1 < n; ++k) {
        monotonic = monotonic &&
                    is_monotonic_segment(HermiteSegment::between(candidate[k], candidate[k + 1]));
      }
      if (monotonic) {
        const double error = paper_total_error(values, candidate, tolerance);
        if (error < least) {
          least = error;
          best = candidate;
        }
      }
    }
    int k = 0;
    while (k < n && ++choice[k] == kPaperChoices) choice[k++] = 0;
    if (k == n) break;
  }
  return least;
}

TEST(PaperMethod, DynamicProgrammeEqualsBruteForceOnThreeKeys) {
  GaussianNoise gaussian(42);
  auto noise = [&gaussian] { return 0.3 * gaussian(); };
  std::vector<double> values(25);
  for (int f = 0; f < 25; ++f) values[f] = 3 * std::sin(f * 0.2) + noise();
  const std::vector<Key> keys = {
      {0, 0.2, {6, 3}, {6, 3}}, {12, 2.0, {8, 0}, {8, 0}}, {24, -3.0, {10, -4}, {10, -4}}};
  const PaperSteps steps{1.0, 0.4, 2.0, 1.5};
  PaperOptions options;
  const PaperSearch search = paper_search(values, keys, steps, options);
  std::vector<Key> best;
  const double least = brute_force(values, keys, steps, options.subdivision_tolerance, best);
  EXPECT_NEAR(search.total_error, least, 1e-9 * (1 + least));
  EXPECT_NEAR(paper_total_error(values, search.keys, options.subdivision_tolerance), least,
              1e-9 * (1 + least));
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(search.keys[k].frame, best[k].frame);
    EXPECT_NEAR(search.keys[k].value, best[k].value, 1e-12);
    EXPECT_NEAR(search.keys[k].out.value, best[k].out.value, 1e-12);
    EXPECT_NEAR(search.keys[k].out.frame, best[k].out.frame, 1e-12);
  }
}

TEST(PaperMethod, DynamicProgrammeEqualsBruteForceOnFourKeys) {
  // 81^4 paths: enumerated over per-segment tables from the direct evaluation.
  std::vector<double> values(31);
  for (int f = 0; f < 31; ++f) values[f] = 0.01 * f * f - 0.2 * f + std::cos(f * 0.7);
  const std::vector<Key> keys = {{0, 1, {5, -1}, {5, -1}},
                                 {10, -1, {7, 0}, {7, 0}},
                                 {20, 0.5, {9, 2}, {9, 2}},
                                 {30, 4, {8, 3}, {8, 3}}};
  const PaperSteps steps{1.0, 0.3, 1.5, 0.8};
  PaperOptions options;
  options.fast = false;
  std::vector<std::vector<double>> tables(3, std::vector<double>(kPaperChoices * kPaperChoices));
  for (int s = 0; s < 3; ++s) {
    paper_segment_costs(values, keys, s, steps, options.subdivision_tolerance, false, tables[s]);
  }
  double least = std::numeric_limits<double>::infinity();
  for (int a = 0; a < kPaperChoices; ++a) {
    for (int b = 0; b < kPaperChoices; ++b) {
      const double ab = tables[0][a * kPaperChoices + b];
      for (int c = 0; c < kPaperChoices; ++c) {
        const double abc = ab + tables[1][b * kPaperChoices + c];
        for (int d = 0; d < kPaperChoices; ++d) {
          least = std::min(least, abc + tables[2][c * kPaperChoices + d]);
        }
      }
    }
  }
  const PaperSearch search = paper_search(values, keys, steps, options);
  EXPECT_NEAR(search.total_error, least, 1e-12 * (1 + least));
  EXPECT_LT(least, paper_total_error(values, keys, options.subdivision_tolerance));
}

TEST(PaperMethod, QuadraticFormCostsEqualDirectCosts) {
  GaussianNoise gaussian(9);
  auto noise = [&gaussian] { return 0.5 * gaussian(); };
  std::vector<double> values(40);
  for (int f = 0; f < 40; ++f) values[f] = 100 + 20 * std::sin(f * 0.15) + noise();
  const std::vector<Key> keys = {{0, 100, {9, 25}, {9, 25}},
                                 {13, 118, {11, 1}, {11, 1}},
                                 {26, 106, {12, -27}, {12, -27}},
                                 {39, 87, {13, -12}, {13, -12}}};
  const PaperSteps steps{1.0, 0.8, 2.0, 2.4};
  std::vector<double> fast(kPaperChoices * kPaperChoices);
  std::vector<double> direct(kPaperChoices * kPaperChoices);
  int finite = 0;
  for (int s = 0; s < 3; ++s) {
    paper_segment_costs(values, keys, s, steps, 1e-3, true, fast);
    paper_segment_costs(values, keys, s, steps, 1e-3, false, direct);
    for (int i = 0; i < kPaperChoices * kPaperChoices; ++i) {
      if (std::isinf(direct[i])) {
        EXPECT_TRUE(std::isinf(fast[i]));
        continue;
      }
      ++finite;
      EXPECT_NEAR(fast[i], direct[i], 1e-9 * (1 + direct[i])) << "segment " << s << " pair " << i;
    }
  }
  EXPECT_GT(finite, 3 * 6561 / 3);
}

TEST(PaperMethod, TotalErrorNeverIncreases) {
  GaussianNoise gaussian(1);
  auto noise = [&gaussian] { return 0.4 * gaussian(); };
  std::vector<double> values(300);
  for (int f = 0; f < 300; ++f) {
    values[f] = 10 * std::sin(f * 0.05) + 4 * std::sin(f * 0.13 + 1) + noise();
  }
  PaperOptions options;
  options.refine_below = 0.001;  // many iterations at each step
  const PaperChannelFit fit = fit_channel_paper(values, options);
  ASSERT_GE(fit.total_error.size(), 3u);
  for (std::size_t i = 1; i < fit.total_error.size(); ++i) {
    EXPECT_LE(fit.total_error[i], fit.total_error[i - 1]) << "iteration " << i;
  }
  EXPECT_LT(fit.total_error.back(), 0.5 * fit.total_error.front());
}

TEST(PaperMethod, FastPathGivesTheSameOptimumOnRealData) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  Result<Clip> clip = bvh::read_file(testing::mocap_dir("bvh") / "cmu_131_01.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  unwrap_rotations(*clip);
  PaperOptions fast;
  fast.max_iterations = 2;
  PaperOptions direct = fast;
  direct.fast = false;
  for (int c : {0, 4, 10}) {  // Hips.Xposition, Hips.Yrotation, LeftHip.Yrotation
    const auto values = clip->channel(c).subspan(300, 90);
    const PaperChannelFit a = fit_channel_paper(values, fast);
    const PaperChannelFit b = fit_channel_paper(values, direct);
    ASSERT_EQ(a.keys.size(), b.keys.size());
    EXPECT_EQ(a.iterations, b.iterations);
    for (std::size_t k = 0; k < a.keys.size(); ++k) {
      EXPECT_DOUBLE_EQ(a.keys[k].frame, b.keys[k].frame) << "channel " << c << " key " << k;
      EXPECT_NEAR(a.keys[k].value, b.keys[k].value, 1e-9);
      EXPECT_NEAR(a.keys[k].out.frame, b.keys[k].out.frame, 1e-9);
      EXPECT_NEAR(a.keys[k].out.value, b.keys[k].out.value, 1e-9);
    }
    EXPECT_NEAR(a.total_error.back(), b.total_error.back(), 1e-9 * (1 + b.total_error.back()));
  }
}

TEST(PaperMethod, ClipFitIsTheSameForAnyThreadCount) {
  GaussianNoise gaussian(2);
  auto noise = [&gaussian] { return 0.2 * gaussian(); };
  std::vector<std::vector<double>> values(6, std::vector<double>(150));
  for (int c = 0; c < 6; ++c) {
    for (int f = 0; f < 150; ++f) values[c][f] = 5 * std::sin(0.04 * f * (c + 1)) + noise();
  }
  using enum ChannelType;
  const Clip clip = testing::one_joint_clip(
      {x_position, y_position, z_position, z_rotation, x_rotation, y_rotation}, values, 1.0 / 60);
  PaperOptions one;
  one.threads = 1;
  PaperOptions two;
  two.threads = 2;
  const PaperClipFit a = reduce_paper(clip, one);
  const PaperClipFit b = reduce_paper(clip, two);
  ASSERT_EQ(a.keyed.channels.size(), 6u);
  for (int c = 0; c < 6; ++c) {
    const auto& ka = a.keyed.channels[c].keys;
    const auto& kb = b.keyed.channels[c].keys;
    ASSERT_EQ(ka.size(), kb.size());
    for (std::size_t k = 0; k < ka.size(); ++k) {
      EXPECT_EQ(ka[k].frame, kb[k].frame);
      EXPECT_EQ(ka[k].value, kb[k].value);
      EXPECT_EQ(ka[k].out.value, kb[k].out.value);
    }
  }
  EXPECT_TRUE(validate_keyed_clip(a.keyed).ok());
}

}  // namespace
}  // namespace keyfit
