#include "keyfit/joint_bounds.h"

#include <fmt/format.h>

#include <algorithm>

#include "name_pattern.h"

namespace keyfit {

ResolvedBound bound_for(const ReduceSettings& settings, std::string_view name,
                        std::optional<double> Bounds::*field) {
  const std::vector<JointBoundsRule>& rules = settings.joint_bounds;
  for (int i = static_cast<int>(rules.size()) - 1; i >= 0; --i) {
    const std::optional<double>& value = rules[i].bounds.*field;
    if (value && name_matches(rules[i].pattern, name)) return {value, i};
  }
  return {settings.bounds.*field, -1};
}

ResolvedBound contact_bound_for(const ReduceSettings& settings, std::string_view name) {
  const std::vector<JointBoundsRule>& rules = settings.joint_bounds;
  for (int i = static_cast<int>(rules.size()) - 1; i >= 0; --i) {
    const std::optional<double>& value = rules[i].contact_tolerance;
    if (value && name_matches(rules[i].pattern, name)) return {value, i};
  }
  return {settings.contacts.tolerance, -1};
}

double contact_tolerance_for(const ReduceSettings& settings, const Skeleton& skeleton, int joint) {
  const ResolvedBound bound = contact_bound_for(settings, skeleton.joints[joint].name);
  return bound.value ? *bound.value : settings.contacts.tolerance_for(skeleton);
}

Status check_joint_bounds(const ReduceSettings& settings, const Clip& clip) {
  for (std::size_t i = 0; i < settings.joint_bounds.size(); ++i) {
    const std::string& pattern = settings.joint_bounds[i].pattern;
    const auto matches = [&](const std::string& name) { return name_matches(pattern, name); };
    const bool joint = std::any_of(clip.skeleton.joints.begin(), clip.skeleton.joints.end(),
                                   [&](const Joint& j) { return matches(j.name); });
    const bool marker = std::any_of(clip.markers.names.begin(), clip.markers.names.end(), matches);
    if (!joint && !marker) {
      return Error{
          fmt::format("joint_bounds[{}] (\"{}\"): the pattern matches no joint and no "
                      "marker of the clip",
                      i, pattern)};
    }
  }
  return {};
}

std::string_view tolerance_source_name(ToleranceSource source) {
  switch (source) {
    case ToleranceSource::none:
      return "none";
    case ToleranceSource::automatic:
      return "automatic";
    case ToleranceSource::given:
      return "given";
    case ToleranceSource::joint:
      return "joint";
  }
  return "?";
}

}  // namespace keyfit
