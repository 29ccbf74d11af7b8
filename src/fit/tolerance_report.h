// What the default method gives (reduce_to_tolerance, tolerance_fit.h): the keys, the data
// they were fitted to, and per channel the bound used (reduce() measures what it achieved).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/joint_bounds.h"
#include "keyfit/keyed_clip.h"
#include "keyfit/quaternion_keys.h"

namespace keyfit {

struct ToleranceChannelReport {
  double tolerance = 0.0;  // the bound used, in the channel's unit
  ToleranceOrigin origin;  // where it came from
  double jitter = 0.0;     // estimated noise deviation of the input
  int despiked = 0;        // samples replaced as spikes
};

// The quaternion keys (KeyForms::quaternion) and, per skeleton joint, the bound each track was
// held to: the rotation's angle in degrees, the translation's largest component difference in
// length units (0 without a track).
struct QuaternionReport {
  QuaternionKeys keys;
  std::vector<double> rotation_tolerance;
  std::vector<double> translation_tolerance;
};

// Per marker: the bound held and what its gaps were.
struct MarkerToleranceReport {
  double tolerance = 0.0;          // the 3D distance held at every seen frame
  ToleranceOrigin origin;          // where it came from
  std::array<double, 3> jitter{};  // estimated noise deviation per axis
  int gaps = 0;                    // gaps between seen frames
  int bridged = 0;                 // of them, filled by the curve
  int filled_frames = 0;           // frames inside the bridged gaps
};

struct ToleranceFit {
  KeyedClip keyed;
  Clip target;  // what the curves were fitted to: unwrapped, despiked and filtered as asked
  std::vector<ToleranceChannelReport> channels;
  double max_joint_error = 0.0;  // world-space, as joint tightening last measured it
  std::optional<QuaternionReport> quaternion;
  std::vector<MarkerToleranceReport> markers;  // in the clip's marker order; keys in keyed
};

}  // namespace keyfit
