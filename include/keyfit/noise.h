// Gaussian noise that is the same on every platform, for the built-in sample's jitter, the
// filtering benchmark and tests: std::mt19937_64 is specified bit for bit, but
// std::normal_distribution is not, so the normal numbers come from a Box-Muller transform
// written here (up to the last bits of the platform's sin, cos and log).
#pragma once

#include <cstdint>
#include <random>

#include "keyfit/clip.h"

namespace keyfit {

// Standard normal numbers: Box-Muller on 53-bit uniforms from the raw engine output, both
// numbers of each pair used.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}
  double operator()();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Adds white Gaussian noise of deviation `degrees` to every rotation sample and `units` to
// every translation sample, channel by channel in clip order, from GaussianNoise(seed).
void add_jitter(Clip& clip, double degrees, double units, std::uint64_t seed);

}  // namespace keyfit
