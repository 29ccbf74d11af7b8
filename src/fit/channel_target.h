// What a group's fit works against: each channel's samples, tolerance and noise
// (ChannelTarget), and the per-clip choices of the key selection (SelectionOptions).
#pragma once

#include <span>
#include <vector>

#include "fit/tuning.h"

namespace keyfit::fit {

struct ChannelTarget {
  std::span<const double> data;     // the samples to stay close to
  double tolerance = 0.0;           // largest allowed difference, in the channel's unit
  double jitter = 0.0;              // estimated noise deviation
  std::vector<double> slope_prior;  // per frame, value per frame
  // The tolerance is a multiple of the jitter (automatic, above its floor): the residual can be
  // told from noise, which the noise-driven tests (SelectionOptions::key_penalty) need.
  bool noisy = false;
  // The narrowest band of the estimate refinement (SelectionOptions::estimate_band), in the
  // channel's unit: detail of the estimate finer than this is not worth a key.
  double band_floor = 0.0;
  // When not empty, the bound is measured against these samples instead of `data`, which the
  // curve is then only fitted to (an estimate of the motion standing in for the samples).
  std::span<const double> bound_data;
  // When not empty, per frame, the share of `tolerance` (0 to 1) allowed there: tighter bounds
  // over some frames (a ground contact's), 0 where the curve must meet the samples.
  std::span<const double> scale;

  double tolerance_at(int frame) const {
    return scale.empty() ? tolerance : tolerance * scale[frame];
  }
};

struct SelectionOptions {
  // Free time handles are refined after the keys are chosen (weighted curves).
  bool weighted = true;
  // The greedy pass accepts a segment whose free-ended fit stays within this share of the
  // tolerance (Tuning::greedy_margin).
  double greedy_margin = kTuning.greedy_margin;
  // Still spans at least this long become holds: two keys of equal value and zero slope.
  int min_hold_frames = kTuning.min_hold_frames;
  // Half window of the corner detector (find_corners), in frames; 0 = no corner keys.
  int corner_window = 8;
  // Still-span tests compare residual means over windows of this many frames.
  int mean_window = 9;
  // When positive, the selection is statistical (with noisy channels): the keys start evenly
  // spaced at the spacing of lowest Mallows' Cp, a key stays only where it explains more than
  // this many noise variances per noisy channel, and a hold only where the curve fitted
  // without holds does not beat it by more than that per key it spends inside. 0 = off.
  double key_penalty = 0.0;
  // When positive (with key_penalty), the keys are then refitted to an estimate of the motion
  // without its noise instead of the noisy data: each noisy channel smoothed by smooth_by_cp
  // (smoothing.h) and followed to within this many of the estimate's standard errors
  // (noise x sqrt(dof / frames)), never closer than the channel's band_floor, always within
  // the tolerance of the data. 0 = off. Default 0.
  double estimate_band = 0.0;
  // The band floors (Tuning::band_floor_rotation, band_floor_translation) are multiplied by
  // this: AutomaticTolerance::noise_scale, which a key budget raises with the tolerances.
  double band_floor_scale = 1.0;
};

}  // namespace keyfit::fit
