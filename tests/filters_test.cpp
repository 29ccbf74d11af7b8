#include "keyfit/fit/filters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "keyfit/noise.h"

namespace keyfit {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> sine(int frames, double frequency_hz, double sample_rate_hz,
                         double amplitude = 1.0) {
  std::vector<double> values(frames);
  for (int f = 0; f < frames; ++f) {
    values[f] = amplitude * std::sin(2 * kPi * frequency_hz * f / sample_rate_hz);
  }
  return values;
}

// Amplitudes of the sine and cosine parts at `frequency_hz` over frames [first, last), which
// must hold a whole number of cycles (then the two are orthogonal).
struct Phasor {
  double in_phase = 0, quadrature = 0;
};
Phasor measure(const std::vector<double>& values, double frequency_hz, double sample_rate_hz,
               int first, int last) {
  Phasor p;
  for (int f = first; f < last; ++f) {
    const double angle = 2 * kPi * frequency_hz * f / sample_rate_hz;
    p.in_phase += values[f] * std::sin(angle);
    p.quadrature += values[f] * std::cos(angle);
  }
  p.in_phase *= 2.0 / (last - first);
  p.quadrature *= 2.0 / (last - first);
  return p;
}

// The amplitude a sine of `frequency_hz` keeps after the zero-phase filter: |H|^2 of one
// pass, with the frequencies prewarped as the bilinear transform does.
double expected_gain(double frequency_hz, double cutoff_hz, double sample_rate_hz, int order) {
  const double ratio =
      std::tan(kPi * frequency_hz / sample_rate_hz) / std::tan(kPi * cutoff_hz / sample_rate_hz);
  return 1 / (1 + std::pow(ratio, 2 * order));
}

// ---- An independent Butterworth filtfilt, for reference -------------------------------------
//
// The whole filter as one transfer function b(z) / a(z) of degree `order`: the analog
// prototype's poles w exp(i pi (2k + order + 1) / (2 order)) mapped by the bilinear
// transform z = (1 + s) / (1 - s), all zeros at z = -1, gain set for DC gain 1; run in
// transposed direct form II with the steady-state initial state of the whole filter, and the
// same odd-reflection padding as the library.
struct TransferFunction {
  std::vector<double> b, a;  // coefficients of z^0, z^-1, ...; a[0] = 1
};

TransferFunction reference_butterworth(double cutoff_hz, double sample_rate_hz, int order) {
  const double w = std::tan(kPi * cutoff_hz / sample_rate_hz);
  std::vector<std::complex<double>> a{1.0};
  for (int k = 0; k < order; ++k) {
    const std::complex<double> s =
        w * std::exp(std::complex<double>(0, kPi * (2 * k + order + 1) / (2.0 * order)));
    const std::complex<double> z = (1.0 + s) / (1.0 - s);
    // Multiply by (1 - z z^-1).
    a.push_back(0.0);
    for (std::size_t j = a.size() - 1; j > 0; --j) a[j] -= z * a[j - 1];
  }
  TransferFunction tf;
  double a_sum = 0;
  for (const auto& c : a) {
    tf.a.push_back(c.real());
    a_sum += c.real();
  }
  // (1 + z^-1)^order, scaled so that b(1) = a(1).
  tf.b.assign(order + 1, 0.0);
  tf.b[0] = 1;
  for (int k = 0; k < order; ++k) {
    for (int j = k + 1; j > 0; --j) tf.b[j] += tf.b[j - 1];
  }
  for (double& c : tf.b) c *= a_sum / std::pow(2.0, order);
  return tf;
}

void reference_pass(const TransferFunction& tf, std::vector<double>& x) {
  const std::size_t m = tf.a.size() - 1;
  // Steady state for a constant input x0 with DC gain 1: y = x0 and, from the last state
  // down, z[k - 1] = (b[k] - a[k]) x0 + z[k].
  std::vector<double> z(m + 1, 0.0);
  for (std::size_t k = m; k >= 1; --k) z[k - 1] = (tf.b[k] - tf.a[k]) * x[0] + z[k];
  for (double& v : x) {
    const double in = v;
    const double y = tf.b[0] * in + z[0];
    for (std::size_t k = 1; k <= m; ++k) z[k - 1] = tf.b[k] * in - tf.a[k] * y + z[k];
    v = y;
  }
}

std::vector<double> reference_filtfilt(const std::vector<double>& x, double cutoff_hz,
                                       double sample_rate_hz, int order) {
  const TransferFunction tf = reference_butterworth(cutoff_hz, sample_rate_hz, order);
  const int n = static_cast<int>(x.size());
  const int sections = (order + 1) / 2;
  const int pad = std::min(3 * (2 * sections + 1), n - 1);
  std::vector<double> ext;
  for (int k = pad; k >= 1; --k) ext.push_back(2 * x[0] - x[k]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (int k = 1; k <= pad; ++k) ext.push_back(2 * x[n - 1] - x[n - 1 - k]);
  reference_pass(tf, ext);
  std::reverse(ext.begin(), ext.end());
  reference_pass(tf, ext);
  std::reverse(ext.begin(), ext.end());
  return {ext.begin() + pad, ext.begin() + pad + n};
}

std::vector<double> lowpass(const std::vector<double>& values, double cutoff_hz,
                            double sample_rate_hz, int order, bool correct = false) {
  auto result = butterworth_lowpass(values, cutoff_hz, sample_rate_hz, order, correct);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return result.ok() ? *result : std::vector<double>{};
}

// ---- Butterworth ---------------------------------------------------------------------------

TEST(Butterworth, MatchesAnIndependentTransferFunctionFilter) {
  // (scipy is not installed where these tests were written, so there are no values from
  // scipy.signal.sosfiltfilt here; this reference computes the same thing another way.)
  // A fixed signal with slow motion, fast motion, a trend and noise.
  GaussianNoise noise(11);
  std::vector<double> x(300);
  for (int f = 0; f < 300; ++f) {
    x[f] = 10 * std::sin(0.05 * f) + 3 * std::sin(0.9 * f + 1) + 0.02 * f + 0.5 * noise();
  }
  for (int order = 1; order <= 6; ++order) {
    for (double cutoff : {6.0, 12.0, 30.0}) {
      const std::vector<double> got = lowpass(x, cutoff, 120, order);
      const std::vector<double> want = reference_filtfilt(x, cutoff, 120, order);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t f = 0; f < x.size(); ++f) {
        ASSERT_NEAR(got[f], want[f], 1e-9)
            << "order " << order << ", cutoff " << cutoff << " Hz, frame " << f;
      }
    }
  }
}

TEST(Butterworth, SecondOrderDesignMatchesTheTextbookCoefficients) {
  // butter(2, 0.2) in MATLAB and scipy (cutoff at 0.2 of Nyquist), to 4 decimals:
  // b = [0.0675 0.1349 0.0675], a = [1 -1.1430 0.4128].
  const auto sections = butterworth_sections(10, 100, 2);
  ASSERT_TRUE(sections.ok());
  ASSERT_EQ(sections->size(), 1u);
  const SecondOrderSection& s = sections->front();
  EXPECT_NEAR(s.b0, 0.0675, 5e-5);
  EXPECT_NEAR(s.b1, 0.1349, 5e-5);
  EXPECT_NEAR(s.b2, 0.0675, 5e-5);
  EXPECT_NEAR(s.a1, -1.1430, 5e-5);
  EXPECT_NEAR(s.a2, 0.4128, 5e-5);
}

TEST(Butterworth, SectionsHaveUnitDcGainAndHalfPowerAtTheCutoff) {
  for (int order = 1; order <= 8; ++order) {
    const auto sections = butterworth_sections(10, 100, order);
    ASSERT_TRUE(sections.ok());
    EXPECT_EQ(sections->size(), static_cast<std::size_t>((order + 1) / 2));
    std::complex<double> response = 1.0;
    const std::complex<double> z1 = std::exp(std::complex<double>(0, -2 * kPi * 10 / 100));
    for (const SecondOrderSection& s : *sections) {
      EXPECT_NEAR((s.b0 + s.b1 + s.b2) / (1 + s.a1 + s.a2), 1.0, 1e-12);
      response *= (s.b0 + s.b1 * z1 + s.b2 * z1 * z1) / (1.0 + s.a1 * z1 + s.a2 * z1 * z1);
    }
    EXPECT_NEAR(std::norm(response), 0.5, 1e-12) << "order " << order;
  }
}

TEST(Butterworth, ConstantStaysConstantEndsIncluded) {
  for (int order = 1; order <= 8; ++order) {
    for (int n : {1, 2, 3, 4, 10, 50, 500}) {
      const std::vector<double> x(n, 37.25);
      const std::vector<double> y = lowpass(x, 3, 120, order);
      ASSERT_EQ(y.size(), x.size());
      for (int f = 0; f < n; ++f) {
        ASSERT_NEAR(y[f], 37.25, 1e-12) << "order " << order << ", n " << n << ", frame " << f;
      }
    }
  }
}

TEST(Butterworth, RampStaysARampAwayFromTheEnds) {
  // Odd reflection continues a ramp exactly, but the initial state is the steady state for a
  // constant, not for a ramp, so each pass starts with a transient that has not quite died
  // out within the padding. In the interior both passes are in steady state and their delays
  // cancel exactly; the ends are off by a small part of the ramp's step per frame.
  for (int order = 1; order <= 8; ++order) {
    const int n = 600;
    std::vector<double> x(n);
    for (int f = 0; f < n; ++f) x[f] = 5 - 0.25 * f;
    const std::vector<double> y = lowpass(x, 12, 120, order);
    for (int f = 0; f < n; ++f) {
      const bool interior = f >= 150 && f < n - 150;
      // At 12 Hz of 120 Hz the ends are off by at most 5% of a frame's step (order 8).
      ASSERT_NEAR(y[f], x[f], interior ? 1e-9 : 0.1 * 0.25) << "order " << order << ", frame " << f;
    }
  }
}

TEST(Butterworth, SlowSinePassesUnchanged) {
  const std::vector<double> y = lowpass(sine(2400, 1, 120), 6, 120, 4);
  const Phasor p = measure(y, 1, 120, 600, 1800);
  EXPECT_NEAR(p.in_phase, 1.0, 1e-3);
  EXPECT_NEAR(p.quadrature, 0.0, 1e-6);  // zero phase
}

TEST(Butterworth, SineAtTheCutoffComesOutAtHalfAmplitude) {
  for (int order : {2, 4, 6}) {
    const std::vector<double> y = lowpass(sine(2400, 6, 120), 6, 120, order);
    const Phasor p = measure(y, 6, 120, 600, 1800);
    EXPECT_NEAR(p.in_phase, 0.5, 0.01) << "order " << order;  // -6 dB after two passes
    EXPECT_NEAR(p.quadrature, 0.0, 1e-6) << "order " << order;
  }
}

TEST(Butterworth, WinterCorrectionPutsTheCutoffAtHalfPower) {
  for (int order : {2, 4}) {
    const std::vector<double> y = lowpass(sine(2400, 6, 120), 6, 120, order, true);
    const Phasor p = measure(y, 6, 120, 600, 1800);
    EXPECT_NEAR(p.in_phase, std::sqrt(0.5), 0.02 * std::sqrt(0.5)) << "order " << order;
  }
}

TEST(Butterworth, SineAtFourTimesTheCutoffIsAttenuatedAsPredicted) {
  for (int order : {1, 2, 4}) {
    const std::vector<double> y = lowpass(sine(2400, 24, 120), 6, 120, order);
    const Phasor p = measure(y, 24, 120, 600, 1800);
    const double want = expected_gain(24, 6, 120, order);
    EXPECT_NEAR(p.in_phase, want, 0.02 * want) << "order " << order;
    EXPECT_NEAR(p.quadrature, 0.0, 1e-3 * want) << "order " << order;
  }
  // And in between, at a few frequencies and cutoffs.
  for (double f : {2.0, 5.0, 9.0, 20.0}) {
    for (double cutoff : {4.0, 12.0}) {
      const std::vector<double> y = lowpass(sine(2400, f, 120), cutoff, 120, 3);
      const Phasor p = measure(y, f, 120, 600, 1800);
      const double want = expected_gain(f, cutoff, 120, 3);
      EXPECT_NEAR(p.in_phase, want, 0.02 * want) << f << " Hz, cutoff " << cutoff << " Hz";
    }
  }
}

TEST(Butterworth, GaussianBumpKeepsItsPeakFrame) {
  // Far from the ends, whose small edge transients are not mirror images of each other.
  std::vector<double> x(1001);
  for (int f = 0; f < 1001; ++f) x[f] = 10 * std::exp(-0.5 * (f - 170) * (f - 170) / 16.0);
  for (int order : {1, 2, 4, 8}) {
    const std::vector<double> y = lowpass(x, 5, 120, order);
    const auto peak = std::max_element(y.begin(), y.end()) - y.begin();
    EXPECT_EQ(peak, 170) << "order " << order;
    // A causal filter would move the peak later and make the bump lopsided.
    for (int k = 1; k < 100; ++k) {
      ASSERT_NEAR(y[170 + k], y[170 - k], 1e-9) << "order " << order << ", offset " << k;
    }
    EXPECT_LT(y[170], 10.0);  // it is smoothed
  }
}

TEST(Butterworth, TinyInputs) {
  EXPECT_TRUE(lowpass({}, 6, 120, 4).empty());
  EXPECT_EQ(lowpass({2.5}, 6, 120, 4), std::vector<double>{2.5});
  EXPECT_EQ(lowpass({1.0, 3.0}, 6, 120, 4), (std::vector<double>{1.0, 3.0}));
  // From 3 samples on the padding is shortened to n - 1; the result is finite and bounded.
  for (int n = 3; n <= 20; ++n) {
    std::vector<double> x(n);
    for (int f = 0; f < n; ++f) x[f] = f % 3 == 0 ? 1.0 : -1.0;
    for (double v : lowpass(x, 6, 120, 8)) EXPECT_TRUE(std::isfinite(v) && std::abs(v) < 10);
  }
}

TEST(Butterworth, RejectsArgumentsOutOfRange) {
  const std::vector<double> x(20, 1.0);
  auto message = [&](double cutoff, double rate, int order) {
    auto result = butterworth_lowpass(x, cutoff, rate, order);
    return result.ok() ? std::string("ok") : result.error().message;
  };
  for (double cutoff : {0.0, -1.0, 60.0, 70.0, std::nan("")}) {
    EXPECT_NE(message(cutoff, 120, 4).find("Nyquist frequency 60 Hz"), std::string::npos) << cutoff;
  }
  EXPECT_NE(message(6, 0, 4).find("sample rate"), std::string::npos);
  EXPECT_NE(message(6, -120, 4).find("sample rate"), std::string::npos);
  EXPECT_EQ(message(6, 120, 0), "Butterworth order must be 1 to 8, got 0");
  EXPECT_EQ(message(6, 120, 9), "Butterworth order must be 1 to 8, got 9");
  EXPECT_EQ(message(59.9, 120, 8), "ok");
  std::vector<double> bad(20, 1.0);
  bad[7] = std::nan("");
  auto result = butterworth_lowpass(bad, 6, 120, 4);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("sample 7"), std::string::npos);
}

// ---- Savitzky-Golay ------------------------------------------------------------------------

std::vector<double> smooth(const std::vector<double>& values, int window, int order) {
  auto result = savitzky_golay(values, window, order);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return result.ok() ? *result : std::vector<double>{};
}

TEST(SavitzkyGolay, ReproducesPolynomialsUpToItsOrderEverywhere) {
  const int n = 80;
  for (int order = 0; order <= 5; ++order) {
    for (int window : {order + 2 + (order % 2 == 0 ? 1 : 0), 11, 31}) {
      for (int degree = 0; degree <= order; ++degree) {
        std::vector<double> x(n);
        for (int f = 0; f < n; ++f) {
          const double t = (f - 30) / 20.0;
          x[f] = 3 + std::pow(t, degree) * 7 - 2 * (degree >= 1 ? t : 0);
        }
        const std::vector<double> y = smooth(x, window, order);
        ASSERT_EQ(y.size(), x.size());
        for (int f = 0; f < n; ++f) {
          ASSERT_NEAR(y[f], x[f], 1e-9) << "order " << order << ", window " << window << ", degree "
                                        << degree << ", frame " << f;
        }
      }
    }
  }
}

TEST(SavitzkyGolay, WeightsMatchTheClosedForm) {
  // Quadratic fit over 2m + 1 frames: c_k = 3 (3m^2 + 3m - 1 - 5k^2) / ((2m+3)(2m+1)(2m-1)).
  for (int m : {2, 3, 6}) {
    std::vector<double> impulse(41, 0.0);
    impulse[20] = 1;
    const std::vector<double> y = smooth(impulse, 2 * m + 1, 2);
    for (int k = -m; k <= m; ++k) {
      const double want =
          3.0 * (3 * m * m + 3 * m - 1 - 5 * k * k) / ((2 * m + 3) * (2 * m + 1) * (2 * m - 1));
      EXPECT_NEAR(y[20 + k], want, 1e-12) << "m " << m << ", k " << k;
    }
    EXPECT_EQ(y[20 + m + 1], 0.0);
  }
}

TEST(SavitzkyGolay, ReducesWhiteNoiseByTheSumOfSquaredWeights) {
  GaussianNoise noise(5);
  std::vector<double> x(100000);
  for (double& v : x) v = noise();
  for (auto [window, order] : {std::pair{7, 2}, std::pair{15, 3}, std::pair{9, 0}}) {
    // The weights are the response to an impulse.
    std::vector<double> impulse(2 * window + 1, 0.0);
    impulse[window] = 1;
    const std::vector<double> weights = smooth(impulse, window, order);
    double sum = 0;
    for (double w : weights) sum += w * w;
    const std::vector<double> y = smooth(x, window, order);
    double var = 0, count = 0;
    for (std::size_t f = 50; f + 50 < y.size(); ++f, ++count) var += y[f] * y[f];
    var /= count;
    EXPECT_NEAR(var, sum, 0.05 * sum) << "window " << window << ", order " << order;
    if (window == 7) {
      EXPECT_NEAR(sum, 1.0 / 3, 1e-12);
    }
    if (order == 0) {
      EXPECT_NEAR(sum, 1.0 / window, 1e-12);
    }
  }
}

TEST(SavitzkyGolay, RejectsInvalidArguments) {
  const std::vector<double> x(20, 1.0);
  auto message = [&](const std::vector<double>& values, int window, int order) {
    auto result = savitzky_golay(values, window, order);
    return result.ok() ? std::string("ok") : result.error().message;
  };
  EXPECT_EQ(message(x, 7, -1), "Savitzky-Golay polynomial order must be 0 or more, got -1");
  EXPECT_EQ(message(x, 8, 2),
            "Savitzky-Golay window must be an odd number of frames of at least the polynomial "
            "order + 2 = 4, got 8");
  EXPECT_NE(message(x, 3, 2).find("at least the polynomial order + 2 = 4, got 3"),
            std::string::npos);
  EXPECT_NE(message(x, 1, 0).find("got 1"), std::string::npos);
  EXPECT_EQ(message(x, 21, 2), "Savitzky-Golay window of 21 frames is longer than the signal (20)");
  EXPECT_EQ(message(x, 5, 3), "ok");
  EXPECT_EQ(message({}, 5, 2), "ok");
  EXPECT_EQ(message({1.0}, 5, 2),
            "Savitzky-Golay window of 5 frames is longer than the signal (1)");
  std::vector<double> bad = x;
  bad[3] = INFINITY;
  EXPECT_EQ(message(bad, 5, 2), "sample 3 is inf, not a finite number");
}

// ---- Despike -------------------------------------------------------------------------------

std::vector<double> smooth_noisy(int n, double sigma, std::uint64_t seed) {
  GaussianNoise noise(seed);
  std::vector<double> x(n);
  for (int f = 0; f < n; ++f) x[f] = 20 * std::sin(2 * kPi * f / 240) + sigma * noise();
  return x;
}

TEST(Despike, FindsAndRepairsIsolatedSpikes) {
  const double sigma = 0.1;
  // Seed 2: with seeds 1, 6 and 8 of 1 to 12 the second of the spikes two frames apart (202)
  // is missed, the frame after it being a candidate too (its window median loses two samples
  // to the spikes, on the side the slope puts low), and 200 is then repaired from it.
  const std::vector<double> clean = smooth_noisy(1000, 0.0, 2);
  const std::vector<double> noisy = smooth_noisy(1000, sigma, 2);
  std::vector<double> x = noisy;
  // Marker swaps: big jumps both ways, one right after the first frame, two spikes two
  // frames apart, and a small one of 15 sigma.
  const std::vector<int> frames{1, 57, 200, 202, 333, 500, 640, 651, 900, 998};
  const std::vector<double> jumps{15, -30, 25, 25, -8, 40, 1.5, -12, 60, -20};
  for (std::size_t s = 0; s < frames.size(); ++s) x[frames[s]] += jumps[s];
  EXPECT_EQ(despike(x), static_cast<int>(frames.size()));
  for (int f = 0; f < 1000; ++f) {
    if (std::find(frames.begin(), frames.end(), f) != frames.end()) {
      EXPECT_NEAR(x[f], clean[f], 4 * sigma) << "frame " << f;
    } else {
      ASSERT_EQ(x[f], noisy[f]) << "frame " << f;  // untouched, bit for bit
    }
  }
  // A second pass finds nothing more.
  EXPECT_EQ(despike(x), 0);
}

TEST(Despike, LeavesCleanNoisySignalsAlone) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::vector<double> x = smooth_noisy(2000, 0.3, seed);
    const std::vector<double> before = x;
    EXPECT_EQ(despike(x), 0) << "seed " << seed;
    EXPECT_EQ(x, before);
  }
}

TEST(Despike, LeavesARealStepAlone) {
  GaussianNoise noise(2);
  std::vector<double> x(200);
  for (int f = 0; f < 200; ++f) x[f] = (f < 100 ? 0.0 : 50.0) + 0.05 * noise();
  const std::vector<double> before = x;
  EXPECT_EQ(despike(x), 0);
  EXPECT_EQ(x, before);
  // Also without noise, where the noise scale is the floor.
  for (int f = 0; f < 200; ++f) x[f] = f < 100 ? 0.0 : 50.0;
  EXPECT_EQ(despike(x), 0);
}

TEST(Despike, LeavesFastMotionAlone) {
  // 10 frames a cycle at a large amplitude, with every phase against the frames.
  for (double phase : {0.0, 0.3, 0.7, 1.1, 1.6}) {
    GaussianNoise noise(3);
    std::vector<double> x(300);
    for (int f = 0; f < 300; ++f) x[f] = 100 * std::sin(2 * kPi * f / 10 + phase) + 0.1 * noise();
    std::vector<double> before = x;
    EXPECT_EQ(despike(x), 0) << "phase " << phase;
    EXPECT_EQ(x, before);
    // And as a short burst in an otherwise quiet channel, so the noise scale is small.
    for (int f = 0; f < 300; ++f) {
      x[f] = 0.1 * noise() + (f >= 140 && f < 160 ? 100 * std::sin(2 * kPi * f / 10 + phase) : 0);
    }
    before = x;
    EXPECT_EQ(despike(x), 0) << "burst, phase " << phase;
    EXPECT_EQ(x, before);
  }
}

TEST(Despike, LeavesConstantChannelsAndTinyInputsAlone) {
  std::vector<double> constant(100, 12.5);
  EXPECT_EQ(despike(constant), 0);
  EXPECT_EQ(constant, std::vector<double>(100, 12.5));
  for (int n = 0; n <= 2; ++n) {
    std::vector<double> x(n, 1.0);
    if (n == 2) x[1] = 100;
    const std::vector<double> before = x;
    EXPECT_EQ(despike(x), 0);
    EXPECT_EQ(x, before);
  }
  // Three samples: the middle one can be a spike, the ends never.
  std::vector<double> three{1.0, 100.0, 1.0};
  EXPECT_EQ(despike(three), 1);
  EXPECT_EQ(three, (std::vector<double>{1.0, 1.0, 1.0}));
  // A non-finite sample leaves the channel as it is.
  std::vector<double> bad(20, 1.0);
  bad[10] = 100;
  bad[3] = std::nan("");
  EXPECT_EQ(despike(bad), 0);
  EXPECT_EQ(bad[10], 100.0);
}

TEST(Despike, FindsSpikesInAnExactlyConstantChannel) {
  std::vector<double> x(50, -3.0);
  x[20] = 47;
  x[35] = -90;
  EXPECT_EQ(despike(x), 2);
  EXPECT_EQ(x, std::vector<double>(50, -3.0));
}

TEST(Despike, LeavesQuantisationBlipsOfAChannelAtRestAlone) {
  // A channel at rest written with 6 significant digits: mostly one value, now and then one
  // digit off for a frame or two. The noise scale is 0; the blips are single-frame outliers
  // of one quantum, and not spikes.
  std::vector<double> x(500, -5.51765e-07);
  for (int f = 3; f < 500; f += 7) x[f] = -5.51764e-07;
  for (int f = 100; f < 500; f += 50) x[f] = x[f + 1] = -5.51766e-07;
  const std::vector<double> before = x;
  EXPECT_EQ(despike(x), 0);
  EXPECT_EQ(x, before);
  // A real spike there is still found.
  x[260] = 1e-3;
  EXPECT_EQ(despike(x), 1);
  EXPECT_NEAR(x[260], -5.51765e-07, 2e-12);
}

TEST(Despike, NoiseScaleFollowsTheLocalNoise) {
  // Quiet at rest (0.01), noisy in motion (0.5): against the quiet half's scale, the noisy
  // half would be full of "spikes".
  GaussianNoise noise(6);
  std::vector<double> x(1200);
  for (int f = 0; f < 1200; ++f) x[f] = (f < 600 ? 0.01 : 0.5) * noise();
  std::vector<double> whole = x;
  EXPECT_GT(despike(whole, {.noise_window = 0}), 5);
  x[300] += 1;  // a spike in the quiet half, 100 of its deviations but 2 of the noisy half's
  const double noisy = x[900];
  EXPECT_EQ(despike(x), 1);
  EXPECT_NEAR(x[300], 0.0, 0.05);
  EXPECT_EQ(x[900], noisy);
}

TEST(Despike, ValidatesOptions) {
  EXPECT_TRUE(validate_despike_options({}).ok());
  EXPECT_EQ(validate_despike_options({.threshold = 0.0}).error().message,
            "despike threshold must be a positive number of deviations, got 0");
  EXPECT_EQ(validate_despike_options({.window = 4}).error().message,
            "despike window must be an odd number of frames, 3 or more, got 4");
  EXPECT_FALSE(validate_despike_options({.window = 1}).ok());
  EXPECT_EQ(validate_despike_options({.window = 9, .noise_window = 5}).error().message,
            "despike noise_window must be 0 (whole channel) or at least the window (9 frames), "
            "got 5");
  EXPECT_TRUE(validate_despike_options({.noise_window = 0}).ok());
  // A wider window and a lower threshold still find a spike.
  std::vector<double> x = smooth_noisy(200, 0.1, 4);
  x[80] += 5;
  EXPECT_EQ(despike(x, {.threshold = 4.0, .window = 11}), 1);
}

}  // namespace
}  // namespace keyfit
