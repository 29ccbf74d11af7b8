#include "settings_file.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "keyfit/io/file.h"
#include "tolerance_rules.h"

namespace keyfit::cli {
namespace {

// The option's value as the command line spells it; an error for a wrong type.
Result<std::vector<std::string>> words_of(const nlohmann::ordered_json& value, bool flag) {
  if (flag) {
    if (!value.is_boolean()) return Error{"expected true or false (it is a flag)"};
    return std::vector<std::string>{};
  }
  if (value.is_string()) return std::vector<std::string>{value.get<std::string>()};
  if (value.is_number()) return std::vector<std::string>{value.dump()};
  return Error{fmt::format("expected a number or a string, got {}", value.dump())};
}

// The --tolerance-for words of a "tolerance-for" value (a word or a list of words) or of
// "joints" ({"PATTERN": {"KEY": VALUE, ...}, ...}), each checked as the option checks it.
Result<std::vector<std::string>> rule_words(const nlohmann::ordered_json& value, bool joints) {
  std::vector<std::string> words;
  if (joints) {
    if (!value.is_object()) {
      return Error{"expected an object of patterns, e.g. {\"*Foot*\": {\"rotation\": 0.25}}"};
    }
    for (const auto& [pattern, bounds] : value.items()) {
      if (!bounds.is_object() || bounds.empty()) {
        return Error{
            fmt::format("\"{}\": expected an object of tolerances, e.g. "
                        "{{\"rotation\": 0.25}}, got {}",
                        pattern, bounds.dump())};
      }
      std::vector<std::string> pairs;
      for (const auto& [key, number] : bounds.items()) {
        if (!number.is_number()) {
          return Error{fmt::format("\"{}\": \"{}\": expected a number, got {}", pattern, key,
                                   number.dump())};
        }
        pairs.push_back(fmt::format("{}={}", key, number.dump()));
      }
      words.push_back(tolerance_rule_word(pattern, fmt::format("{}", fmt::join(pairs, ","))));
    }
  } else if (value.is_string()) {
    words.push_back(value.get<std::string>());
  } else if (value.is_array() && std::all_of(value.begin(), value.end(),
                                             [](const auto& word) { return word.is_string(); })) {
    for (const auto& word : value) words.push_back(word.get<std::string>());
  } else {
    return Error{fmt::format(
        "expected a rule or a list of rules (\"PATTERN:KEY=VALUE,...\"), got {}", value.dump())};
  }
  for (const std::string& word : words) {
    if (Result<JointBoundsRule> rule = parse_tolerance_rule(word); !rule) return rule.error();
  }
  return words;
}

}  // namespace

void set_option(OptionValues& options, const std::string& name, std::vector<std::string> values) {
  if (name != kToleranceRules) {
    options[name] = std::move(values);
    return;
  }
  std::vector<std::string>& rules = options[name];
  rules.insert(rules.end(), values.begin(), values.end());
}

Result<OptionValues> apply_settings_file(const std::filesystem::path& path,
                                         const SettableOptions& settable, OptionValues base) {
  Result<std::string> text = read_text_file(path, 1 << 20);
  if (!text) return text.error();
  // In the file's order: where two rules match one joint, the later one wins.
  const nlohmann::ordered_json document = nlohmann::ordered_json::parse(*text, nullptr, false);
  if (document.is_discarded() || !document.is_object()) {
    return Error{fmt::format("{}: a settings file is a JSON object of option names and values",
                             path.string())};
  }
  for (const auto& [key, value] : document.items()) {
    if ((key == "joints" || key == kToleranceRules) &&
        settable.contains(std::string(kToleranceRules))) {
      Result<std::vector<std::string>> words = rule_words(value, key == "joints");
      if (!words) {
        return Error{fmt::format("{}: \"{}\": {}", path.string(), key, words.error().message)};
      }
      set_option(base, std::string(kToleranceRules), std::move(*words));
      continue;
    }
    const auto known = settable.find(key);
    if (known == settable.end()) {
      return Error{
          fmt::format("{}: \"{}\" is not an option a settings file can set", path.string(), key)};
    }
    Result<std::vector<std::string>> words = words_of(value, known->second);
    if (!words)
      return Error{fmt::format("{}: \"{}\": {}", path.string(), key, words.error().message)};
    if (known->second && !value.get<bool>()) {
      base.erase(key);
      continue;
    }
    // A file named in a settings file is found beside it, wherever the command runs.
    if (key == "skeleton" && std::filesystem::path(words->front()).is_relative()) {
      words->front() = (path.parent_path() / words->front()).string();
    }
    base[key] = *words;
  }
  return base;
}

std::optional<std::filesystem::path> settings_file_beside(const std::filesystem::path& input) {
  const std::filesystem::path folder = input.parent_path();
  std::error_code ec;
  for (const std::filesystem::path& candidate :
       {folder / (input.stem().string() + ".keyfit-settings.json"),
        folder / "keyfit-settings.json"}) {
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

std::vector<std::string> option_words(const OptionValues& values) {
  std::vector<std::string> words;
  for (const auto& [name, given] : values) {
    if (given.empty()) words.push_back("--" + name);  // a flag
    // An option per value: a repeatable option takes one value each time.
    for (const std::string& value : given) {
      words.push_back("--" + name);
      words.push_back(value);
    }
  }
  return words;
}

}  // namespace keyfit::cli
