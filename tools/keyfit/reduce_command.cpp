// keyfit reduce IN -o OUT [-o OUT ...] [--method default|paper]: fit key frames to every
// channel.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>

#include "cli.h"
#include "keyfit/fit/paper.h"
#include "keyfit/fit/tolerance_fit.h"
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
  std::string method = "default";
  PaperOptions paper;
  ToleranceOptions tolerance;
  std::string keys = "channel";
  std::string curve = "weighted";
  bool direct_evaluation = false;
  bool quiet = false;
  // Options that only one method reads, to refuse them with the other.
  std::vector<const CLI::Option*> default_only;
  std::vector<const CLI::Option*> paper_only;
  const CLI::Option* lowpass = nullptr;
  const CLI::Option* lowpass_order = nullptr;
};

// The first option of `given` that was on the command line; null if none.
const CLI::Option* first_given(const std::vector<const CLI::Option*>& given) {
  for (const CLI::Option* option : given) {
    if (option->count() > 0) return option;
  }
  return nullptr;
}

Result<OutputKind> output_kind(const std::string& output) {
  std::string extension = std::filesystem::path(output).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".json") return OutputKind::keys_json;
  if (clip_format_of(output)) return OutputKind::clip;
  return Error{fmt::format("unknown output format '{}' for {}; expected .json (keys) or .bvh",
                           std::filesystem::path(output).extension().string(), output)};
}

// What a method produced, in a form the summary and the writers share.
struct Reduction {
  KeyedClip keyed;
  Clip target;                       // what the curves were fitted to and are measured against
  std::vector<std::string> columns;  // extra per-channel columns
  std::vector<std::vector<std::string>> cells;  // per channel, one per column
  std::vector<std::string> notes;               // extra summary lines
};

Reduction run_paper(const Clip& clip, const ReduceOptions& options) {
  PaperOptions paper = options.paper;
  paper.fast = !options.direct_evaluation;
  PaperClipFit fit = reduce_paper(clip, paper);
  Reduction reduction{std::move(fit.keyed), clip, {"initial", "iter"}, {}, {}};
  int initial = 0;
  for (const PaperChannelFit& channel : fit.channels) {
    reduction.cells.push_back(
        {fmt::format("{}", channel.initial_keys), fmt::format("{}", channel.iterations)});
    initial += channel.initial_keys;
  }
  const double samples = static_cast<double>(clip.channel_count()) * clip.frame_count;
  reduction.notes.push_back(
      fmt::format("initial keys:  {} ({:.2f}% of samples)", initial, 100.0 * initial / samples));
  int most = 0;
  long long iterations = 0;
  for (const PaperChannelFit& channel : fit.channels) {
    most = std::max(most, channel.iterations);
    iterations += channel.iterations;
  }
  reduction.notes.push_back(
      fmt::format("iterations:    {:.1f} per channel on average, {} at most",
                  fit.channels.empty()
                      ? 0.0
                      : static_cast<double>(iterations) / static_cast<double>(fit.channels.size()),
                  most));
  return reduction;
}

Result<Reduction> run_default(const Clip& clip, const ReduceOptions& options) {
  ToleranceOptions settings = options.tolerance;
  // The option checks admit only these names.
  settings.keys = key_sharing_named(options.keys).value_or(KeySharing::channel);
  settings.curve = curve_model_named(options.curve).value_or(CurveModel::weighted);
  settings.threads = options.paper.threads;
  Result<ToleranceFit> fit = reduce_to_tolerance(clip, settings);
  if (!fit) return fit.error();
  Reduction reduction{
      std::move(fit->keyed), std::move(fit->target), {"jitter", "tolerance"}, {}, {}};
  int despiked = 0;
  for (const ToleranceChannelReport& channel : fit->channels) {
    reduction.cells.push_back(
        {fmt::format("{:.4g}", channel.jitter), fmt::format("{:.4g}", channel.tolerance)});
    despiked += channel.despiked;
  }
  if (settings.despike)
    reduction.notes.push_back(fmt::format("despiked:      {} samples", despiked));
  if (settings.joint_tolerance) {
    reduction.notes.push_back(fmt::format("joint error:   max {:.5g} units (tolerance {:g})",
                                          fit->max_joint_error, *settings.joint_tolerance));
  }
  return reduction;
}

void print_summary(const Reduction& reduction, const ClipError& error, double seconds, bool quiet) {
  const Clip& clip = reduction.target;
  const KeyedClip& keyed = reduction.keyed;
  const double samples = static_cast<double>(clip.channel_count()) * clip.frame_count;
  if (!quiet) {
    std::size_t width = 7;
    for (int c = 0; c < clip.channel_count(); ++c) {
      width = std::max(width, clip.channel_label(c).size());
    }
    fmt::print("{:<{}}", "channel", width);
    for (const std::string& column : reduction.columns) fmt::print("  {:>9}", column);
    fmt::print("  {:>5}  {:>11}  {:>11}\n", "keys", "rms", "max");
    for (int c = 0; c < clip.channel_count(); ++c) {
      fmt::print("{:<{}}", clip.channel_label(c), width);
      for (const std::string& cell : reduction.cells[c]) fmt::print("  {:>9}", cell);
      fmt::print("  {:>5}  {:>11.5g}  {:>11.5g}\n", keyed.channels[c].keys.size(),
                 error.channels[c].rms, error.channels[c].max);
    }
    fmt::print("\n");
  }
  const int keys = keyed.key_count();
  fmt::print("channels:      {} ({} frames, {} samples)\n", clip.channel_count(), clip.frame_count,
             samples);
  for (const std::string& note : reduction.notes) {
    if (note.starts_with("initial")) fmt::print("{}\n", note);
  }
  fmt::print("keys:          {} ({:.2f}% of samples)\n", keys, 100.0 * keys / samples);
  for (const auto& [name, kind, unit] : {std::tuple{"rotation", &error.rotation, "deg"},
                                         std::tuple{"translation", &error.translation, "units"}}) {
    if (kind->channels == 0) continue;
    fmt::print("{:<14} rms {:.5g} {}, max {:.5g} {} ({} channels)\n", std::string(name) + ":",
               kind->rms, unit, kind->max, unit, kind->channels);
  }
  for (const std::string& note : reduction.notes) {
    if (!note.starts_with("initial")) fmt::print("{}\n", note);
  }
  fmt::print("time:          {:.3f} s\n", seconds);
}

int run_reduce(ReduceOptions options) {
  // An option the chosen method does not read is a mistake to report, not to ignore.
  const bool paper_method = options.method == "paper";
  if (const CLI::Option* stray =
          first_given(paper_method ? options.default_only : options.paper_only)) {
    return report_usage_error(
        fmt::format("{} applies to {}, not to --method {}", stray->get_name(),
                    paper_method ? "the default method" : "--method paper", options.method),
        "reduce");
  }
  if (options.lowpass_order->count() > 0 && options.lowpass->count() == 0) {
    return report_usage_error("--lowpass-order needs --lowpass HZ", "reduce");
  }
  std::vector<OutputKind> kinds;
  std::set<std::string> seen;
  for (const std::string& output : options.outputs) {
    Result<OutputKind> kind = output_kind(output);
    if (!kind) return report_usage_error(kind.error().message, "reduce");
    if (std::string refusal = output_overwrites_input(options.input, output); !refusal.empty()) {
      return report_usage_error(refusal, "reduce");
    }
    // absolute() first: weakly_canonical leaves "k.json" relative but makes "./k.json" absolute.
    const std::filesystem::path where =
        std::filesystem::weakly_canonical(std::filesystem::absolute(output));
    if (!seen.insert(where.string()).second) {
      return report_usage_error(fmt::format("output {} is given twice", output), "reduce");
    }
    kinds.push_back(*kind);
  }
  if (std::string unknown = unknown_clip_format(options.input, "input"); !unknown.empty()) {
    return report_usage_error(unknown, "reduce");
  }
  Result<Clip> read = read_clip(options.input);
  if (!read) return report_failure(read.error());
  Clip clip = std::move(read.value());
  unwrap_rotations(clip);  // fitting always sees continuous angles

  // Outputs that cannot be placed fail the run now, before the fit, and before any is written.
  for (const std::string& output : options.outputs) {
    const std::filesystem::path path(output);
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec)) {
      return report_failure(Error{fmt::format("{}: cannot create output: folder {} does not exist",
                                              output, folder.string())});
    }
    if (std::filesystem::is_directory(path, ec)) {
      return report_failure(Error{fmt::format("{}: cannot create output: is a folder", output)});
    }
  }

  const auto start = std::chrono::steady_clock::now();
  Reduction reduction;
  if (options.method == "paper") {
    reduction = run_paper(clip, options);
  } else {
    Result<Reduction> done = run_default(clip, options);
    if (!done)
      return report_failure(Error{fmt::format("{}: {}", options.input, done.error().message)});
    reduction = std::move(done.value());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reduction.keyed.source = std::filesystem::path(options.input).filename().string();

  const Clip fitted = sample_keyed_clip(reduction.keyed);
  const ClipError error = clip_error(reduction.target, fitted);
  print_summary(reduction, error, seconds, options.quiet);
  const KeyedClip& keyed = reduction.keyed;

  for (std::size_t i = 0; i < options.outputs.size(); ++i) {
    const std::string& output = options.outputs[i];
    const Status written = kinds[i] == OutputKind::keys_json
                               ? write_file_atomically(output, keys_json::format(keyed))
                               : write_clip(fitted, output);
    if (!written) {
      // A failed run leaves no outputs: remove the ones this run already wrote.
      for (std::size_t done = 0; done < i; ++done) {
        std::error_code ec;
        std::filesystem::remove(options.outputs[done], ec);
      }
      return report_failure(written.error());
    }
  }
  for (const std::string& output : options.outputs) fmt::print("wrote {}\n", output);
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
  command
      ->add_option("--method", options->method,
                   "Fitting method: default (a tolerance met with the fewest keys) or paper "
                   "(Önder et al. 2006)")
      ->capture_default_str()
      ->check(CLI::IsMember({"default", "paper"}));
  ToleranceOptions& tolerance = options->tolerance;
  auto* fitting = command->add_option_group("default method");
  // CLI::PositiveNumber's message prints the largest double in full; this one says it plainly
  // and also refuses nan and inf, which the library would refuse later with exit 1.
  const CLI::Validator positive(
      [](std::string& text) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || !(value > 0)) {
          return "expected a positive number, got " + text;
        }
        return {};
      },
      "POSITIVE");
  fitting
      ->add_option("--rotation-tolerance", tolerance.rotation_tolerance,
                   "Largest difference allowed at every frame on rotation channels, in degrees "
                   "[automatic: about 4.5 x the channel's jitter, at least 0.05]")
      ->check(positive);
  fitting
      ->add_option("--translation-tolerance", tolerance.translation_tolerance,
                   "Largest difference allowed at every frame on translation channels, in "
                   "length units [automatic: about 4.5 x the channel's jitter, at least 0.01]")
      ->check(positive);
  fitting
      ->add_option("--joint-tolerance", tolerance.joint_tolerance,
                   "Largest world-space distance allowed between every joint's position from "
                   "the curves and from the data, in length units")
      ->check(positive);
  fitting->add_option("--keys", options->keys, "Key times per channel, per joint or per pose")
      ->capture_default_str()
      ->check(CLI::IsMember({"channel", "joint", "pose"}));
  fitting
      ->add_option("--curve", options->curve,
                   "weighted: free time handles (Maya weighted tangents, Blender); hermite: time "
                   "handles at a third of the key interval (glTF, Unity, Unreal)")
      ->capture_default_str()
      ->check(CLI::IsMember({"weighted", "hermite"}));
  options->lowpass =
      fitting
          ->add_option(
              "--lowpass", tolerance.lowpass_hz,
              "Zero-phase Butterworth low-pass before fitting, cutoff in Hz; tolerances are "
              "then measured against the filtered data")
          ->check(positive);
  options->lowpass_order =
      fitting
          ->add_option("--lowpass-order", tolerance.lowpass_order, "Order of the low-pass filter")
          ->capture_default_str()
          ->check(CLI::Range(1, 8));
  fitting->add_flag("--despike", tolerance.despike,
                    "Replace single-frame outliers (marker swaps) before fitting");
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
  for (const CLI::Option* option : fitting->get_options()) options->default_only.push_back(option);
  for (const CLI::Option* option : group->get_options()) options->paper_only.push_back(option);
  return {command, [options] { return run_reduce(*options); }};
}

}  // namespace keyfit::cli
