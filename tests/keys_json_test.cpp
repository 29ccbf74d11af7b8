#include "keyfit/io/keys_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "keyfit/fit/paper.h"
#include "keyfit/io/bvh.h"
#include "keyfit/metrics.h"
#include "keyfit/sample.h"
#include "test_support.h"

namespace keyfit {
namespace {

KeyedClip small_keyed_clip() {
  KeyedClip keyed;
  keyed.source = "walk.bvh";
  keyed.skeleton.joints.push_back({"Hips",
                                   -1,
                                   {0, 0, 0},
                                   {ChannelType::y_position, ChannelType::z_rotation,
                                    ChannelType::x_rotation, ChannelType::y_rotation}});
  keyed.skeleton.joints.push_back({"Hips_End", 0, {0, 1, 0}, {}, {}, true});
  finalize_skeleton(keyed.skeleton);
  keyed.frame_time = 1.0 / 120;
  keyed.frame_count = 11;
  for (int c = 0; c < 4; ++c) {
    keyed.channels.push_back(
        {{{0, 1.5 * c, {2.5, 0.1}, {2.5, 0.1}}, {10, -0.25 + c, {4, -1e-7}, {3.25, 2}}}});
  }
  return keyed;
}

TEST(KeysJson, WritesTheDocumentedLayout) {
  const nlohmann::json document = nlohmann::json::parse(keys_json::format(small_keyed_clip()));
  EXPECT_EQ(document["format"], "keyfit.keys");
  EXPECT_EQ(document["version"], 1);
  EXPECT_EQ(document["source"], "walk.bvh");
  EXPECT_DOUBLE_EQ(document["frame_time"].get<double>(), 1.0 / 120);
  EXPECT_EQ(document["frame_count"], 11);
  ASSERT_EQ(document["channels"].size(), 4u);
  EXPECT_EQ(document["channels"][0]["joint"], "Hips");
  EXPECT_EQ(document["channels"][0]["channel"], "Yposition");
  EXPECT_EQ(document["channels"][3]["channel"], "Yrotation");
  const auto& key = document["channels"][2]["keys"][1];
  EXPECT_DOUBLE_EQ(key["frame"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(key["value"].get<double>(), 1.75);
  EXPECT_DOUBLE_EQ(key["in"][0].get<double>(), 4);
  EXPECT_DOUBLE_EQ(key["in"][1].get<double>(), -1e-7);
  EXPECT_DOUBLE_EQ(key["out"][0].get<double>(), 3.25);
  EXPECT_DOUBLE_EQ(key["out"][1].get<double>(), 2);
}

TEST(KeysJson, RoundTripIsExact) {
  const KeyedClip keyed = small_keyed_clip();
  Result<KeyedClip> back = keys_json::parse(keys_json::format(keyed), "k.json", keyed.skeleton);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->channels.size(), keyed.channels.size());
  for (std::size_t c = 0; c < keyed.channels.size(); ++c) {
    for (std::size_t k = 0; k < keyed.channels[c].keys.size(); ++k) {
      const Key& a = keyed.channels[c].keys[k];
      const Key& b = back->channels[c].keys[k];
      EXPECT_EQ(a.frame, b.frame);
      EXPECT_EQ(a.value, b.value);
      EXPECT_EQ(a.in.frame, b.in.frame);
      EXPECT_EQ(a.in.value, b.in.value);
      EXPECT_EQ(a.out.frame, b.out.frame);
      EXPECT_EQ(a.out.value, b.out.value);
    }
  }
}

TEST(KeysJson, RejectsAFileForAnotherSkeleton) {
  KeyedClip keyed = small_keyed_clip();
  const std::string text = keys_json::format(keyed);
  keyed.skeleton.joints[0].name = "Pelvis";
  Result<KeyedClip> back = keys_json::parse(text, "k.json", keyed.skeleton);
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.error().message, "k.json: channel 0 should be Pelvis.Yposition");
}

TEST(KeysJson, ReducedBvhEqualsTheKeysEvaluatedAtEveryFrame) {
  // What `keyfit reduce -o a.json -o a.bvh` writes: the .bvh must be the .json's curves.
  SampleOptions sample;
  sample.duration_seconds = 1.5;
  const Clip clip = make_sample_clip(sample);
  PaperOptions options;
  options.max_iterations = 3;
  const PaperClipFit fit = reduce_paper(clip, options);
  Result<Clip> written = bvh::parse(bvh::format(sample_keyed_clip(fit.keyed)), "a.bvh");
  ASSERT_TRUE(written.ok()) << written.error().message;
  Result<KeyedClip> keys = keys_json::parse(keys_json::format(fit.keyed), "a.json", clip.skeleton);
  ASSERT_TRUE(keys.ok()) << keys.error().message;
  for (int c = 0; c < clip.channel_count(); ++c) {
    const auto& channel_keys = keys->channels[c].keys;
    for (int f = 0; f < clip.frame_count; ++f) {
      ASSERT_NEAR(written->channel(c)[f], evaluate(channel_keys, f), 1e-9)
          << clip.channel_label(c) << " frame " << f;
    }
  }
  // And the fit is a real one: it follows the walk closely.
  const ClipError error = keyed_error(clip, fit.keyed);
  EXPECT_LT(error.rotation.rms, 1.0);
}

}  // namespace
}  // namespace keyfit
