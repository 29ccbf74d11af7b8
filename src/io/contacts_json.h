// The contact spans as JSON, shared by the contacts file (.contacts.json) and the summary's
// "contacts" object: per contact joint name, its spans in frames, and in seconds if asked.
#pragma once

#include <nlohmann/json.hpp>

#include "keyfit/reduction.h"

namespace keyfit::contacts_json {

// {"LeftFoot": [[first, last], ...], ...} in frames; with `frame_time` > 0 each span is
// {"frames": [first, last], "seconds": [first, last] x frame_time} instead.
nlohmann::ordered_json spans_by_joint(const Skeleton& skeleton,
                                      const std::vector<ContactSpan>& spans, double frame_time);

// The contacts file of a reduction with contacts (docs/contacts.md).
std::string format(const Reduction& reduction);

}  // namespace keyfit::contacts_json
