// Per-joint bounds (ReduceSettings::joint_bounds) resolved for a clip: which bound each joint,
// marker and contact joint gets, and where it came from, for the fit and for the views that
// report it (the summary states the tolerance of every channel and its source).
#pragma once

#include <optional>
#include <string_view>

#include "keyfit/clip.h"
#include "keyfit/result.h"
#include "keyfit/settings.h"

namespace keyfit {

// One bound and where it came from: `rule` indexes ReduceSettings::joint_bounds, -1 for
// ReduceSettings::bounds (or nothing, when `value` is unset).
struct ResolvedBound {
  std::optional<double> value;
  int rule = -1;
};

// The bound `field` (&Bounds::rotation, &Bounds::translation, &Bounds::joint or
// &Bounds::marker) of the joint or marker called `name`: the last rule that matches the name
// and sets the field, else settings.bounds's.
ResolvedBound bound_for(const ReduceSettings& settings, std::string_view name,
                        std::optional<double> Bounds::*field);

// The contact tolerance of the joint called `name`: the last matching rule's
// contact_tolerance, else ContactSettings::tolerance (unset: its default for the skeleton).
ResolvedBound contact_bound_for(const ReduceSettings& settings, std::string_view name);
// The contact tolerance of joint `joint` of `skeleton`: contact_bound_for's, else
// ContactSettings::tolerance_for(skeleton).
double contact_tolerance_for(const ReduceSettings& settings, const Skeleton& skeleton, int joint);

// Every rule matches a joint (end sites included) or a marker of `clip`; an error naming the
// first that matches none.
Status check_joint_bounds(const ReduceSettings& settings, const Clip& clip);

// Where a channel's (or marker's) tolerance came from.
enum class ToleranceSource {
  none,       // the paper's method, which has no tolerance
  automatic,  // from its jitter (AutomaticTolerance)
  given,      // Bounds::rotation, ::translation or ::marker (the settings' or a rule's)
  joint,      // its share of a joint tolerance (Bounds::joint), tighter than any given
};

// "none", "automatic", "given", "joint": the summary file's names.
std::string_view tolerance_source_name(ToleranceSource source);

// A tolerance's source and the rule (index into ReduceSettings::joint_bounds) that set it;
// -1 for ReduceSettings::bounds or none.
struct ToleranceOrigin {
  ToleranceSource source = ToleranceSource::none;
  int rule = -1;

  friend bool operator==(const ToleranceOrigin&, const ToleranceOrigin&) = default;
};

}  // namespace keyfit
