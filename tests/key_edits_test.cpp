// Key edits (src/fit/key_edits.h) on small hand-built fits whose answers are known.
#include "fit/key_edits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit_support.h"

namespace keyfit::fit {
namespace {

using testing::target;

std::vector<double> samples(int frames, double (*shape)(double)) {
  std::vector<double> data(frames);
  for (int f = 0; f < frames; ++f) data[f] = shape(f);
  return data;
}

double line(double f) {
  return 2 * f + 1;
}
double bump(double f) {
  return 10 * std::exp(-0.5 * (f - 20) * (f - 20) / 9.0);
}

TEST(KeyEdits, RefitRecoversALine) {
  const std::vector<double> data = samples(21, line);
  ChannelTarget channel = target(data, 0.1);
  channel.slope_prior.assign(21, 2.0);  // the line's: the weak prior then pulls nowhere
  KeyTrack fit({0, 10, 20}, 1);
  fit.refit({&channel, 1}, 0, 2, false);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(fit.values(0).value[k], line(fit.layout().frames[k]), 1e-9);
    EXPECT_NEAR(fit.values(0).slope_out[k], 2.0, 1e-9);
  }
}

TEST(KeyEdits, RefitWithFixedEndsKeepsThem) {
  const std::vector<double> data = samples(21, line);
  const ChannelTarget channel = target(data, 0.1);
  KeyTrack fit({0, 10, 20}, 1);
  fit.refit({&channel, 1}, 0, 2, true);
  EXPECT_EQ(fit.values(0).value[0], 0.0);
  EXPECT_EQ(fit.values(0).value[2], 0.0);
  EXPECT_NE(fit.values(0).value[1], 0.0);
}

TEST(KeyEdits, WorstRatioIsTheLargestErrorOverTolerance) {
  std::vector<double> data(11, 0.0);
  data[7] = -3.0;
  data[2] = 1.0;
  const ChannelTarget channel = target(data, 0.5);
  const KeyTrack fit({0, 10}, 1);  // the zero curve
  int worst = -1;
  EXPECT_DOUBLE_EQ(worst_ratio({&channel, 1}, fit, 0, 1, &worst), 6.0);
  EXPECT_EQ(worst, 7);
  // bound_data, when given, is what the bound is measured against.
  std::vector<double> bound(11, 0.0);
  bound[4] = 0.25;
  ChannelTarget estimate = channel;
  estimate.bound_data = bound;
  EXPECT_DOUBLE_EQ(worst_ratio({&estimate, 1}, fit, 0, 1, &worst), 0.5);
  EXPECT_EQ(worst, 4);
}

TEST(KeyEdits, InsertUntilWithinMeetsTheBound) {
  const std::vector<double> data = samples(41, bump);
  const ChannelTarget channel = target(data, 0.05);
  KeyTrack fit({0, 40}, 1);
  fit.refit({&channel, 1}, 0, 1, false);
  ASSERT_GT(worst_ratio({&channel, 1}, fit, 0, 1), 1.0);
  insert_until_within({&channel, 1}, fit);
  const int last = fit.key_count() - 1;
  EXPECT_LE(worst_ratio({&channel, 1}, fit, 0, last), 1.0);
  EXPECT_GT(fit.key_count(), 2);
  EXPECT_EQ(fit.layout().frames.front(), 0);
  EXPECT_EQ(fit.layout().frames.back(), 40);
  // The first insertion is at the worst frame of the single cubic: the bump's peak.
  EXPECT_TRUE(std::binary_search(fit.layout().frames.begin(), fit.layout().frames.end(), 20));
}

TEST(KeyEdits, RemovalPassesLeaveOnlyTheKeysALineNeeds) {
  const std::vector<double> data = samples(41, line);
  const ChannelTarget channel = target(data, 0.01);
  KeyTrack fit({0, 5, 10, 15, 20, 25, 30, 35, 40}, 1);
  fit.refit({&channel, 1}, 0, 8, false);
  SelectionOptions options;
  options.weighted = false;
  fit.set_mandatory({0, 40}, {{}});
  while (removal_pass({&channel, 1}, fit, options, 0.0)) {
  }
  EXPECT_EQ(fit.layout().frames, (std::vector<int>{0, 40}));
  KeyTrack with_mandatory({0, 5, 10, 15, 20, 25, 30, 35, 40}, 1);
  with_mandatory.refit({&channel, 1}, 0, 8, false);
  with_mandatory.set_mandatory({0, 25, 40}, {{}});
  while (removal_pass({&channel, 1}, with_mandatory, options, 0.0)) {
  }
  EXPECT_EQ(with_mandatory.layout().frames, (std::vector<int>{0, 25, 40}));
}

TEST(KeyEdits, RemovalPassKeepsKeysTheBoundNeeds) {
  const std::vector<double> data = samples(41, bump);
  const ChannelTarget channel = target(data, 0.05);
  KeyTrack fit({0, 5, 10, 15, 20, 25, 30, 35, 40}, 1);
  fit.refit({&channel, 1}, 0, 8, false);
  insert_until_within({&channel, 1}, fit);
  SelectionOptions options;
  options.weighted = false;
  fit.set_mandatory({0, 40}, {{}});
  while (removal_pass({&channel, 1}, fit, options, 0.0)) {
  }
  EXPECT_LE(worst_ratio({&channel, 1}, fit, 0, fit.key_count() - 1), 1.0);
  EXPECT_GT(fit.key_count(), 2);
}

// Keys 1 and 2 hold the value 5; key 0 (value 0) leaves towards it with slope `slope`.
KeyTrack rise_into_hold(double slope) {
  KeyTrack fit({0, 10, 20}, 1);
  fit.set_hold(1);
  KeyValues& values = fit.values(0);
  values.value = {0.0, 5.0, 5.0};
  values.slope_in[0] = values.slope_out[0] = slope;
  return fit;
}

TEST(KeyEdits, LimitOvershootClampsTheSlopeIntoAHold) {
  // Handle 10 times slope 2 over the gap 5 is 4: past 3 the segment swings over the hold's
  // value, which the data (a ramp into it) do not.
  std::vector<double> data(21, 5.0);
  for (int f = 0; f <= 10; ++f) data[f] = 0.5 * f;
  const ChannelTarget channel = target(data, 5.0);
  KeyTrack fit = rise_into_hold(2.0);
  limit_overshoot({&channel, 1}, fit);
  EXPECT_DOUBLE_EQ(fit.values(0).slope_out[0], 1.5);  // 3 x gap / handle
  EXPECT_DOUBLE_EQ(fit.values(0).slope_in[0], 1.5);
  EXPECT_TRUE(fit.pinned(0));
  EXPECT_EQ(fit.layout().frames, (std::vector<int>{0, 10, 20}));
}

TEST(KeyEdits, LimitOvershootKeepsASwingTheDataMake) {
  std::vector<double> data(21, 5.0);
  for (int f = 0; f <= 10; ++f) data[f] = 0.5 * f;
  data[8] = 7.0;  // the data pass the hold's value by 2, more than the tolerance
  const ChannelTarget channel = target(data, 1.0);
  KeyTrack fit = rise_into_hold(2.0);
  limit_overshoot({&channel, 1}, fit);
  EXPECT_EQ(fit.values(0).slope_out[0], 2.0);
  EXPECT_FALSE(fit.pinned(0));
}

TEST(KeyEdits, NewTrackHasHandlesAtAThird) {
  const KeyTrack fit({0, 4, 10}, 2);
  EXPECT_EQ(fit.channel_count(), 2u);
  EXPECT_EQ(fit.layout().out_handle, (std::vector<double>{4.0, 6.0}));
  EXPECT_EQ(fit.layout().in_handle, (std::vector<double>{4.0, 6.0}));
  EXPECT_FALSE(fit.still(0));
  EXPECT_FALSE(fit.still(1));
  EXPECT_EQ(fit.check(), "");
}

}  // namespace
}  // namespace keyfit::fit
