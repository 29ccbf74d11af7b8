#include "keyfit/marker_keys.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "vector_key_checks.h"

namespace keyfit {
namespace {

Status check_span(const MarkerSpan& span, int frame_count, const std::string& what) {
  if (span.first < 0 || span.last < span.first || span.last > frame_count - 1) {
    return Error{fmt::format("{}: frames {} to {} outside 0 to {}", what, span.first, span.last,
                             frame_count - 1)};
  }
  if (span.keys.empty()) return Error{fmt::format("{}: no keys", what)};
  if (span.keys.front().frame != span.first || span.keys.back().frame != span.last) {
    return Error{fmt::format("{}: its keys must start at frame {} and end at frame {}", what,
                             span.first, span.last)};
  }
  return check_vector_keys(span.keys, frame_count, what);
}

}  // namespace

int MarkerKeys::key_count() const {
  int count = 0;
  for (const MarkerSpan& span : spans) count += static_cast<int>(span.keys.size());
  return count;
}

Status validate_marker_keys(const std::vector<MarkerKeys>& markers, int frame_count) {
  std::set<std::string> names;
  for (const MarkerKeys& marker : markers) {
    if (marker.name.empty()) return Error{"a marker has no name"};
    if (!names.insert(marker.name).second) {
      return Error{fmt::format("marker name '{}' is used twice", marker.name)};
    }
    for (std::size_t s = 0; s < marker.spans.size(); ++s) {
      const std::string what = fmt::format("marker '{}' span {}", marker.name, s);
      if (Status valid = check_span(marker.spans[s], frame_count, what); !valid) return valid;
      if (s > 0 && marker.spans[s].first <= marker.spans[s - 1].last + 1) {
        return Error{fmt::format("{}: starts at frame {}, not after a gap from the span before",
                                 what, marker.spans[s].first)};
      }
    }
  }
  return {};
}

Markers sample_marker_keys(const std::vector<MarkerKeys>& markers, int frame_count) {
  Markers out;
  const auto frames = static_cast<std::size_t>(frame_count);
  out.samples.assign(3 * markers.size() * frames, 0.0);
  out.valid.assign(markers.size() * frames, 0);
  for (std::size_t m = 0; m < markers.size(); ++m) {
    out.names.push_back(markers[m].name);
    for (const MarkerSpan& span : markers[m].spans) {
      for (int f = span.first; f <= span.last; ++f) {
        const std::array<double, 3> p = evaluate_vector<3>(span.keys, f);
        for (int axis = 0; axis < 3; ++axis) out.samples[(3 * m + axis) * frames + f] = p[axis];
        out.valid[m * frames + f] = 1;
      }
    }
  }
  return out;
}

}  // namespace keyfit
