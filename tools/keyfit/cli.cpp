#include "cli.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "keyfit/io/format_registry.h"

namespace keyfit::cli {

int report_failure(const Error& error) {
  fmt::print(stderr, "keyfit: error: {}\n", error.message);
  return kExitFailure;
}

void report_warnings(const Clip& clip) {
  for (const std::string& warning : clip.warnings) {
    fmt::print(stderr, "keyfit: warning: {}\n", warning);
  }
}

int report_usage_error(std::string_view message, std::string_view command) {
  fmt::print(stderr, "keyfit: error: {}\n", message);
  if (command.empty()) {
    fmt::print(stderr, "Run 'keyfit --help' for usage.\n");
  } else {
    fmt::print(stderr, "Run 'keyfit {} --help' for usage.\n", command);
  }
  return kExitUsage;
}

std::string unknown_clip_format(const std::filesystem::path& path, std::string_view role) {
  const FormatRegistry& registry = builtin_formats();
  const bool input = role == "input";
  if (input ? registry.clip_reader(path) : registry.dense_writer(path)) return {};
  return fmt::format(
      "unknown {} format '{}'; expected {}", role, path.extension().string(),
      input ? registry.clip_reader_extensions() : registry.dense_writer_extensions());
}

std::string output_overwrites_input(const std::filesystem::path& input,
                                    const std::filesystem::path& output) {
  std::error_code ec;
  const bool same_file =
      std::filesystem::exists(output, ec) && std::filesystem::equivalent(input, output, ec) && !ec;
  const bool same_path =
      std::filesystem::weakly_canonical(input, ec) == std::filesystem::weakly_canonical(output, ec);
  if (same_file || same_path) {
    return fmt::format("output {} is the input file; keyfit never overwrites its input",
                       output.string());
  }
  return {};
}

void add_input_options(CLI::App& command, InputOptions& options) {
  const FormatRegistry& registry = builtin_formats();
  options.skeleton_option =
      command
          .add_option("--skeleton", options.skeleton,
                      fmt::format("Skeleton file ({}) of an input that has none inside (.amc); "
                                  "default: the file of the input's stem beside it",
                                  registry.skeleton_reader_extensions()))
          ->type_name("FILE.asf");
  options.fps_option =
      command
          .add_option("--fps", options.fps,
                      "Frame rate of an input that stores none (.amc), in frames a second; "
                      "written into the outputs [120, as CMU captured]")
          ->type_name("HZ")
          ->check(CLI::Validator(
              [](std::string& text) -> std::string {
                double value = 0;
                if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) ||
                    !(value > 0) || !std::isfinite(1.0 / value)) {
                  return "expected a positive number of frames a second, got " + text;
                }
                return {};
              },
              "HZ"));
}

std::string refuse_input_options(const std::filesystem::path& input, const InputOptions& options) {
  const FormatRegistry& registry = builtin_formats();
  const FormatDescriptor* format = registry.clip_reader(input);
  if (!format) return {};  // unknown_clip_format says so
  if (options.fps_option->count() > 0 && !format->takes.fps) {
    return fmt::format(
        "--fps applies to {} input, which stores no frame rate; {} is {}, which stores its own",
        registry.clip_reader_extensions([](const FormatDescriptor& f) { return f.takes.fps; }),
        input.string(), format->name);
  }
  if (options.skeleton_option->count() > 0) {
    if (!format->takes.skeleton) {
      return fmt::format(
          "--skeleton applies to {} input, which has no skeleton inside; {} is {}, which has its "
          "own",
          registry.clip_reader_extensions(
              [](const FormatDescriptor& f) { return f.takes.skeleton; }),
          input.string(), format->name);
    }
    if (!registry.skeleton_reader(options.skeleton)) {
      return fmt::format("--skeleton {}: unknown skeleton format '{}'; expected a {} file",
                         options.skeleton,
                         std::filesystem::path(options.skeleton).extension().string(),
                         registry.skeleton_reader_extensions());
    }
  }
  return {};
}

ReadOptions read_options(const InputOptions& options) {
  ReadOptions read;
  if (options.skeleton_option->count() > 0) read.skeleton = options.skeleton;
  if (options.fps_option->count() > 0) read.fps = options.fps;
  return read;
}

CLI::Option* add_length_unit_option(CLI::App& command, std::string& unit) {
  unit = "auto";
  return command
      .add_option("--length-unit", unit,
                  "What the input's lengths are: m, cm, mm, in or ft. auto (the default) takes "
                  "the unit the file declares, otherwise guesses it from the figure's standing "
                  "height. Outputs in fixed units (glTF: metres) are scaled by it; tolerances "
                  "stay in the input's units")
      ->check(CLI::IsMember({"m", "cm", "mm", "in", "ft", "auto"}))
      ->default_str("auto");
}

ResolvedUnit apply_length_unit(Clip& clip, std::string_view unit) {
  const std::optional<LengthUnit> given = unit == "auto" ? std::nullopt : length_unit_named(unit);
  const ResolvedUnit resolved = resolve_length_unit(clip, given);
  clip.length_unit = resolved.unit;
  return resolved;
}

}  // namespace keyfit::cli
