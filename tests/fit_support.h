// Helpers for the tests of the private fitting code (src/fit).
#pragma once

#include <span>

#include "fit/key_selection.h"

namespace keyfit::fit::testing {

// A channel of `data` with the given tolerance and noise, the rest left at its default.
inline ChannelTarget target(std::span<const double> data, double tolerance, double jitter = 0.0) {
  ChannelTarget channel;
  channel.data = data;
  channel.tolerance = tolerance;
  channel.jitter = jitter;
  return channel;
}

}  // namespace keyfit::fit::testing
