// Shared pieces of the keyfit program: each command registers itself on the CLI11 app and
// returns the process exit status when run.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "keyfit/result.h"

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

// Prints "keyfit: error: MESSAGE" to standard error and returns kExitFailure.
int report_failure(const Error& error);
// Prints "keyfit: error: MESSAGE" and a hint to standard error and returns kExitUsage.
int report_usage_error(std::string_view message, std::string_view command);

// A usage error message when `path`, the command's "input" (read as a clip) or "output"
// (written as a dense clip), has no extension of a format that can; empty when it has.
std::string unknown_clip_format(const std::filesystem::path& path, std::string_view role);

// A usage error message when `output` would overwrite `input` (same path, or the same file
// through another name); empty when writing is allowed.
std::string output_overwrites_input(const std::filesystem::path& input,
                                    const std::filesystem::path& output);

}  // namespace keyfit::cli
