#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "keyfit/fit/filters.h"
#include "keyfit/io/bvh.h"
#include "keyfit/io/keys_json.h"
#include "keyfit/kinematics.h"
#include "keyfit/noise.h"
#include "keyfit/reduce.h"
#include "keyfit/rotation.h"
#include "test_support.h"

namespace keyfit {
namespace {

// An evaluator written apart from the library's: bisection on the frame part of each
// segment's Bezier form, then the value part at that parameter.
double independent_value(const std::vector<Key>& keys, double frame) {
  if (frame <= keys.front().frame) return keys.front().value;
  if (frame >= keys.back().frame) return keys.back().value;
  std::size_t k = 0;
  while (keys[k + 1].frame < frame) ++k;
  const Key& a = keys[k];
  const Key& b = keys[k + 1];
  const double x[4] = {a.frame, a.frame + a.out.frame / 3, b.frame - b.in.frame / 3, b.frame};
  const double y[4] = {a.value, a.value + a.out.value / 3, b.value - b.in.value / 3, b.value};
  auto bezier = [](const double* p, double u) {
    const double v = 1 - u;
    return v * v * v * p[0] + 3 * v * v * u * p[1] + 3 * v * u * u * p[2] + u * u * u * p[3];
  };
  double lo = 0;
  double hi = 1;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (bezier(x, mid) < frame ? lo : hi) = mid;
  }
  return bezier(y, 0.5 * (lo + hi));
}

// One joint whose three rotation channels all carry `values`.
Clip one_channel_clip(const std::vector<double>& values, double fps = 120) {
  return testing::one_joint_clip(
      {ChannelType::z_rotation, ChannelType::x_rotation, ChannelType::y_rotation},
      {values, values, values}, 1 / fps);
}

// Every channel of `fit` within its tolerance at every frame of `input`, checked on the key
// file as written, read back and evaluated independently; rotations modulo 360.
void expect_within_tolerance(const Clip& input, const Reduction& fit, const std::string& what) {
  ASSERT_TRUE(validate_keyed_clip(fit.keyed).ok()) << what;
  Result<KeyedClip> keys = keys_json::parse(keys_json::format(fit.keyed), what, input.skeleton);
  ASSERT_TRUE(keys.ok()) << keys.error().message;
  for (int c = 0; c < input.channel_count(); ++c) {
    const double tolerance = fit.channels[c].tolerance;
    const bool rotation = input.channel_kind(c) == ChannelKind::rotation;
    for (int f = 0; f < input.frame_count; ++f) {
      const double curve = independent_value(keys->channels[c].keys, f);
      const double target = fit.target.channel(c)[f];
      ASSERT_LE(std::abs(curve - target), tolerance * (1 + 1e-9) + 1e-9)
          << what << " " << input.channel_label(c) << " frame " << f;
      if (rotation && !input.samples.empty()) {  // the same, against the file's own angles
        ASSERT_LE(std::abs(angle_difference(curve, input.channel(c)[f])),
                  tolerance * (1 + 1e-9) + 1e-9);
      }
    }
  }
}

// reduce() with `options` in every key mode on every shared BVH file, the bound
// checked by expect_within_tolerance.
void expect_bound_on_every_file_and_key_mode(const ReduceSettings& options) {
  for (const auto& path : testing::mocap_files("bvh", ".bvh")) {
    Result<Clip> clip = bvh::read_file(path);
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    for (KeySharing keys : {KeySharing::channel, KeySharing::joint, KeySharing::pose}) {
      ReduceSettings with_keys = options;
      with_keys.keys = keys;
      Result<Reduction> fit = reduce(*clip, with_keys);
      ASSERT_TRUE(fit.ok()) << fit.error().message;
      expect_within_tolerance(
          *clip, *fit,
          path.filename().string() + " keys " + std::to_string(static_cast<int>(keys)));
    }
  }
}

TEST(ToleranceFit, BoundHoldsOnEveryFileAndKeyMode) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  ReduceSettings options;
  options.bounds.rotation = 0.5;
  options.bounds.translation = 0.5;
  expect_bound_on_every_file_and_key_mode(options);
}

// The automatic tolerance (the program's default) in every key mode on every shared file.
TEST(ToleranceFit, AutomaticToleranceHoldsTheBoundOnEveryFileAndKeyMode) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  expect_bound_on_every_file_and_key_mode({});
}

TEST(ToleranceFit, AutomaticToleranceAndHermiteCurvesHoldTheBound) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  for (const auto& path : testing::mocap_files("bvh", ".bvh")) {
    Result<Clip> clip = bvh::read_file(path);
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    ReduceSettings options;
    options.curve = CurveModel::hermite;
    Result<Reduction> fit = reduce(*clip, options);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    expect_within_tolerance(*clip, *fit, path.filename().string());
    // Hermite curves keep every time handle at a third of its interval.
    for (const KeyedChannel& channel : fit->keyed.channels) {
      for (std::size_t k = 0; k + 1 < channel.keys.size(); ++k) {
        const double interval = channel.keys[k + 1].frame - channel.keys[k].frame;
        ASSERT_DOUBLE_EQ(channel.keys[k].out.frame, interval);
        ASSERT_DOUBLE_EQ(channel.keys[k + 1].in.frame, interval);
      }
    }
  }
}

// With shared key times the automatic tolerance fits the keys to the smoothed estimate but
// measures the bound against the data (ChannelTarget::bound_data): it must still hold, on a
// noisy capture and on a clean one.
TEST(ToleranceFit, AutomaticToleranceHoldsTheBoundWithSharedKeys) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  for (const char* name : {"cmu_131_01.bvh", "cmu_01_01.bvh"}) {
    Result<Clip> clip = bvh::read_file(testing::mocap_dir("bvh") / name);
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    if (std::string(name) == "cmu_131_01.bvh") add_jitter(*clip, 0.5, 0.3, 7);
    for (KeySharing keys : {KeySharing::joint, KeySharing::pose}) {
      ReduceSettings options;
      options.keys = keys;
      Result<Reduction> fit = reduce(*clip, options);
      ASSERT_TRUE(fit.ok()) << fit.error().message;
      expect_within_tolerance(
          *clip, *fit, std::string(name) + " keys " + std::to_string(static_cast<int>(keys)));
    }
  }
}

TEST(ToleranceFit, JointToleranceBoundsWorldPositions) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  for (const char* name : {"cmu_131_01.bvh", "bandai1_walk_normal_001.bvh"}) {
    Result<Clip> clip = bvh::read_file(testing::mocap_dir("bvh") / name);
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    ReduceSettings options;
    options.bounds.joint = 0.5;
    Result<Reduction> fit = reduce(*clip, options);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    const Clip fitted = sample_keyed_clip(fit->keyed);
    std::vector<double> a;
    std::vector<double> b;
    std::vector<Eigen::Vector3d> pa;
    std::vector<Eigen::Vector3d> pb;
    double worst = 0;
    for (int f = 0; f < clip->frame_count; ++f) {
      gather_frame(*clip, f, a);
      gather_frame(fitted, f, b);
      joint_positions(clip->skeleton, a, pa);
      joint_positions(clip->skeleton, b, pb);
      for (std::size_t j = 0; j < pa.size(); ++j) worst = std::max(worst, (pa[j] - pb[j]).norm());
    }
    EXPECT_LE(worst, 0.5) << name;
    EXPECT_NEAR(worst, fit->max_joint_error, 1e-9) << name;
  }
}

TEST(ToleranceFit, ExactHermiteDataIsRecoveredWithItsKeys) {
  // Keys every 30 frames, handles at a third: the data is exactly such a curve.
  std::vector<Key> truth;
  const double values[] = {0, 12, -3, 7, 1};
  const double slopes[] = {0.2, 0, -0.4, 0.3, 0};
  for (int k = 0; k < 5; ++k) {
    truth.push_back({30.0 * k, values[k], {30, 30 * slopes[k]}, {30, 30 * slopes[k]}});
  }
  std::vector<double> data(121);
  sample(truth, data);
  ReduceSettings options;
  options.bounds.rotation = 1e-6;
  options.curve = CurveModel::hermite;
  Result<Reduction> fit = reduce(one_channel_clip(data), options);
  ASSERT_TRUE(fit.ok());
  const auto& keys = fit->keyed.channels[0].keys;
  ASSERT_EQ(keys.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(keys[k].frame, 30.0 * k);
    EXPECT_NEAR(keys[k].value, values[k], 1e-6);
    EXPECT_NEAR(keys[k].out.value / keys[k].out.frame, slopes[k], 1e-6);
  }
}

TEST(ToleranceFit, JitterIsAveragedNotFollowed) {
  GaussianNoise gaussian(4);
  auto noise = [&gaussian] { return 0.3 * gaussian(); };
  std::vector<double> clean(1200);
  std::vector<double> noisy(1200);
  for (int f = 0; f < 1200; ++f) {
    clean[f] = 30 * std::sin(f * 2 * M_PI / 300) + 10 * std::sin(f * 2 * M_PI / 97);
    noisy[f] = clean[f] + noise();
  }
  Result<Reduction> fit = reduce(one_channel_clip(noisy), {});
  ASSERT_TRUE(fit.ok());
  const auto& keys = fit->keyed.channels[0].keys;
  EXPECT_LT(keys.size(), 1200u / 10);  // fewer than 10% of the frames
  EXPECT_NEAR(fit->channels[0].jitter, 0.3, 0.05);
  double sum = 0;
  for (int f = 0; f < 1200; ++f) {
    const double d = evaluate(keys, f) - clean[f];
    sum += d * d;
  }
  EXPECT_LT(std::sqrt(sum / 1200), 0.2);  // closer to the clean signal than the noise is
}

// The filtering benchmark's target (bench/filtering.cpp) on one real capture: with known
// noise added, the automatic tolerance's curves come closer to the clean clip than the best
// zero-phase Butterworth filter (4-12 Hz), with at most 10% of the samples as keys. Rotation
// channels whose clean data step by more than 30 degrees (Euler flips, which a filter smears)
// are left out, as in the benchmark's no-flip columns.
TEST(ToleranceFit, AutomaticToleranceFiltersBetterThanTheBestButterworth) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  Result<Clip> read = bvh::read_file(testing::mocap_dir("bvh") / "cmu_131_01.bvh");
  ASSERT_TRUE(read.ok()) << read.error().message;
  Clip clean = *read;
  unwrap_rotations(clean);
  Clip noisy = *read;
  add_jitter(noisy, 0.5, 0.3, 20261214);
  Result<Reduction> fit = reduce(noisy, {});
  ASSERT_TRUE(fit.ok());
  EXPECT_LE(fit->keyed.key_count(), 0.10 * clean.channel_count() * clean.frame_count);

  // Squared error per kind (0 rotation, 1 translation) of `estimate` against the clean clip.
  auto rms = [&](auto&& channel_of) {
    std::array<double, 2> sum{};
    std::array<int, 2> count{};
    for (int c = 0; c < clean.channel_count(); ++c) {
      const auto truth = clean.channel(c);
      const int kind = clean.channel_kind(c) == ChannelKind::translation;
      bool flips = false;
      for (std::size_t f = 1; f < truth.size(); ++f)
        flips |= std::abs(truth[f] - truth[f - 1]) > 30;
      if (flips) continue;
      const std::vector<double> estimate = channel_of(c);
      for (std::size_t f = 0; f < truth.size(); ++f) {
        sum[kind] += (estimate[f] - truth[f]) * (estimate[f] - truth[f]);
        ++count[kind];
      }
    }
    return std::array<double, 2>{std::sqrt(sum[0] / count[0]), std::sqrt(sum[1] / count[1])};
  };
  const Clip curves = sample_keyed_clip(fit->keyed);
  const auto keyfit = rms([&](int c) {
    const auto v = curves.channel(c);
    return std::vector<double>(v.begin(), v.end());
  });
  Clip unwrapped = noisy;
  unwrap_rotations(unwrapped);
  for (double hz : {4.0, 6.0, 8.0, 10.0, 12.0}) {
    const auto filter = rms([&](int c) {
      return *butterworth_lowpass(unwrapped.channel(c), hz, 1 / clean.frame_time, 4);
    });
    EXPECT_LT(keyfit[0], filter[0]) << hz << " Hz, rotations";
    EXPECT_LT(keyfit[1], filter[1]) << hz << " Hz, translations";
  }
}

TEST(ToleranceFit, StillSpansStayExactlyStillWithoutOvershoot) {
  GaussianNoise gaussian(6);
  auto noise = [&gaussian] { return 0.05 * gaussian(); };
  std::vector<double> data(400);
  for (int f = 0; f < 400; ++f) {
    double v = 20;
    if (f >= 100 && f < 200) v = 20 + 40 * (1 - std::cos((f - 100) * M_PI / 100)) / 2;
    if (f >= 200 && f < 300) v = 60;
    if (f >= 300) v = 60 - 0.3 * (f - 300);
    data[f] = v + noise();
  }
  ReduceSettings options;
  options.bounds.rotation = 0.3;
  Result<Reduction> fit = reduce(one_channel_clip(data), options);
  ASSERT_TRUE(fit.ok());
  const auto& keys = fit->keyed.channels[0].keys;
  // The holds (frames 0 to 100 and 200 to 300, give or take the smooth blends into them) are
  // each one flat value, between frames too.
  const double held = evaluate(keys, 250);
  for (double t = 215; t <= 295; t += 0.25) ASSERT_EQ(evaluate(keys, t), held) << t;
  for (double t = 0; t <= 85; t += 0.25) ASSERT_EQ(evaluate(keys, t), evaluate(keys, 50)) << t;
  // No overshoot into or out of the holds: never above the high hold or below the low one.
  for (double t = 0; t <= 399; t += 0.1) {
    ASSERT_LE(evaluate(keys, t), held + 1e-9) << t;
    ASSERT_GE(evaluate(keys, t), evaluate(keys, 50) - 1e-9) << t;
  }
}

// Motions that arrive at speed and stop: the least-squares curve would swing past the hold's
// value to meet the data before it; the key before a hold is limited so that the curve rises
// into the hold monotonically. Random ease-in powers, speeds and noise, fixed seed.
TEST(ToleranceFit, NoOvershootIntoAHold) {
  std::mt19937_64 random(1);
  std::uniform_real_distribution<double> uniform(0, 1);
  GaussianNoise gaussian(1);
  int holds = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const double speed = 0.2 + 2 * uniform(random);
    const double power = 1 + 6 * uniform(random);
    const double noise = 0.1 * uniform(random);
    const int stop = 100 + static_cast<int>(50 * uniform(random));
    std::vector<double> data(300);
    for (int f = 0; f < 300; ++f) {
      const double approach =
          f < stop ? speed * stop * std::pow((stop - f) / double(stop), power) : 0;
      data[f] = 50 - approach + noise * gaussian();
    }
    ReduceSettings options;
    if (trial % 2) options.bounds.rotation = 0.5;
    Result<Reduction> fit = reduce(one_channel_clip(data), options);
    ASSERT_TRUE(fit.ok());
    const auto& keys = fit->keyed.channels[0].keys;
    // The first hold: two keys of one value with flat tangents.
    for (std::size_t k = 1; k + 1 < keys.size(); ++k) {
      if (keys[k].value != keys[k + 1].value || keys[k].out.value != 0) continue;
      const double held = keys[k].value;
      // The side the curve comes from; it must not pass the hold's value to the other side
      // unless the data do by more than the tolerance.
      const double side = keys[k - 1].value < held ? 1.0 : -1.0;
      double data_past = -1e300;
      for (int f = static_cast<int>(keys[k - 1].frame); f <= keys[k].frame; ++f)
        data_past = std::max(data_past, side * (data[f] - held));
      if (data_past > fit->channels[0].tolerance) break;
      for (double t = keys[k - 1].frame; t <= keys[k].frame; t += 0.05)
        ASSERT_LE(side * (evaluate(keys, t) - held), 1e-9) << "trial " << trial << " at " << t;
      ++holds;
      break;
    }
  }
  EXPECT_GT(holds, 80);
}

// A real corner (a V, as where a limb hits and rebounds) gets one key with separate in and
// out tangents, for the channel that has it only; smooth channels sharing the key keep in and
// out on one line.
TEST(ToleranceFit, CornersGetBrokenTangentsOnlyWhereTheDataHaveThem) {
  GaussianNoise gaussian(11);
  auto noise = [&gaussian] { return 0.05 * gaussian(); };
  std::vector<double> v_shape(241), smooth(241), other(241);
  for (int f = 0; f <= 240; ++f) {
    v_shape[f] = 30 - 0.4 * std::abs(f - 120) + noise();
    smooth[f] = 10 * std::sin(f / 40.0) + noise();
    other[f] = 0.001 * (f - 100) * (f - 100) + noise();
  }
  for (KeySharing sharing : {KeySharing::channel, KeySharing::joint}) {
    ReduceSettings options;
    options.bounds.rotation = 0.3;
    options.keys = sharing;
    const Clip clip = testing::one_joint_clip(
        {ChannelType::z_rotation, ChannelType::x_rotation, ChannelType::y_rotation},
        {v_shape, smooth, other});
    Result<Reduction> fit = reduce(clip, options);
    ASSERT_TRUE(fit.ok());
    expect_within_tolerance(clip, *fit, "corner");
    const auto& corner_keys = fit->keyed.channels[0].keys;
    // Two straight lines: the ends and the apex, give or take a frame of noise.
    EXPECT_LE(corner_keys.size(), sharing == KeySharing::channel ? 3u : 12u);
    int broken = 0;
    for (const Key& key : corner_keys) {
      const double in = key.in.value / key.in.frame;
      const double out = key.out.value / key.out.frame;
      if (std::abs(in - out) < 1e-9) continue;
      ++broken;
      EXPECT_NEAR(key.frame, 120, 1);
      // With joint keys the corner's neighbours are closer and its in slope noisier: over
      // seeds 1 to 12 of this noise, 0.38 to 0.46 (channel keys: within 0.003 of 0.4).
      const double spread = sharing == KeySharing::channel ? 0.02 : 0.08;
      EXPECT_NEAR(in, 0.4, spread);
      EXPECT_NEAR(out, -0.4, spread);
    }
    EXPECT_EQ(broken, 1);
    for (int c : {1, 2}) {
      for (const Key& key : fit->keyed.channels[c].keys) {
        EXPECT_NEAR(key.in.value / key.in.frame, key.out.value / key.out.frame, 1e-12)
            << "channel " << c << " frame " << key.frame;
      }
    }
  }
}

// With the automatic tolerance, a performer standing still under 0.5 degree jitter: the still
// spans become exact holds over almost all of their frames (a few frames at their ends may
// blend into the motion), while the motion between them is followed.
TEST(ToleranceFit, StillSpansUnderJitterBecomeHoldsWithTheAutomaticTolerance) {
  std::vector<double> clean(600);
  for (int f = 0; f < 600; ++f) {
    clean[f] = f < 200 ? 10 : f < 300 ? 10 + 20 * (1 - std::cos((f - 200) * M_PI / 100)) / 2 : 30;
  }
  GaussianNoise gaussian(3);
  auto noise = [&gaussian] { return 0.5 * gaussian(); };
  double flat = 0;
  int still = 0;
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> data = clean;
    for (double& v : data) v += noise();
    Result<Reduction> fit = reduce(one_channel_clip(data), ReduceSettings{});
    ASSERT_TRUE(fit.ok());
    const auto& keys = fit->keyed.channels[0].keys;
    for (int f = 1; f < 600; ++f) {
      ASSERT_NEAR(evaluate(keys, f), clean[f], 1.5) << "trial " << trial << " frame " << f;
      if (f > 190 && f < 310) continue;
      ++still;
      if (evaluate(keys, f) == evaluate(keys, f - 1)) ++flat;
    }
  }
  // Over seeds 1 to 8 of this noise, 0.77 to 0.94 of the still frames are flat.
  EXPECT_GT(flat / still, 0.75);
}

TEST(ToleranceFit, PeaksKeepTheirHeight) {
  std::vector<double> data(300);
  for (int f = 0; f < 300; ++f) data[f] = 50 * std::exp(-0.5 * std::pow((f - 150) / 6.0, 2));
  ReduceSettings options;
  options.bounds.rotation = 0.5;
  Result<Reduction> fit = reduce(one_channel_clip(data), options);
  ASSERT_TRUE(fit.ok());
  double peak = 0;
  for (double t = 140; t <= 160; t += 0.05)
    peak = std::max(peak, evaluate(fit->keyed.channels[0].keys, t));
  EXPECT_NEAR(peak, 50, 0.5);
}

TEST(ToleranceFit, SameBytesWhateverTheThreadCount) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  Result<Clip> clip = bvh::read_file(testing::mocap_dir("bvh") / "bandai1_kick_normal_001.bvh");
  ASSERT_TRUE(clip.ok());
  for (KeySharing keys : {KeySharing::channel, KeySharing::joint}) {
    ReduceSettings one;
    one.keys = keys;
    one.threads = 1;
    ReduceSettings two = one;
    two.threads = 2;
    Result<Reduction> a = reduce(*clip, one);
    Result<Reduction> b = reduce(*clip, two);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(keys_json::format(a->keyed), keys_json::format(b->keyed));
  }
}

TEST(ToleranceFit, OptionNamesMapToTheirSettings) {
  EXPECT_EQ(key_sharing_named("channel"), KeySharing::channel);
  EXPECT_EQ(key_sharing_named("joint"), KeySharing::joint);
  EXPECT_EQ(key_sharing_named("pose"), KeySharing::pose);
  EXPECT_EQ(key_sharing_named("Pose"), std::nullopt);
  EXPECT_EQ(curve_model_named("weighted"), CurveModel::weighted);
  EXPECT_EQ(curve_model_named("hermite"), CurveModel::hermite);
  EXPECT_EQ(curve_model_named(""), std::nullopt);
}

TEST(ToleranceFit, RejectsImpossibleSettings) {
  const Clip clip = one_channel_clip(std::vector<double>(10, 1.0));
  ReduceSettings options;
  options.bounds.rotation = -1;
  Result<Reduction> fit = reduce(clip, options);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.error().message, "bounds.rotation must be a positive number of degrees, got -1");
  options = {};
  options.prefilter.lowpass_hz = 100;  // above Nyquist at 120 fps
  EXPECT_FALSE(reduce(clip, options).ok());
}

TEST(ToleranceFit, ShortAndConstantClips) {
  for (int frames : {1, 2, 3, 5}) {
    std::vector<double> data(frames);
    for (int f = 0; f < frames; ++f) data[f] = f * f;
    ReduceSettings options;
    options.bounds.rotation = 1e-9;
    Result<Reduction> fit = reduce(one_channel_clip(data), options);
    ASSERT_TRUE(fit.ok());
    expect_within_tolerance(one_channel_clip(data), *fit, "short");
  }
  Result<Reduction> flat = reduce(one_channel_clip(std::vector<double>(500, 3.0)), {});
  ASSERT_TRUE(flat.ok());
  EXPECT_EQ(flat->keyed.channels[0].keys.size(), 2u);
}

}  // namespace
}  // namespace keyfit
