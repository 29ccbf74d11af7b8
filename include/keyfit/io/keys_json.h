// keyfit's key file (.json), written by every reduction method:
//
//   {"format": "keyfit.keys", "version": 1, "source": NAME, "frame_time": SECONDS,
//    "frame_count": N, "channels": [{"joint": NAME, "channel": NAME,
//      "keys": [{"frame": F, "value": V, "in": [DF, DV], "out": [DF, DV]}, ...]}, ...]}
//
// `frame` is the key's time in frames (0 = first sample, fractions allowed), `value` is in
// the channel's unit (file length units, or degrees), `in` and `out` are tangent vectors in
// (frames, unit) per unit of segment parameter; see curve.h for the segment they define.
// Channels appear in the clip's order and every channel is present.
#pragma once

#include <string>
#include <string_view>

#include "keyfit/keyed_clip.h"
#include "keyfit/result.h"

namespace keyfit::keys_json {

std::string format(const KeyedClip& keyed);

// Reads a key file fitted to a clip with `skeleton`; channels are matched by joint and channel
// name and must cover the skeleton's channels in order. `name` is used in error messages.
Result<KeyedClip> parse(std::string_view text, std::string_view name, const Skeleton& skeleton);

}  // namespace keyfit::keys_json
