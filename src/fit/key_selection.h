// Choosing key frames for a group of channels that share them (one channel, a joint's
// channels, or a whole pose), so that every channel stays within its tolerance at every
// frame with as few keys as possible.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "fit/hermite_lsq.h"

namespace keyfit::fit {

struct ChannelTarget {
  std::span<const double> data;     // the samples to stay close to
  double tolerance = 0.0;           // largest allowed difference, in the channel's unit
  double jitter = 0.0;              // estimated noise deviation
  std::vector<double> slope_prior;  // per frame, value per frame
  // The tolerance is a multiple of the jitter (automatic, above its floor): the residual can be
  // told from noise, which the noise-driven tests (SelectionOptions::key_penalty) need.
  bool noisy = false;
};

struct SelectionOptions {
  // Free time handles are refined after the keys are chosen (weighted curves).
  bool weighted = true;
  // The greedy pass accepts a segment whose free-ended fit stays within this share of the
  // tolerance; the coupling of neighbouring segments is repaired after. Measured on the
  // shared captures, margins 0.8, 1.0 and 1.3 end within 1% of each other in keys. Default 1.
  double greedy_margin = 1.0;
  // Still spans at least this long become holds: two keys of equal value and zero slope.
  int min_hold_frames = 8;
  // Half window of the corner detector (find_corners), in frames; 0 = no corner keys.
  int corner_window = 8;
  // When positive, keys are added where the mean residual over `bias_window` frames is more
  // than this many of its standard errors (from the jitter) away from zero: the residual must
  // look like noise, not like motion the curve missed. 0 = off. Default 0.
  double bias_sigmas = 0.0;
  int bias_window = 9;
  // When positive, keys are added while one lowers the group's squared residual, in units of
  // each channel's noise variance, by more than this per channel (Mallows' Cp). 0 = off.
  double key_penalty = 0.0;
};

struct GroupFit {
  KeyLayout layout;
  std::vector<KeyValues> values;      // per channel of the group
  std::vector<unsigned char> hold;    // per key: ends a still span of every channel
  std::vector<unsigned char> still;   // per segment: a still span (a hold) of every channel
  std::vector<unsigned char> pinned;  // per key: slopes limited next to a hold, kept in refits
};

// `still_regions`, when given, limits holds to those frames: the spans where a wider set of
// channels (the joint's, for a channel) is still (still_spans with `loose`).
GroupFit fit_group(std::span<const ChannelTarget> channels, int frame_count,
                   const SelectionOptions& options,
                   const std::vector<std::array<int, 2>>* still_regions = nullptr);

}  // namespace keyfit::fit
