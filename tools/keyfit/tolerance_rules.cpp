#include "tolerance_rules.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace keyfit::cli {
namespace {

constexpr std::string_view kKeys = "rotation, translation, joint, marker or contact";

// Where KEY's value goes in the rule; null for an unknown key.
std::optional<double>* field_of(JointBoundsRule& rule, std::string_view key) {
  if (key == "rotation") return &rule.bounds.rotation;
  if (key == "translation") return &rule.bounds.translation;
  if (key == "joint") return &rule.bounds.joint;
  if (key == "marker") return &rule.bounds.marker;
  if (key == "contact") return &rule.contact_tolerance;
  return nullptr;
}

Result<double> positive_number(std::string_view text) {
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value) ||
      !(value > 0)) {
    return Error{fmt::format("expected a positive number, got '{}'", text)};
  }
  return value;
}

// One KEY=VALUE of the list into `rule`.
Status set_value(JointBoundsRule& rule, std::string_view setting) {
  const std::size_t equals = setting.find('=');
  if (equals == std::string_view::npos) {
    return Error{fmt::format("'{}' is not KEY=VALUE (keys: {})", setting, kKeys)};
  }
  const std::string_view key = setting.substr(0, equals);
  std::optional<double>* field = field_of(rule, key);
  if (!field) return Error{fmt::format("unknown key '{}'; expected {}", key, kKeys)};
  if (field->has_value()) return Error{fmt::format("'{}' is given twice", key)};
  Result<double> value = positive_number(setting.substr(equals + 1));
  if (!value) return Error{fmt::format("{}: {}", key, value.error().message)};
  *field = *value;
  return {};
}

}  // namespace

Result<JointBoundsRule> parse_tolerance_rule(std::string_view text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0) {
    return Error{fmt::format(
        "'{}' is not PATTERN:KEY=VALUE,... (for example '*Foot*:rotation=0.25')", text)};
  }
  JointBoundsRule rule;
  rule.pattern = std::string(text.substr(0, colon));
  std::string_view rest = text.substr(colon + 1);
  if (rest.empty()) return Error{fmt::format("'{}' sets no tolerance (keys: {})", text, kKeys)};
  while (true) {
    const std::size_t comma = rest.find(',');
    if (Status set = set_value(rule, rest.substr(0, comma)); !set) {
      return Error{fmt::format("'{}': {}", text, set.error().message)};
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return rule;
}

std::string tolerance_rule_word(std::string_view pattern, std::string_view values) {
  return fmt::format("{}:{}", pattern, values);
}

}  // namespace keyfit::cli
