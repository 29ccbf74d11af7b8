// Joint and marker names matched against the patterns users type (--contact-joints, per-joint
// tolerances): * any run of characters, ? any one character, letters in any case; everything
// else must be equal. "*foot*" matches "LeftFoot" and "RightFoot_End"; "hips" matches "Hips".
#pragma once

#include <string_view>

namespace keyfit {

bool name_matches(std::string_view pattern, std::string_view name);

}  // namespace keyfit
