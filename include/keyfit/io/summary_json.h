// keyfit's run summary (.json): the figures of one reduction (reduction.h) for scripts,
// written by `keyfit reduce ... --summary FILE.json`. docs/summary-format.md is the reference:
//
//   {"format": "keyfit.summary", "version": 1, "input", "method", "settings", "frames",
//    "frame_time", "channels": [{"joint", "channel", "kind", "jitter", "tolerance", "keys",
//    "rms", "max", "max_frame", ...}], "totals": {"keys", "samples", "rotation": {"rms",
//    "max", ...}, "translation": {...}}, "joints": [...], "method_figures": {...}, "seconds"}
//
// Version 1 may gain fields; none is removed or changes meaning without a new version.
#pragma once

#include <string>
#include <string_view>

#include "keyfit/reduction.h"

namespace keyfit::summary_json {

// `input` is the input file as the user named it.
std::string format(const Reduction& reduction, std::string_view input);

}  // namespace keyfit::summary_json
