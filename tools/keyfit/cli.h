// Shared pieces of the keyfit program: each command registers itself on the CLI11 app and
// returns the process exit status when run.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "keyfit/clip.h"
#include "keyfit/io/format_registry.h"
#include "keyfit/result.h"
#include "keyfit/units.h"

namespace keyfit::cli {

// Exit statuses, a contract scripts rely on.
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;  // failed input or output
inline constexpr int kExitUsage = 2;    // the command line is wrong

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_info_command(CLI::App& app);
Command add_convert_command(CLI::App& app);
Command add_sample_command(CLI::App& app);
Command add_reduce_command(CLI::App& app);
Command add_compare_command(CLI::App& app);

// Prints "keyfit: error: MESSAGE" to standard error and returns kExitFailure.
int report_failure(const Error& error);
// Prints what the reader repaired or ignored (Clip::warnings) to standard error, one
// "keyfit: warning: MESSAGE" line each (each message names the file).
void report_warnings(const Clip& clip);
// Prints "keyfit: error: MESSAGE" and a hint to standard error and returns kExitUsage.
int report_usage_error(std::string_view message, std::string_view command);

// A usage error message when `path`, the command's "input" (read as a clip) or "output"
// (written as a dense clip), has no extension of a format that can; empty when it has.
std::string unknown_clip_format(const std::filesystem::path& path, std::string_view role);

// A usage error message when `output` would overwrite `input` (same path, or the same file
// through another name); empty when writing is allowed.
std::string output_overwrites_input(const std::filesystem::path& input,
                                    const std::filesystem::path& output);

// --skeleton FILE.asf and --fps HZ, for an input that stores neither (.amc): its skeleton file
// (default: the .asf of the same stem beside it) and its frame rate (default 120).
struct InputOptions {
  std::string skeleton;
  double fps = 0.0;
  CLI::Option* skeleton_option = nullptr;
  CLI::Option* fps_option = nullptr;
};
void add_input_options(CLI::App& command, InputOptions& options);
// The usage error of those options with `input`, empty when none: given to a format that does
// not take them ("--fps applies to .amc input, which stores no frame rate; walk.bvh is BVH, which
// stores its own"), or a skeleton file of no skeleton format.
std::string refuse_input_options(const std::filesystem::path& input, const InputOptions& options);
ReadOptions read_options(const InputOptions& options);

// --length-unit m|cm|mm|in|ft|auto: what the input's lengths are, stored in `unit` ("auto"
// unless given). Outputs with fixed units (glTF is in metres) scale by it; tolerances stay in
// the input's units.
CLI::Option* add_length_unit_option(CLI::App& command, std::string& unit);
// The unit of `clip` by the option's value (resolve_length_unit: given, else declared by the
// file, else guessed from the standing height), stored in clip.length_unit. Commands print it
// when they succeed, as one line: "length unit: in (guessed: the figure stands 26.1 in, 0.66 m)".
ResolvedUnit apply_length_unit(Clip& clip, std::string_view unit);

}  // namespace keyfit::cli
