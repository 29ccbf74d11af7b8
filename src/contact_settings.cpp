// The contact settings' checks and defaults (contacts.h); detection is in contacts.cpp.
#include <fmt/format.h>

#include <cmath>

#include "keyfit/contacts.h"
#include "keyfit/kinematics.h"

namespace keyfit {
namespace {

// An error naming the field, or success when `valid`.
Status check(bool valid, std::string_view field, std::string_view expected, double value) {
  if (valid) return {};
  return Error{fmt::format("{} must be {}, got {}", field, expected, value)};
}

bool positive(double value) {
  return value > 0 && std::isfinite(value);
}

// 4.4 mm for a 175 cm body: well under what shows as a sliding foot, well above the jitter
// of a clean optical capture.
constexpr double kToleranceShare = 0.0025;

}  // namespace

Status ContactDetection::validate() const {
  const struct {
    bool valid;
    std::string_view field;
    std::string_view expected;
    double value;
  } checks[] = {
      {positive(speed), "contacts.detection.speed", "a positive number of body sizes a second",
       speed},
      {positive(height), "contacts.detection.height", "a positive number of body sizes", height},
      {hysteresis >= 1 && std::isfinite(hysteresis), "contacts.detection.hysteresis", "at least 1",
       hysteresis},
      {min_seconds >= 0 && std::isfinite(min_seconds), "contacts.detection.min_seconds",
       "0 or more seconds", min_seconds},
      {!up_axis || (*up_axis >= 0 && *up_axis <= 2), "contacts.detection.up_axis",
       "0 (x), 1 (y) or 2 (z)", static_cast<double>(up_axis.value_or(0))},
  };
  for (const auto& c : checks) {
    if (Status s = check(c.valid, c.field, c.expected, c.value); !s) return s;
  }
  for (const std::string& pattern : joints) {
    if (pattern.empty()) return Error{"contacts.detection.joints must not hold an empty name"};
  }
  return {};
}

double ContactSettings::tolerance_for(const Skeleton& skeleton) const {
  if (tolerance) return *tolerance;
  const double size = body_size(skeleton);
  return size > 0 ? kToleranceShare * size : kToleranceShare;
}

Status ContactSettings::validate() const {
  if (tolerance && !positive(*tolerance)) {
    return check(false, "contacts.tolerance", "a positive number of length units", *tolerance);
  }
  if (spans) {
    for (const ContactSpan& span : *spans) {
      if (span.joint < 0 || span.first < 0 || span.last < span.first) {
        return Error{fmt::format(
            "contacts.spans: joint {} frames {} to {} is not a span (joint and frames >= 0, "
            "first <= last)",
            span.joint, span.first, span.last)};
      }
    }
  }
  return detection.validate();
}

}  // namespace keyfit
