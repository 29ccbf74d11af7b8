#include "settings_file.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "keyfit/io/file.h"

namespace keyfit::cli {
namespace {

// The option's value as the command line spells it; an error for a wrong type.
Result<std::vector<std::string>> words_of(const nlohmann::json& value, bool flag) {
  if (flag) {
    if (!value.is_boolean()) return Error{"expected true or false (it is a flag)"};
    return std::vector<std::string>{};
  }
  if (value.is_string()) return std::vector<std::string>{value.get<std::string>()};
  if (value.is_number()) return std::vector<std::string>{value.dump()};
  return Error{fmt::format("expected a number or a string, got {}", value.dump())};
}

}  // namespace

Result<OptionValues> apply_settings_file(const std::filesystem::path& path,
                                         const SettableOptions& settable, OptionValues base) {
  Result<std::string> text = read_text_file(path, 1 << 20);
  if (!text) return text.error();
  const nlohmann::json document = nlohmann::json::parse(*text, nullptr, false);
  if (document.is_discarded() || !document.is_object()) {
    return Error{fmt::format("{}: a settings file is a JSON object of option names and values",
                             path.string())};
  }
  for (const auto& [key, value] : document.items()) {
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
    words.push_back("--" + name);
    words.insert(words.end(), given.begin(), given.end());
  }
  return words;
}

}  // namespace keyfit::cli
