// The key track of the default method (src/fit/key_track.h): every edit keeps the layout,
// the channels' values and the flags in step, as its invariant checker says.
#include "fit/key_track.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "fit/group_fit.h"
#include "fit/key_edits.h"
#include "keyfit/fit/signal.h"
#include "keyfit/noise.h"

namespace keyfit::fit {
namespace {

// Two channels of smooth motion with noise, and their targets.
struct TwoChannels {
  explicit TwoChannels(int frames, std::uint64_t seed = 1) {
    GaussianNoise noise(seed);
    for (int c = 0; c < 2; ++c) {
      data[c].resize(frames);
      for (int f = 0; f < frames; ++f) {
        data[c][f] = std::sin(0.05 * f * (c + 1)) * 10.0 + 0.05 * noise();
      }
      targets.push_back({data[c], 0.3, 0.05, std::vector<double>(frames, 0.0), false, 0.0, {}, {}});
    }
  }
  std::vector<double> data[2];
  std::vector<ChannelTarget> targets;
};

void expect_consistent(const KeyTrack& track) {
  EXPECT_EQ(track.check(), "") << track.check();
}

TEST(KeyTrack, NewTrackIsConsistentAndZero) {
  const KeyTrack track({0, 5, 9}, 2);
  expect_consistent(track);
  EXPECT_EQ(track.key_count(), 3);
  EXPECT_EQ(track.channel_count(), 2u);
  EXPECT_EQ(track.layout().out_handle, (std::vector<double>{5, 4}));
  EXPECT_EQ(track.values(1).value, (std::vector<double>{0, 0, 0}));
  EXPECT_FALSE(track.hold(0));
  EXPECT_FALSE(track.still(1));
}

TEST(KeyTrack, InsertKeepsEveryVectorInStep) {
  KeyTrack track({0, 10, 20}, 2);
  track.values(0).value = {1, 2, 3};
  track.values(1).slope_in = track.values(1).slope_out = {4, 5, 6};
  track.pin(1);
  track.insert_keys({3, 3, 10, 15, 17});  // 3 twice, 10 a key already
  expect_consistent(track);
  EXPECT_EQ(track.layout().frames, (std::vector<int>{0, 3, 10, 15, 17, 20}));
  // New keys take the value of the key before them, zero slopes and no flags.
  EXPECT_EQ(track.values(0).value, (std::vector<double>{1, 1, 2, 2, 2, 3}));
  EXPECT_EQ(track.values(1).slope_in, (std::vector<double>{4, 0, 5, 0, 0, 6}));
  EXPECT_TRUE(track.pinned(2));
  EXPECT_FALSE(track.pinned(3));
  EXPECT_EQ(track.layout().in_handle, (std::vector<double>{3, 7, 5, 2, 3}));
}

TEST(KeyTrack, EraseMergesSegmentsWithHandlesAtAThird) {
  KeyTrack track({0, 4, 10, 16}, 1);
  track.set_handles(1, 3.0, 8.0);
  track.set_hold(2);
  track.erase_key(1);
  expect_consistent(track);
  EXPECT_EQ(track.layout().frames, (std::vector<int>{0, 10, 16}));
  EXPECT_EQ(track.layout().out_handle[0], 10.0);
  EXPECT_TRUE(track.layout().parameters[0].empty());
  EXPECT_TRUE(track.still(1));
  track.erase_key(2);  // the last key: its segment goes, no merge
  expect_consistent(track);
  EXPECT_EQ(track.layout().frames, (std::vector<int>{0, 10}));
  track.erase_key(0);
  expect_consistent(track);
  EXPECT_EQ(track.key_count(), 1);
}

TEST(KeyTrack, RefitKeepsPinnedKeysAndHolds) {
  const TwoChannels data(60);
  KeyTrack track({0, 20, 30, 59}, 2);
  track.set_hold(1);
  track.values(0).value[1] = track.values(0).value[2] = 7.0;
  track.pin(3);
  track.values(1).value[3] = -2.0;
  track.values(0).corner[2] = 1;
  track.refit(data.targets, 0, 3, false);
  expect_consistent(track);
  EXPECT_EQ(track.values(0).value[1], 7.0);
  EXPECT_EQ(track.values(0).value[2], 7.0);
  EXPECT_EQ(track.values(1).value[3], -2.0);
  EXPECT_NE(track.values(1).value[0], 0.0);
}

TEST(KeyTrack, CheckNamesWhatIsWrong) {
  KeyTrack track({0, 5, 9}, 1);
  track.set_mandatory({0, 6, 9}, {{}});
  EXPECT_EQ(track.check(), "mandatory frame 6 is not a key");
  track.set_mandatory({0, 9}, {{5}});
  EXPECT_EQ(track.check(), "jump 5 not mandatory");
  track.set_mandatory({0, 9}, {{}});
  track.values(0).slope_in[1] = 1.0;
  EXPECT_EQ(track.check(), "channel 0 key 1: two slopes without a corner");
  track.values(0).corner[1] = 1;
  expect_consistent(track);
}

TEST(KeyTrack, EmptyCopyAndRemovalKeepTheMandatoryFramesAndJumps) {
  const TwoChannels data(120);
  std::vector<int> frames = {51};
  for (int k = 0; k < 13; ++k) frames.push_back(std::min(119, k * 10));
  std::sort(frames.begin(), frames.end());
  KeyTrack track(frames, 2);
  track.set_mandatory({0, 50, 51, 119}, {{50}, {}});
  track.refit(data.targets, 0, track.key_count() - 1, false);
  EXPECT_EQ(track.empty_copy().mandatory(), track.mandatory());
  SelectionOptions options;
  while (removal_pass(data.targets, track, options, 0.0)) expect_consistent(track);
  expect_consistent(track);
  EXPECT_EQ(track.mandatory(), (std::vector<int>{0, 50, 51, 119}));
  EXPECT_EQ(track.jumps(0), (std::vector<int>{50}));
  EXPECT_LT(track.key_count(), 14);
}

TEST(KeyTrack, RandomEditsKeepTheInvariants) {
  const int frames = 200;
  const TwoChannels data(frames, 7);
  std::mt19937 random(12345);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
  KeyTrack track({0, 100, frames - 1}, 2);
  track.set_mandatory({0, 100, frames - 1}, {{}, {}});
  for (int step = 0; step < 400; ++step) {
    const int n = track.key_count();
    switch (uniform(0, 5)) {
      case 0: {  // insert a few frames, sorted, possibly repeated or keys already
        std::vector<int> at(uniform(1, 4));
        for (int& f : at) f = uniform(0, frames - 1);
        std::sort(at.begin(), at.end());
        track.insert_keys(at);
        break;
      }
      case 1: {  // erase a key that is not mandatory
        const int k = uniform(0, n - 1);
        if (!track.is_mandatory(track.frame(k))) track.erase_key(k);
        break;
      }
      case 2: {  // reshape a segment's handles
        const int s = uniform(0, n - 2);
        const double interval = track.frame(s + 1) - track.frame(s);
        track.set_handles(s, interval * uniform(1, 8) / 4.0, interval * uniform(1, 8) / 4.0);
        break;
      }
      case 3:  // a hold or a pinned key
        if (uniform(0, 1)) {
          track.set_hold(uniform(0, n - 2));
        } else {
          track.pin(uniform(0, n - 1));
        }
        break;
      case 4:  // a corner
        track.values(uniform(0, 1)).corner[uniform(0, n - 1)] = 1;
        break;
      default:
        track.refit(data.targets, 0, n - 1, false);
    }
    ASSERT_EQ(track.check(), "") << "after step " << step;
  }
}

TEST(KeyTrack, GroupFitKeepsEachChannelsJumps) {
  std::vector<double> values(300);
  for (int f = 0; f < 300; ++f) values[f] = std::sin(0.03 * f) + (f > 150 ? 20.0 : 0.0);
  const std::vector<ChannelTarget> targets = {
      {values, 0.05, 0.001, std::vector<double>(300, 0.0), false, 0.0, {}, {}}};
  const KeyTrack track = fit_group(targets, 300, SelectionOptions{});
  expect_consistent(track);
  EXPECT_EQ(track.jumps(0), find_jumps(values, kTuning.jump_ratio, 0.001, 2 * 0.05));
  EXPECT_EQ(track.jumps(0), (std::vector<int>{150}));
}

}  // namespace
}  // namespace keyfit::fit
