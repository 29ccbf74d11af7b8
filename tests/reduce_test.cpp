// keyfit::reduce, the one entry point: both methods behind it, the same preparation (settings
// and clip validated, rotations unwrapped once), and figures that agree with an independent
// measurement of the keys it returns.
#include "keyfit/reduce.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <nlohmann/json.hpp>

#include "fit/tolerance_fit.h"
#include "keyfit/io/bvh.h"
#include "keyfit/io/keys_json.h"
#include "keyfit/io/summary_json.h"
#include "keyfit/kinematics.h"
#include "keyfit/rotation.h"
#include "keyfit/sample.h"
#include "test_support.h"

namespace keyfit {
namespace {

// The built-in walk, short, with its jitter.
Clip walk(double seconds = 1.5) {
  SampleOptions options;
  options.duration_seconds = seconds;
  return make_sample_clip(options);
}

// Every figure of `reduction`, measured again here from its keys and target.
void expect_figures_match_the_keys(const Reduction& reduction) {
  const Clip& target = reduction.target;
  const Clip fitted = sample_keyed_clip(reduction.keyed);
  ASSERT_EQ(reduction.channels.size(), static_cast<std::size_t>(target.channel_count()));
  int keys = 0;
  double rotation_max = 0;
  for (int c = 0; c < target.channel_count(); ++c) {
    const ChannelFigures& figures = reduction.channels[c];
    const ChannelRef ref = target.channel_ref(c);
    EXPECT_EQ(figures.joint, ref.joint);
    EXPECT_EQ(figures.type, ref.type);
    EXPECT_EQ(figures.keys, static_cast<int>(reduction.keyed.channels[c].keys.size()));
    double worst = 0;
    double squares = 0;
    for (int f = 0; f < target.frame_count; ++f) {
      double d = fitted.channel(c)[f] - target.channel(c)[f];
      if (kind_of(ref.type) == ChannelKind::rotation) d = angle_difference(d, 0);
      worst = std::max(worst, std::abs(d));
      squares += d * d;
    }
    EXPECT_NEAR(figures.max, worst, 1e-12) << c;
    EXPECT_NEAR(figures.rms, std::sqrt(squares / target.frame_count), 1e-12) << c;
    EXPECT_NEAR(
        std::abs(fitted.channel(c)[figures.max_frame] - target.channel(c)[figures.max_frame]),
        worst, 1e-9)
        << c;
    keys += figures.keys;
    if (kind_of(ref.type) == ChannelKind::rotation) rotation_max = std::max(rotation_max, worst);
  }
  EXPECT_EQ(reduction.total.keys, keys);
  EXPECT_EQ(reduction.total.keys, reduction.keyed.key_count());
  EXPECT_EQ(reduction.total.keys, reduction.rotation.keys + reduction.translation.keys);
  EXPECT_EQ(reduction.total.samples,
            static_cast<long long>(target.channel_count()) * target.frame_count);
  EXPECT_EQ(reduction.rotation.max, rotation_max);

  // World space, by forward kinematics on both clips.
  ASSERT_EQ(reduction.joints.size(), target.skeleton.joints.size());
  std::vector<Eigen::Vector3d> a;
  std::vector<Eigen::Vector3d> b;
  double joint_max = 0;
  for (std::size_t j = 0; j < target.skeleton.joints.size(); ++j) {
    double worst = 0;
    for (int f = 0; f < target.frame_count; ++f) {
      joint_positions(target, f, a);
      joint_positions(fitted, f, b);
      worst = std::max(worst, (a[j] - b[j]).norm());
    }
    EXPECT_NEAR(reduction.joints[j].max, worst, 1e-9) << j;
    joint_max = std::max(joint_max, worst);
  }
  EXPECT_NEAR(reduction.max_joint_error, joint_max, 1e-9);
}

TEST(Reduce, DefaultMethodFiguresMatchItsKeys) {
  ReduceSettings settings;
  settings.bounds.rotation = 0.5;
  settings.bounds.translation = 0.2;
  Result<Reduction> done = reduce(walk(), settings);
  ASSERT_TRUE(done.ok()) << done.error().message;
  expect_figures_match_the_keys(*done);
  for (const ChannelFigures& channel : done->channels) {
    EXPECT_EQ(channel.tolerance, channel.kind == ChannelKind::rotation ? 0.5 : 0.2);
    EXPECT_LE(channel.max, channel.tolerance * (1 + 1e-9));
    EXPECT_GT(channel.jitter, 0.0);
  }
  EXPECT_GT(done->total.keys, 0);
  EXPECT_LT(done->total.keys, done->total.samples / 5);
}

TEST(Reduce, PaperMethodFiguresMatchItsKeys) {
  ReduceSettings settings;
  settings.method = Method::paper;
  Result<Reduction> done = reduce(walk(1.0), settings);
  ASSERT_TRUE(done.ok()) << done.error().message;
  expect_figures_match_the_keys(*done);
  int initial = 0;
  for (const ChannelFigures& channel : done->channels) {
    EXPECT_EQ(channel.tolerance, 0.0);  // the paper's method has no bound
    EXPECT_GE(channel.initial_keys, 2);
    EXPECT_LE(channel.iterations, settings.paper.max_iterations);
    initial += channel.initial_keys;
  }
  EXPECT_EQ(done->initial_keys, initial);
  EXPECT_GT(done->max_iterations, 0);
}

// The progress hook: called from the fitting threads, never past 1, ending at 1 for each method
// (the paper's method once per channel), and the keys are those of a run without it.
TEST(Reduce, ReportsProgressWithoutChangingTheKeys) {
  for (const Method method : {Method::tolerance, Method::paper}) {
    ReduceSettings settings;
    settings.method = method;
    settings.threads = 2;
    const Clip clip = walk(1.0);
    Result<Reduction> plain = reduce(clip, settings);
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    std::mutex mutex;
    std::vector<double> shares;
    settings.progress = [&](double done) {
      const std::lock_guard lock(mutex);
      shares.push_back(done);
    };
    Result<Reduction> watched = reduce(clip, settings);
    ASSERT_TRUE(watched.ok()) << watched.error().message;
    EXPECT_EQ(keys_json::format(watched->keyed), keys_json::format(plain->keyed));
    ASSERT_FALSE(shares.empty());
    std::sort(shares.begin(), shares.end());
    EXPECT_GT(shares.front(), 0.0);
    EXPECT_EQ(shares.back(), 1.0);
    if (method == Method::paper) {
      EXPECT_EQ(shares.size(), static_cast<std::size_t>(clip.channel_count()));
      EXPECT_EQ(shares.front(), 1.0 / clip.channel_count());
    } else {
      EXPECT_EQ(shares, (std::vector<double>{0.1, 0.5, 0.6, 0.9, 1.0}));
    }
  }
}

// reduce() is a front: the keys are the methods' own, on the unwrapped clip.
TEST(Reduce, GivesTheMethodsOwnKeys) {
  const Clip clip = walk(1.0);
  Clip unwrapped = clip;
  unwrap_rotations(unwrapped);
  ReduceSettings settings;
  settings.threads = 1;
  Result<ToleranceFit> direct = reduce_to_tolerance(unwrapped, settings);
  Result<Reduction> front = reduce(clip, settings);
  ASSERT_TRUE(direct.ok() && front.ok());
  // The front also records the clip's length unit, which the key file holds.
  direct->keyed.length_unit = front->keyed.length_unit;
  EXPECT_EQ(keys_json::format(direct->keyed), keys_json::format(front->keyed));

  settings.method = Method::paper;
  PaperOptions paper;
  paper.threads = 1;
  PaperClipFit expected = reduce_paper(unwrapped, paper);
  Result<Reduction> paper_front = reduce(clip, settings);
  ASSERT_TRUE(paper_front.ok());
  expected.keyed.length_unit = paper_front->keyed.length_unit;
  EXPECT_EQ(keys_json::format(expected.keyed), keys_json::format(paper_front->keyed));
}

// A rotation stored wrapped (170, -170, ...) is fitted as the continuous turn it is.
TEST(Reduce, UnwrapsRotationsOnceForBothMethods) {
  std::vector<double> wrapped;
  for (int f = 0; f < 60; ++f) wrapped.push_back(angle_difference(150.0 + f, 0.0));
  const Clip clip = testing::one_joint_clip(
      {ChannelType::z_rotation, ChannelType::x_rotation, ChannelType::y_rotation},
      {wrapped, std::vector<double>(60, 0.0), std::vector<double>(60, 0.0)});
  for (Method method : {Method::tolerance, Method::paper}) {
    ReduceSettings settings;
    settings.method = method;
    Result<Reduction> done = reduce(clip, settings);
    ASSERT_TRUE(done.ok());
    EXPECT_DOUBLE_EQ(done->target.channel(0)[59], 209.0);  // unwrapped past 180
    EXPECT_LT(done->rotation.max, 0.1) << method_name(method);
  }
}

TEST(Reduce, RefusesBadSettingsNamingTheField) {
  const Clip clip = walk(0.5);
  auto refusal = [&](const ReduceSettings& settings) {
    Result<Reduction> done = reduce(clip, settings);
    return done.ok() ? std::string("accepted") : done.error().message;
  };
  ReduceSettings s;
  s.bounds.rotation = -1;
  EXPECT_EQ(refusal(s), "bounds.rotation must be a positive number of degrees, got -1");
  s = {};
  s.bounds.translation = std::nan("");
  EXPECT_EQ(refusal(s), "bounds.translation must be a positive number of length units, got nan");
  s = {};
  s.bounds.joint = 0;
  EXPECT_EQ(refusal(s), "bounds.joint must be a positive number of length units, got 0");
  s = {};
  s.prefilter.lowpass_order = 9;
  EXPECT_EQ(refusal(s), "prefilter.lowpass_order must be 1 to 8, got 9");
  s = {};
  s.prefilter.lowpass_hz = -3;
  EXPECT_EQ(refusal(s), "prefilter.lowpass_hz must be a positive number of Hz, got -3");
  s = {};
  s.automatic.rotation_floor = 0;
  EXPECT_EQ(refusal(s), "automatic.rotation_floor must be a positive number of degrees, got 0");
  s = {};
  s.automatic.jitter_factor = -2;
  EXPECT_EQ(refusal(s), "automatic.jitter_factor must be a positive number of deviations, got -2");
  s = {};
  s.paper.accuracy = 0;
  EXPECT_EQ(refusal(s), "paper.accuracy must be 1e-9 to 1e6 frames, got 0");
  s = {};
  s.paper.refine_below = 2;
  EXPECT_EQ(refusal(s), "paper.refine_below must be 0 to 1, got 2");
  s = {};
  s.threads = -1;
  EXPECT_EQ(refusal(s), "threads must be 0 to 1024, got -1");
  EXPECT_EQ(refusal(ReduceSettings{}), "accepted");
}

TEST(Reduce, RefusesAnInvalidClip) {
  Clip clip = walk(0.5);
  clip.samples[3] = std::nan("");
  Result<Reduction> done = reduce(clip, {});
  ASSERT_FALSE(done.ok());
  EXPECT_NE(done.error().message.find("not finite"), std::string::npos) << done.error().message;
}

TEST(Reduce, NamesOfMethodsKeyModesAndCurvesRoundTrip) {
  for (Method m : {Method::tolerance, Method::paper}) EXPECT_EQ(method_named(method_name(m)), m);
  for (KeySharing k : {KeySharing::channel, KeySharing::joint, KeySharing::pose}) {
    EXPECT_EQ(key_sharing_named(key_sharing_name(k)), k);
  }
  for (CurveModel c : {CurveModel::weighted, CurveModel::hermite}) {
    EXPECT_EQ(curve_model_named(curve_model_name(c)), c);
  }
  EXPECT_EQ(method_name(Method::tolerance), "default");
  EXPECT_EQ(method_named("tolerance"), std::nullopt);
}

// The summary is the struct, field for field, in the documented shape.
TEST(SummaryJson, HoldsTheReductionsFigures) {
  ReduceSettings settings;
  settings.bounds.rotation = 0.5;
  settings.prefilter.despike = true;
  Result<Reduction> done = reduce(walk(1.0), settings);
  ASSERT_TRUE(done.ok());
  const nlohmann::json s = nlohmann::json::parse(summary_json::format(*done, "in/walk.bvh"));
  EXPECT_EQ(s.at("format"), "keyfit.summary");
  EXPECT_EQ(s.at("version"), 1);
  EXPECT_EQ(s.at("input"), "in/walk.bvh");
  EXPECT_EQ(s.at("method"), "default");
  EXPECT_EQ(s.at("settings").at("rotation_tolerance"), 0.5);
  EXPECT_TRUE(s.at("settings").at("translation_tolerance").is_null());
  EXPECT_EQ(s.at("settings").at("keys"), "channel");
  EXPECT_EQ(s.at("settings").at("despike"), true);
  EXPECT_EQ(s.at("frames"), done->target.frame_count);
  EXPECT_EQ(s.at("frame_time"), done->target.frame_time);
  ASSERT_EQ(s.at("channels").size(), done->channels.size());
  for (std::size_t c = 0; c < done->channels.size(); ++c) {
    const nlohmann::json& channel = s.at("channels")[c];
    const ChannelFigures& figures = done->channels[c];
    EXPECT_EQ(channel.at("joint"), done->target.skeleton.joints[figures.joint].name);
    EXPECT_EQ(channel.at("channel"), channel_name(figures.type));
    EXPECT_EQ(channel.at("kind"), kind_name(figures.kind));
    EXPECT_EQ(channel.at("jitter"), figures.jitter);
    EXPECT_EQ(channel.at("tolerance"), figures.tolerance);
    EXPECT_EQ(channel.at("keys"), figures.keys);
    EXPECT_EQ(channel.at("rms"), figures.rms);
    EXPECT_EQ(channel.at("max"), figures.max);
    EXPECT_EQ(channel.at("max_frame"), figures.max_frame);
    EXPECT_EQ(channel.at("despiked"), figures.despiked);
  }
  const nlohmann::json& totals = s.at("totals");
  EXPECT_EQ(totals.at("keys"), done->total.keys);
  EXPECT_EQ(totals.at("samples"), done->total.samples);
  EXPECT_EQ(totals.at("rotation").at("rms"), done->rotation.rms);
  EXPECT_EQ(totals.at("rotation").at("max"), done->rotation.max);
  EXPECT_EQ(totals.at("translation").at("max"), done->translation.max);
  ASSERT_EQ(s.at("joints").size(), done->joints.size());
  EXPECT_EQ(s.at("joints")[0].at("joint"), "Hips");
  EXPECT_EQ(s.at("method_figures").at("max_joint_error"), done->max_joint_error);
  EXPECT_EQ(s.at("seconds"), done->seconds);
}

TEST(SummaryJson, PaperRunsCarryTheirOwnFigures) {
  ReduceSettings settings;
  settings.method = Method::paper;
  Result<Reduction> done = reduce(walk(0.5), settings);
  ASSERT_TRUE(done.ok());
  const nlohmann::json s = nlohmann::json::parse(summary_json::format(*done, "walk.bvh"));
  EXPECT_EQ(s.at("method"), "paper");
  EXPECT_TRUE(s.at("settings").at("paper").at("smoothing_frames").is_null());
  EXPECT_EQ(s.at("settings").at("paper").at("accuracy"), settings.paper.accuracy);
  EXPECT_TRUE(s.at("channels")[0].at("tolerance").is_null());
  EXPECT_EQ(s.at("channels")[0].at("initial_keys"), done->channels[0].initial_keys);
  EXPECT_EQ(s.at("method_figures").at("initial_keys"), done->initial_keys);
  EXPECT_EQ(s.at("method_figures").at("iterations_max"), done->max_iterations);
}

}  // namespace
}  // namespace keyfit
