// keyfit's HTML report (.html), written by `keyfit reduce ... --report FILE.html`: one
// self-contained page (no network access, no external URL; it works offline) that shows a
// reduction (reduction.h):
//  - the summary: input, method and settings, keys before and after, errors per kind and in
//    world space, time (the summary file's figures, summary_json.h);
//  - a 3D stick-figure player of the data and of the fitted motion, each joint coloured by
//    its world-space error, and that error over time;
//  - every channel (or marker axis), worst first: the data as dots, the fitted curve, keys
//    with their tangent handles, the residual beneath and the tolerance band.
//
// The data are `reduction.target` (what the curves were fitted to and measured against). The
// page embeds them compactly in a <script type="application/json" id="keyfit-data"> element
// (report_data.h describes it): samples and world positions as little-endian float32 arrays
// and keys as float64 arrays, each base64 encoded; every '<' is written as \u003c, so no name
// can end the element. The page's script evaluates the curves from the keys as curve.h does,
// and exposes the data and its evaluator as `window.keyfitReport` for tests.
#pragma once

#include <span>
#include <string>

#include "keyfit/io/summary_json.h"
#include "keyfit/reduction.h"
#include "keyfit/result.h"

namespace keyfit::report_html {

struct ReportInput {
  std::string name;                               // the input file as the user named it
  std::span<const summary_json::Output> outputs;  // where the run's keys went, if anywhere
};

// The page. The reduction must hold its Euler keys (KeyForms::euler) when the clip has
// channels: an error says so otherwise.
Result<std::string> format(const Reduction& reduction, const ReportInput& input);

}  // namespace keyfit::report_html
