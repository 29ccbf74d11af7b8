// The default method's preparation of the data (ReduceSettings::lowpass_hz, lowpass_order,
// despike): what the curves are fitted to (Reduction::target), that the keys stay within
// the tolerance of it, and the errors for impossible settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "keyfit/fit/filters.h"
#include "keyfit/keyed_clip.h"
#include "keyfit/noise.h"
#include "keyfit/reduce.h"
#include "keyfit/rotation.h"
#include "test_support.h"

namespace keyfit {
namespace {

using enum ChannelType;
constexpr double kPi = std::numbers::pi;
constexpr double kFps = 120;

// An angle stored as a file stores it, in [-180, 180).
double wrapped(double degrees) {
  return degrees - 360 * std::floor((degrees + 180) / 360);
}

// Two seconds at 120 fps of one joint with all six channels: slow motion with a 10 Hz or
// 15 Hz wiggle and a little noise on top; Zrotation climbs through 180 and Yrotation swings
// through -180, so both are stored with 360 degree jumps.
Clip wiggly_clip() {
  GaussianNoise gaussian(11);
  auto noise = [&gaussian] { return 0.05 * gaussian(); };
  const int frames = 240;
  std::vector<std::vector<double>> values(6, std::vector<double>(frames));
  for (int f = 0; f < frames; ++f) {
    const double t = f / kFps;
    values[0][f] = 20 * std::sin(2 * kPi * 0.5 * t) + 2 * std::sin(2 * kPi * 10 * t);
    values[1][f] = 90 + 3 * t + std::sin(2 * kPi * 15 * t);
    values[2][f] = 4 * std::cos(2 * kPi * 0.8 * t);
    values[3][f] = wrapped(150 + 60 * t + 3 * std::sin(2 * kPi * 10 * t));
    values[4][f] = 30 * std::sin(2 * kPi * 0.7 * t) + std::sin(2 * kPi * 12 * t);
    values[5][f] = wrapped(-175 + 10 * std::sin(2 * kPi * t));
    for (auto& channel : values) channel[f] += noise();
  }
  return testing::one_joint_clip(
      {x_position, y_position, z_position, z_rotation, x_rotation, y_rotation}, values, 1 / kFps);
}

double largest_step(std::span<const double> values) {
  double largest = 0;
  for (std::size_t i = 1; i < values.size(); ++i) {
    largest = std::max(largest, std::abs(values[i] - values[i - 1]));
  }
  return largest;
}

// The keys as written, sampled at every frame with keyfit's evaluator, are within each
// channel's reported tolerance of the target, and the reported maximum error is the one
// measured here.
void expect_keys_within_tolerance_of_target(const Reduction& fit) {
  ASSERT_TRUE(validate_keyed_clip(fit.keyed).ok());
  const Clip curves = sample_keyed_clip(fit.keyed);
  ASSERT_EQ(curves.channel_count(), fit.target.channel_count());
  ASSERT_EQ(curves.frame_count, fit.target.frame_count);
  for (int c = 0; c < fit.target.channel_count(); ++c) {
    const double tolerance = fit.channels[c].tolerance;
    EXPECT_GT(tolerance, 0) << c;
    double worst = 0;
    for (int f = 0; f < fit.target.frame_count; ++f) {
      const double error = std::abs(curves.channel(c)[f] - fit.target.channel(c)[f]);
      ASSERT_LE(error, tolerance * (1 + 1e-9)) << fit.target.channel_label(c) << " frame " << f;
      worst = std::max(worst, error);
    }
    EXPECT_NEAR(fit.channels[c].max, worst, 1e-12) << fit.target.channel_label(c);
  }
}

TEST(Prefilter, LowpassTargetIsTheButterworthOfTheUnwrappedChannels) {
  const Clip clip = wiggly_clip();
  Clip unwrapped = clip;
  unwrap_rotations(unwrapped);
  // The clip does need unwrapping: filtering the stored angles would smear their jumps.
  EXPECT_GT(largest_step(clip.channel(3)), 300);
  EXPECT_GT(largest_step(clip.channel(5)), 300);

  ReduceSettings automatic;
  automatic.prefilter.lowpass_hz = 6;
  ReduceSettings explicit_tolerance = automatic;
  explicit_tolerance.bounds.rotation = 0.2;
  explicit_tolerance.bounds.translation = 0.05;
  for (const ReduceSettings& options : {automatic, explicit_tolerance}) {
    SCOPED_TRACE(options.bounds.rotation ? "explicit tolerance" : "automatic tolerance");
    Result<Reduction> fit = reduce(clip, options);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    ASSERT_EQ(fit->target.channel_count(), 6);
    ASSERT_EQ(fit->target.frame_count, clip.frame_count);
    for (int c = 0; c < 6; ++c) {
      SCOPED_TRACE(clip.channel_label(c));
      Result<std::vector<double>> expected = butterworth_lowpass(unwrapped.channel(c), 6, kFps, 4);
      ASSERT_TRUE(expected.ok()) << expected.error().message;
      const auto target = fit->target.channel(c);
      double changed = 0;
      for (int f = 0; f < clip.frame_count; ++f) {
        ASSERT_NEAR(target[f], (*expected)[f], 1e-12) << "frame " << f;
        changed = std::max(changed, std::abs(target[f] - unwrapped.channel(c)[f]));
      }
      EXPECT_LT(largest_step(target), 5.0);  // continuous angles, no 360 degree jumps
      if (c == 0 || c == 1 || c == 3 || c == 4) {
        EXPECT_GT(changed, 0.5);  // the wiggle is gone
      }
      EXPECT_EQ(fit->channels[c].despiked, 0);
    }
    expect_keys_within_tolerance_of_target(*fit);
  }
}

TEST(Prefilter, LowpassOrderIsTheButterworthOrder) {
  // A 10 Hz tone of amplitude 5 (above the 6 Hz cutoff) and a 3 Hz one (below it), five
  // seconds, so that the interior is far from the edges' transients. Zero-phase filtering
  // scales a tone of frequency f by 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2 order)).
  const int frames = 600;
  std::vector<std::vector<double>> values(3, std::vector<double>(frames, 0.0));
  for (int f = 0; f < frames; ++f) {
    values[0][f] = 5 * std::sin(2 * kPi * 10 * f / kFps);
    values[1][f] = 5 * std::sin(2 * kPi * 3 * f / kFps);
  }
  const Clip clip = testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, values);
  auto gain = [](double hz, int order) {
    const double ratio = std::tan(kPi * hz / kFps) / std::tan(kPi * 6 / kFps);
    return 1 / (1 + std::pow(ratio, 2 * order));
  };
  std::vector<std::vector<double>> previous;
  for (int order : {1, 2, 4, 8}) {
    SCOPED_TRACE("order " + std::to_string(order));
    ReduceSettings options;
    options.prefilter.lowpass_hz = 6;
    options.prefilter.lowpass_order = order;
    options.bounds.rotation = 0.1;
    Result<Reduction> fit = reduce(clip, options);
    ASSERT_TRUE(fit.ok()) << fit.error().message;
    std::vector<std::vector<double>> targets;
    for (int c = 0; c < 3; ++c) {
      Result<std::vector<double>> expected = butterworth_lowpass(clip.channel(c), 6, kFps, order);
      ASSERT_TRUE(expected.ok()) << expected.error().message;
      const auto target = fit->target.channel(c);
      for (int f = 0; f < frames; ++f) ASSERT_NEAR(target[f], (*expected)[f], 1e-12) << f;
      targets.emplace_back(target.begin(), target.end());
    }
    // The tones' peaks in the middle second (both tones peak exactly on a frame).
    for (int c = 0; c < 2; ++c) {
      const double hz = c == 0 ? 10 : 3;
      const auto middle = fit->target.channel(c).subspan(240, 120);
      const double peak = *std::max_element(middle.begin(), middle.end());
      EXPECT_NEAR(peak, 5 * gain(hz, order), 0.002 + 0.01 * 5 * gain(hz, order)) << hz << " Hz";
    }
    if (!previous.empty()) {  // another order, another target
      double difference = 0;
      for (int f = 0; f < frames; ++f) {
        difference = std::max(difference, std::abs(targets[0][f] - previous[0][f]));
      }
      EXPECT_GT(difference, 0.05);
    }
    previous = targets;
    expect_keys_within_tolerance_of_target(*fit);
  }
}

// Three seconds at 120 fps of a smooth sine on Zrotation with capture-like noise (0.2 deg),
// 40 degrees added at three isolated frames: at a peak and on both slopes.
constexpr int kSpikeFrames[] = {60, 150, 250};

double smooth_angle(int frame) {
  return 30 * std::sin(2 * kPi * frame / 240.0);
}

Clip spiky_clip() {
  GaussianNoise gaussian(5);
  auto noise = [&gaussian] { return 0.2 * gaussian(); };
  const int frames = 360;
  std::vector<std::vector<double>> values(3, std::vector<double>(frames));
  for (int f = 0; f < frames; ++f) {
    values[0][f] = smooth_angle(f) + noise();
    values[1][f] = 10 * std::cos(2 * kPi * f / 300.0) + noise();
    values[2][f] = 5 + 0.02 * f + noise();
  }
  for (int f : kSpikeFrames) values[0][f] += 40;
  return testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, values);
}

TEST(Prefilter, DespikeReplacesIsolatedSpikesAndSavesKeys) {
  const Clip clip = spiky_clip();
  ReduceSettings plain;
  plain.bounds.rotation = 1.0;
  ReduceSettings despiking = plain;
  despiking.prefilter.despike = true;
  Result<Reduction> without = reduce(clip, plain);
  Result<Reduction> with = reduce(clip, despiking);
  ASSERT_TRUE(without.ok()) << without.error().message;
  ASSERT_TRUE(with.ok()) << with.error().message;

  // Without despiking the target is the input, and the curve must climb every spike.
  EXPECT_EQ(without->target.samples, clip.samples);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(without->channels[c].despiked, 0);
  expect_keys_within_tolerance_of_target(*without);

  // With it, exactly the three spikes are replaced, by values close to the smooth sine.
  EXPECT_EQ(with->channels[0].despiked, 3);
  EXPECT_EQ(with->channels[1].despiked, 0);
  EXPECT_EQ(with->channels[2].despiked, 0);
  const auto target = with->target.channel(0);
  for (int f = 0; f < clip.frame_count; ++f) {
    if (std::find(std::begin(kSpikeFrames), std::end(kSpikeFrames), f) != std::end(kSpikeFrames)) {
      EXPECT_NEAR(target[f], smooth_angle(f), 0.6) << "spike at frame " << f;
    } else {
      ASSERT_EQ(target[f], clip.channel(0)[f]) << "frame " << f;  // untouched, to the bit
    }
  }
  for (int c = 1; c < 3; ++c) {
    EXPECT_TRUE(std::ranges::equal(with->target.channel(c), clip.channel(c))) << c;
  }
  expect_keys_within_tolerance_of_target(*with);
  // The curve no longer follows the spikes, and needs fewer keys for it.
  const Clip curves = sample_keyed_clip(with->keyed);
  for (int f : kSpikeFrames) EXPECT_NEAR(curves.channel(0)[f], smooth_angle(f), 1.6) << f;
  const std::size_t keys_with = with->keyed.channels[0].keys.size();
  const std::size_t keys_without = without->keyed.channels[0].keys.size();
  EXPECT_LE(keys_with + 3, keys_without);  // at least a key per spike saved
}

TEST(Prefilter, DespikeComesBeforeTheLowpass) {
  // Filtered first, a spike would be smeared over its neighbours and no longer be one.
  const Clip clip = spiky_clip();
  ReduceSettings options;
  options.bounds.rotation = 0.5;
  options.prefilter.despike = true;
  options.prefilter.lowpass_hz = 8;
  Result<Reduction> fit = reduce(clip, options);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  EXPECT_EQ(fit->channels[0].despiked, 3);
  for (int c = 0; c < 3; ++c) {
    std::vector<double> despiked(clip.channel(c).begin(), clip.channel(c).end());
    despike(despiked);
    Result<std::vector<double>> expected = butterworth_lowpass(despiked, 8, kFps, 4);
    ASSERT_TRUE(expected.ok()) << expected.error().message;
    for (int f = 0; f < clip.frame_count; ++f) {
      ASSERT_NEAR(fit->target.channel(c)[f], (*expected)[f], 1e-12) << c << " frame " << f;
    }
  }
  // The spikes are gone from the target: it stays near the smooth sine everywhere.
  for (int f = 0; f < clip.frame_count; ++f) {
    ASSERT_NEAR(fit->target.channel(0)[f], smooth_angle(f), 0.5) << f;
  }
  expect_keys_within_tolerance_of_target(*fit);
}

TEST(Prefilter, RejectsImpossibleLowpassSettings) {
  const std::vector<double> ramp = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const Clip at120 =
      testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, {ramp, ramp, ramp}, 1.0 / 120);
  const Clip at30 =
      testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, {ramp, ramp, ramp}, 1.0 / 30);
  struct Case {
    const Clip* clip;
    std::optional<double> hz;
    int order;
    std::string message;
  };
  const std::string nyquist =
      "Butterworth cutoff must be above 0 Hz and below the Nyquist frequency ";
  const std::vector<Case> cases = {
      {&at120, 0.0, 4, "prefilter.lowpass_hz must be a positive number of Hz, got 0"},
      {&at120, -1.0, 4, "prefilter.lowpass_hz must be a positive number of Hz, got -1"},
      {&at120, std::numeric_limits<double>::quiet_NaN(), 4,
       "prefilter.lowpass_hz must be a positive number of Hz, got nan"},
      {&at120, std::numeric_limits<double>::infinity(), 4,
       "prefilter.lowpass_hz must be a positive number of Hz, got inf"},
      {&at120, 60.0, 4, nyquist + "60 Hz (half the sample rate 120 Hz), got 60 Hz"},
      {&at120, 100.0, 4, nyquist + "60 Hz (half the sample rate 120 Hz), got 100 Hz"},
      {&at30, 15.0, 4, nyquist + "15 Hz (half the sample rate 30 Hz), got 15 Hz"},
      {&at120, 6.0, 0, "prefilter.lowpass_order must be 1 to 8, got 0"},
      {&at120, 6.0, 9, "prefilter.lowpass_order must be 1 to 8, got 9"},
      // The order is checked even when no low-pass is asked for.
      {&at120, std::nullopt, 9, "prefilter.lowpass_order must be 1 to 8, got 9"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    ReduceSettings options;
    options.prefilter.lowpass_hz = c.hz;
    options.prefilter.lowpass_order = c.order;
    Result<Reduction> fit = reduce(*c.clip, options);
    ASSERT_FALSE(fit.ok());
    EXPECT_EQ(fit.error().message, c.message);
  }
  // Just inside the limits is accepted.
  for (const auto& [hz, order] : {std::pair{59.9, 1}, std::pair{0.5, 8}}) {
    ReduceSettings options;
    options.prefilter.lowpass_hz = hz;
    options.prefilter.lowpass_order = order;
    Result<Reduction> fit = reduce(at120, options);
    EXPECT_TRUE(fit.ok()) << hz << " Hz order " << order << ": " << fit.error().message;
  }
}

}  // namespace
}  // namespace keyfit
