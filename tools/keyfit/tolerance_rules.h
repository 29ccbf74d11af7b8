// --tolerance-for PATTERN:KEY=VALUE,... : a per-joint bounds rule (ReduceSettings::joint_bounds)
// as one word, the form the command line and settings files share, e.g.
//
//   --tolerance-for '*Foot*:rotation=0.25,joint=0.5'
//
// Keys: rotation (degrees), translation, joint, marker, contact (length units). The pattern is
// everything before the last ':', so that namespaced names ("mixamorig:*Foot*") work.
#pragma once

#include <string>
#include <string_view>

#include "keyfit/result.h"
#include "keyfit/settings.h"

namespace keyfit::cli {

// The rule `text` spells; an error naming the word that is wrong.
Result<JointBoundsRule> parse_tolerance_rule(std::string_view text);

// The word of `pattern` with `values` ("rotation=0.25,joint=0.5"): PATTERN:VALUES.
std::string tolerance_rule_word(std::string_view pattern, std::string_view values);

}  // namespace keyfit::cli
