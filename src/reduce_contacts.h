// The contacts a reduction keeps and measures (ContactSettings, ContactFigures): found before
// the method runs, so that the fit can hold them, and measured on the curves after.
#pragma once

#include <optional>
#include <vector>

#include "keyfit/contacts.h"
#include "keyfit/reduction.h"
#include "keyfit/settings.h"

namespace keyfit {

struct ContactPlan {
  std::vector<ContactSpan> spans;
  int up_axis = 1;
  // ContactSettings::tolerance when given; else its default for the body, or where the contact
  // joints' own world-space jitter is larger, the automatic tolerance's multiple of it
  // (contact_tolerance), so that the curves are not made to follow noise.
  double tolerance = 0.0;
};

// The contacts of `clip`: settings.spans when given (checked against the clip), else those
// detected. None (no error) when the default patterns match no joint; an error when a pattern
// the user gave matches none.
Result<std::optional<ContactPlan>> plan_contacts(const Clip& clip, const ContactSettings& settings);

// Skating of the target and of the curves over the plan's spans, and how far the curves' contact
// joints are from the target's there. Without Euler keys (settings.forms.euler off) no
// output figures.
ContactFigures measure_contacts(const Clip& target, const Clip& fitted, const ContactPlan& plan,
                                const ReduceSettings& settings);

}  // namespace keyfit
