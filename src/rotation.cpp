#include "keyfit/rotation.h"

#include <cmath>

namespace keyfit {

void unwrap_angles(std::span<double> degrees) {
  double shift = 0.0;  // whole turns added so far
  for (std::size_t i = 1; i < degrees.size(); ++i) {
    const double previous = degrees[i - 1];  // already unwrapped
    const double current = degrees[i] + shift;
    // Turns that bring current within 180 degrees of previous. A step of exactly 180 degrees
    // goes up (half rounds towards +infinity): then a second unwrap changes nothing, where
    // rounding half away from zero would flip every such step back down.
    const double turns = std::floor((previous - current) / 360.0 + 0.5);
    shift += turns * 360.0;
    degrees[i] += shift;
  }
}

void unwrap_rotations(Clip& clip) {
  for (int c = 0; c < clip.channel_count(); ++c) {
    if (clip.channel_kind(c) == ChannelKind::rotation) unwrap_angles(clip.channel(c));
  }
}

double angle_difference(double a_degrees, double b_degrees) {
  double d = std::fmod(a_degrees - b_degrees, 360.0);
  if (d < -180.0) d += 360.0;
  if (d >= 180.0) d -= 360.0;
  return d;
}

}  // namespace keyfit
