// What the default method gives (reduce_to_tolerance, tolerance_fit.h): the keys, the data
// they were fitted to, and per channel the bound used (reduce() measures what it achieved).
#pragma once

#include <vector>

#include "keyfit/clip.h"
#include "keyfit/keyed_clip.h"

namespace keyfit {

struct ToleranceChannelReport {
  double tolerance = 0.0;  // the bound used, in the channel's unit
  double jitter = 0.0;     // estimated noise deviation of the input
  int despiked = 0;        // samples replaced as spikes
};

struct ToleranceFit {
  KeyedClip keyed;
  Clip target;  // what the curves were fitted to: unwrapped, despiked and filtered as asked
  std::vector<ToleranceChannelReport> channels;
  double max_joint_error = 0.0;  // world-space, as joint tightening last measured it
};

}  // namespace keyfit
