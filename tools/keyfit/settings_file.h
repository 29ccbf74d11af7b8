// Settings files of `keyfit reduce` batches: a JSON object whose keys are the command's option
// names without their dashes and whose values are the options' values, e.g.
//
//   {"rotation-tolerance": 0.5, "method": "paper", "despike": true}
//
// A flag takes true or false; every other value is a number or a string. A relative
// "skeleton" path is relative to the settings file's folder. Per-joint tolerances
// (--tolerance-for) take a word or a list of words, or an object of patterns:
//
//   {"joints": {"*Foot*": {"rotation": 0.25}, "Hips": {"translation": 0.2}}}
//
// and add to the rules already given rather than replacing them. docs/batch.md.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/result.h"

namespace keyfit::cli {

// Option values by name without dashes: {"rotation-tolerance": {"0.5"}}; a flag given has no
// values. Ordered, so that the worker's command line does not depend on how it was built.
using OptionValues = std::map<std::string, std::vector<std::string>>;

// The options a settings file may set: name (no dashes) -> whether it is a flag.
using SettableOptions = std::map<std::string, bool>;

// `base` overlaid by the settings file at `path`: each key replaces the option's value, and a
// flag set to false removes it. An unreadable file, bad JSON, an unknown key or a value of the
// wrong type is an error naming the file and the key.
Result<OptionValues> apply_settings_file(const std::filesystem::path& path,
                                         const SettableOptions& settable, OptionValues base);

// The settings file of `input`, if one sits beside it: "<stem>.keyfit-settings.json" (walk.bvh:
// walk.keyfit-settings.json), else "keyfit-settings.json" in its folder.
std::optional<std::filesystem::path> settings_file_beside(const std::filesystem::path& input);

// The option that adds its values to those given before instead of replacing them.
inline constexpr std::string_view kToleranceRules = "tolerance-for";

// Sets option `name` in `options` to `values`, or for kToleranceRules adds them after those
// already there (the later rules win).
void set_option(OptionValues& options, const std::string& name, std::vector<std::string> values);

// The command-line words of `values`: {"--name", "value", "--name", "value", ..., "--flag"}.
std::vector<std::string> option_words(const OptionValues& values);

}  // namespace keyfit::cli
