// The tuning constants of the default method (tolerance_fit.h), in one place, each with the
// measurement that chose it. The user's settings are in keyfit/settings.h; these are not
// settings: changing one changes the method and its published figures (bench/README.md).
#pragma once

#include <array>

namespace keyfit::fit {

struct Tuning {
  // Automatic tolerance: Gaussian noise of deviation s reaches about sqrt(2 ln N) s somewhere
  // in N frames; the default factor is that plus this, so that no key is spent on the largest
  // noise samples.
  double jitter_factor_margin = 0.5;

  // A hold is a still span of a quarter second or more, and at least 8 frames.
  double hold_seconds = 0.25;
  int min_hold_frames = 8;
  // Corners are looked for over 67 ms either side (8 frames at 120 fps), at least 4 frames:
  // wide enough to see a corner rounded over a few frames, narrow enough that fast smooth
  // motion is not one.
  double corner_window_seconds = 1.0 / 15;
  int min_corner_window = 4;
  // Residual means (hold tests) are taken over windows of 75 ms, at least 5 frames.
  double mean_window_seconds = 0.075;
  int min_mean_window = 5;

  // With an automatic tolerance the aim is the clean motion. Keys and holds are chosen as
  // model selection against the noise: a key stays where it explains more than this many noise
  // variances per channel.
  double key_penalty = 6.0;
  // The curve then follows a smoothed estimate of the motion to within this many of the
  // estimate's standard errors, and never closer than the band floors below: finer detail of a
  // clean capture is not worth keys. Measured on cmu_131 with
  // 0.5 deg / 0.3 units of known noise (bench/filtering.cpp): bands of 0.35, 0.5 and 0.7
  // standard errors give 0.074-0.076 units and 0.192-0.193 deg RMS against the clean clip, with
  // 7.9%, 7.2% and 6.4% keys; twice the floors keeps 15% of cmu_01_01's samples as keys (the
  // floors kept 18% while keys were still also inserted by Cp against the data).
  double estimate_band = 0.5;
  // (degrees, length units; twice the automatic floors they were chosen with, 0.05 and 0.01,
  // and kept when the floors rose to what is invisible: they shape the estimate of noisy
  // channels, not how closely clean ones are keyed).
  double band_floor_rotation = 0.1;
  double band_floor_translation = 0.02;
  // The band never exceeds this share of the tolerance.
  double max_band_share = 0.5;
  // With shared key times the estimate is clamped to this share of the data's tolerance.
  double shared_estimate_clamp = 0.9;

  // The greedy pass accepts a segment whose free-ended fit stays within this share of the
  // tolerance; the coupling of neighbouring segments is repaired after. Measured on the shared
  // captures, margins 0.8, 1.0 and 1.3 end within 1% of each other in keys.
  double greedy_margin = 1.0;
  // Key spacings (frames) tried for the statistical start, at lowest Mallows' Cp: about
  // half-octave steps from 4 to 64 frames.
  std::array<double, 9> cp_spacings = {4.0, 6.0, 8.0, 11.0, 16.0, 22.0, 32.0, 45.0, 64.0};

  // A jump is a step of more than this many times the neighbouring steps (find_jumps), and
  // more than `jump_tolerances` tolerances.
  double jump_ratio = 4.0;
  double jump_tolerances = 2.0;

  // Passes of key removal, until none goes. When the keys are refined against the estimate
  // after (which removes keys itself), one pass is enough: on cmu_131 with known noise, four
  // end within 0.1% in error and keys, at twice the cost. The refinement's own passes: two
  // (four end the same on cmu_131).
  int removal_passes = 4;
  int removal_passes_before_refinement = 1;
  int refinement_removal_passes = 2;

  // Joint tolerance: rounds of tightening the channels above a joint still too far off, each
  // by 0.9 of the bound over the error, clamped to [0.3, 0.9].
  int joint_rounds = 30;
  double joint_aim = 0.9;
  double joint_min_factor = 0.3;
  double joint_max_factor = 0.9;
  // Contacts: the channels that move a contact joint are tightened over its frames the same
  // way; after this many misses the curves meet the data there (the guarantee).
  int contact_rounds = 8;
  // ... and only where the contact is missed within 50 ms (at least 2 frames). On cmu_131_01
  // with keys per joint at 1 deg, 1 unit: 2 frames 6918 keys, 6 frames (50 ms) 4170, against
  // 3282 without contacts; with keys per channel 3203 and 3276.
  double contact_margin_seconds = 0.05;
  int min_contact_margin = 2;

  // Quaternion keys with a given rotation bound: the components are held to this share of the
  // error that guarantees the angle (their errors rarely align); frames still over then get a
  // key on the data. Measured at 0.5 deg on cmu_01_01, bandai1_walk and AV_8Walk: 0.5 (the
  // guarantee) 16671 keys, 0.6 15022, 0.75 13560, 0.85 13917, 1.0 17335.
  double quaternion_start = 0.75;
  // A marker's x, y and z start at this share of its 3D bound (1 / sqrt(3) would guarantee
  // it); frames still over get a key on the data. Measured at 1 mm on Eb015pr, ezc3d_Vicon,
  // ezc3d_Qualisys, Dance_phoenix and ezc3d_BTS: 0.577 10825 keys, 0.65 10155, 0.75 9845,
  // 0.85 11779, 1.0 16912.
  double marker_start = 0.75;
  // A marker's jitter is estimated from its runs of at least this many seen frames.
  int marker_jitter_run = 16;
};

inline constexpr Tuning kTuning{};

}  // namespace keyfit::fit
