// The data the HTML report's page embeds (report_html.h), as one JSON document:
//
//   {"format": "keyfit.report", "version": 1, "input", "frames", "frame_time",
//    "unit": length unit name or "units", "up": "y" (skeletons, BVH's convention) or "z"
//    (markers only, C3D's), "summary": the summary file's document (summary_json.h),
//    "joints": [{"name", "parent", "end_site", "offset", "channels": ["Xposition", ...],
//      "channel_offset", "rotation_order": axes}], from which the page computes the world
//      positions of the data and of the curves (kinematics.h's convention),
//    "check_positions": {"frames": [0, middle, last], "data", "fitted"}: keyfit's own world
//      positions at those frames (x y z joint by joint, plain numbers), for tests of the page,
//    "channels": [{"label", "joint", "channel", "kind", "unit", "jitter", "tolerance", "keys",
//      "rms", "max", "max_frame", "data": the samples (float32, one per frame),
//      "key_data": per key frame, value, in.frame, in.value, out.frame, out.value (float64)}],
//    "markers": [{"name", "jitter", "tolerance", "keys", "seen", "gaps", "bridged", "rms",
//      "max", "max_frame", "spans": [{"first", "last", "key_data": per key frame, x, y, z,
//      then the in-slopes and the out-slopes per frame (float64)}]}],
//    "marker_data": positions frame by frame, marker by marker, x y z (float32, NaN in gaps)}
//
// Arrays of numbers are little-endian and base64 encoded. Units: degrees, length units,
// frames (0 = the first).
#pragma once

#include <nlohmann/json.hpp>

#include "keyfit/io/report_html.h"

namespace keyfit::report_html {

// `reduction` as for format(): with Euler keys when the clip has channels.
nlohmann::ordered_json report_data(const Reduction& reduction, const ReportInput& input);

}  // namespace keyfit::report_html
