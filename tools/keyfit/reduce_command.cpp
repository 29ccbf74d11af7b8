// keyfit reduce IN -o OUT [-o OUT ...] --method paper: fit key frames to every channel.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>

#include "cli.h"
#include "keyfit/fit/paper.h"
#include "keyfit/io/file.h"
#include "keyfit/io/formats.h"
#include "keyfit/io/keys_json.h"
#include "keyfit/metrics.h"
#include "keyfit/rotation.h"

namespace keyfit::cli {
namespace {

enum class OutputKind { keys_json, clip };

struct ReduceOptions {
  std::string input;
  std::vector<std::string> outputs;
  std::string method = "paper";
  PaperOptions paper;
  bool direct_evaluation = false;
  bool quiet = false;
};

Result<OutputKind> output_kind(const std::string& output) {
  std::string extension = std::filesystem::path(output).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".json") return OutputKind::keys_json;
  if (clip_format_of(output)) return OutputKind::clip;
  return Error{fmt::format("unknown output format '{}' for {}; expected .json (keys) or .bvh",
                           std::filesystem::path(output).extension().string(), output)};
}

void print_summary(const Clip& clip, const KeyedClip& keyed, const ClipError& error,
                   const std::vector<PaperChannelFit>& fits, double seconds, bool quiet) {
  const double samples = static_cast<double>(clip.channel_count()) * clip.frame_count;
  if (!quiet) {
    std::size_t width = 7;
    for (int c = 0; c < clip.channel_count(); ++c) {
      width = std::max(width, clip.channel_label(c).size());
    }
    fmt::print("{:<{}}  {:>7}  {:>5}  {:>5}  {:>11}  {:>11}\n", "channel", width, "initial", "keys",
               "iter", "rms", "max");
    for (int c = 0; c < clip.channel_count(); ++c) {
      fmt::print("{:<{}}  {:>7}  {:>5}  {:>5}  {:>11.5g}  {:>11.5g}\n", clip.channel_label(c),
                 width, fits[c].initial_keys, keyed.channels[c].keys.size(), fits[c].iterations,
                 error.channels[c].rms, error.channels[c].max);
    }
    fmt::print("\n");
  }
  int initial = 0;
  for (const PaperChannelFit& fit : fits) initial += fit.initial_keys;
  const int keys = keyed.key_count();
  fmt::print("channels:      {} ({} frames, {} samples)\n", clip.channel_count(), clip.frame_count,
             samples);
  fmt::print("initial keys:  {} ({:.2f}% of samples)\n", initial, 100.0 * initial / samples);
  fmt::print("keys:          {} ({:.2f}% of samples)\n", keys, 100.0 * keys / samples);
  for (const auto& [name, kind, unit] : {std::tuple{"rotation", &error.rotation, "deg"},
                                         std::tuple{"translation", &error.translation, "units"}}) {
    if (kind->channels == 0) continue;
    fmt::print("{:<14} rms {:.5g} {}, max {:.5g} {} ({} channels)\n", std::string(name) + ":",
               kind->rms, unit, kind->max, unit, kind->channels);
  }
  fmt::print("time:          {:.3f} s\n", seconds);
}

int run_reduce(ReduceOptions options) {
  std::vector<OutputKind> kinds;
  std::set<std::string> seen;
  for (const std::string& output : options.outputs) {
    Result<OutputKind> kind = output_kind(output);
    if (!kind) return report_usage_error(kind.error().message, "reduce");
    if (std::string refusal = output_overwrites_input(options.input, output); !refusal.empty()) {
      return report_usage_error(refusal, "reduce");
    }
    if (!seen.insert(std::filesystem::weakly_canonical(output).string()).second) {
      return report_usage_error(fmt::format("output {} is given twice", output), "reduce");
    }
    kinds.push_back(*kind);
  }
  if (!clip_format_of(options.input)) {
    return report_usage_error(
        fmt::format("unknown input format '{}'; expected .bvh",
                    std::filesystem::path(options.input).extension().string()),
        "reduce");
  }
  Result<Clip> read = read_clip(options.input);
  if (!read) return report_failure(read.error());
  Clip clip = std::move(read.value());
  unwrap_rotations(clip);  // fitting always sees continuous angles

  const auto start = std::chrono::steady_clock::now();
  options.paper.fast = !options.direct_evaluation;
  PaperClipFit fit = reduce_paper(clip, options.paper);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fit.keyed.source = std::filesystem::path(options.input).filename().string();

  const Clip fitted = sample_keyed_clip(fit.keyed);
  const ClipError error = clip_error(clip, fitted);
  print_summary(clip, fit.keyed, error, fit.channels, seconds, options.quiet);

  for (std::size_t i = 0; i < options.outputs.size(); ++i) {
    const std::string& output = options.outputs[i];
    const Status written = kinds[i] == OutputKind::keys_json
                               ? write_file_atomically(output, keys_json::format(fit.keyed))
                               : write_clip(fitted, output);
    if (!written) return report_failure(written.error());
    fmt::print("wrote {}\n", output);
  }
  return kExitSuccess;
}

}  // namespace

Command add_reduce_command(CLI::App& app) {
  auto options = std::make_shared<ReduceOptions>();
  CLI::App* command = app.add_subcommand(
      "reduce", "Fit key frames with tangents to every channel, removing jitter.");
  command->add_option("IN", options->input, "Input capture file (.bvh)")->required();
  command
      ->add_option("-o,--output", options->outputs,
                   "Output file, format by extension: .json writes the keys, .bvh the fitted "
                   "curves at every original frame; may be given more than once")
      ->required()
      ->allow_extra_args(false);
  command->add_option("--method", options->method, "Fitting method")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper"}));
  PaperOptions& paper = options->paper;
  auto* group = command->add_option_group("paper method (Önder et al. 2006)");
  group
      ->add_option_function<std::string>(
          "--smoothing",
          [&paper](const std::string& text) {
            if (text != "auto") paper.initial.smoothing_frames = std::stod(text);
          },
          "Gaussian deviation, in frames, of the derivative estimates that place the initial "
          "keys (0 = raw differences), or auto: chosen from the jitter level [auto]")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            if (text == "auto") return {};
            double value = 0;
            if (!CLI::detail::lexical_cast(text, value) || !(value >= 0 && value <= 1000)) {
              return "expected auto or a number of frames from 0 to 1000, got " + text;
            }
            return {};
          },
          "auto|FRAMES"));
  group
      ->add_option("--hysteresis", paper.initial.hysteresis,
                   "Noise deviations a derivative must swing through to count as a sign change")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  group
      ->add_option("--frame-step", paper.frame_step,
                   "Initial search step of key frames, in frames; 0 = automatic")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  group
      ->add_option("--value-step", paper.value_step,
                   "Initial search step of key values, in channel units; 0 = automatic")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  group
      ->add_option("--tangent-frame-step", paper.tangent_frame_step,
                   "Initial search step of tangents' frame part; 0 = automatic")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  group
      ->add_option("--tangent-value-step", paper.tangent_value_step,
                   "Initial search step of tangents' value part; 0 = automatic")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  group
      ->add_option("--accuracy", paper.accuracy,
                   "Stop when the frame step is below this many frames")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 1e6));
  group->add_option("--max-iterations", paper.max_iterations, "Most search iterations")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  group
      ->add_option("--refine-below", paper.refine_below,
                   "Halve the steps after an iteration that lowers the error by less than this "
                   "fraction")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  group
      ->add_option("--subdivision-tolerance", paper.subdivision_tolerance,
                   "Bezier subdivision stops when a piece is linear to within this many frames")
      ->capture_default_str()
      ->check(CLI::Range(1e-12, 1.0));
  group->add_flag("--direct-evaluation", options->direct_evaluation,
                  "Evaluate all 6561 candidates of a segment one by one (slow; same result)");
  command->add_option("--threads", paper.threads, "Channels fitted at once; 0 = one per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  command->add_flag("-q,--quiet", options->quiet, "Print the summary without the channel table");
  return {command, [options] { return run_reduce(*options); }};
}

}  // namespace keyfit::cli
