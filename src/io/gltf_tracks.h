// Inside the glTF reader: the animation's tracks, read from its samplers, the frame step their
// key times share, and their values at any time as glTF 2.0's Appendix C interpolates them.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gltf_source.h"

namespace keyfit::gltf {

enum class Path : std::uint8_t { translation, rotation };
enum class Interpolation : std::uint8_t { step, linear, cubic };

// One animated property of one node: key times and values (3 or 4 components), for CUBICSPLINE
// in-tangent, value and out-tangent per key.
struct Track {
  int node = 0;
  Path path = Path::translation;
  Interpolation interpolation = Interpolation::linear;
  std::vector<float> times;
  std::vector<float> values;
};

// The translation and rotation tracks of the first animation; scale and weights are ignored,
// with a warning. Nodes are checked by the caller.
Result<std::vector<Track>> read_tracks(const Source& source, std::vector<std::string>& warnings);

// The frame time: the largest step of which every key time is a whole multiple, tried as the
// smallest key interval divided by 1 to 16 (a warning when none fits). Not rounded to a whole
// number of frames a second: keyfit's keys are at the source's frame times (a BVH's 0.0083333
// s), and sampling at 1/120 s would drift off them.
double frame_time_of(const std::vector<Track>& tracks, double start,
                     std::vector<std::string>& warnings);

// A track's value at time t (3 or 4 components); quaternions normalised. A time within `snap`
// of a key is the key's: float key times are off the frame grid by their rounding.
std::array<double, 4> evaluate(const Track& track, double t, double snap);

}  // namespace keyfit::gltf
