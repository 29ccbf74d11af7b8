#include "keyfit/noise.h"

#include <cmath>
#include <numbers>

namespace keyfit {

double GaussianNoise::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // u1 in (0, 1] so that log(u1) is finite.
  const double u1 = static_cast<double>((engine_() >> 11) + 1) * 0x1.0p-53;
  const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  spare_ = radius * std::sin(2 * std::numbers::pi * u2);
  has_spare_ = true;
  return radius * std::cos(2 * std::numbers::pi * u2);
}

void add_jitter(Clip& clip, double degrees, double units, std::uint64_t seed) {
  GaussianNoise normal(seed);
  for (int c = 0; c < clip.channel_count(); ++c) {
    const double sigma = clip.channel_kind(c) == ChannelKind::rotation ? degrees : units;
    for (double& sample : clip.channel(c)) sample += sigma * normal();
  }
}

}  // namespace keyfit
