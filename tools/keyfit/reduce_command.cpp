// keyfit reduce IN -o OUT [-o OUT ...] [--method default|paper]: fit key frames to every
// channel. With several inputs, a folder, or -o OUTDIR/, a batch (batch.h).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <set>

#include "batch.h"
#include "cli.h"
#include "keyfit/io/file.h"
#include "keyfit/io/formats.h"
#include "keyfit/io/report_html.h"
#include "keyfit/io/summary_json.h"
#include "keyfit/reduce.h"
#include "progress.h"
#include "tolerance_rules.h"

namespace keyfit::cli {
namespace {

struct ReduceOptions {
  std::vector<std::string> inputs;  // IN...: one file, or a batch's files and folders
  std::string input;                // the single input of a run that is not a batch
  std::vector<std::string> outputs;
  std::string summary;  // --summary FILE.json; empty when not asked
  std::string report;   // --report FILE.html; empty when not asked
  std::string method = "default";
  ReduceSettings settings;
  std::vector<std::string> tolerance_rules;  // --tolerance-for, in order
  std::string keys = "channel";
  std::string curve = "weighted";
  std::string length_unit = "auto";
  InputOptions input_options;
  bool direct_evaluation = false;
  bool quiet = false;
  std::string progress = "auto";  // --progress auto|bar|lines|none
  // Options that only one method reads, to refuse them with the other.
  std::vector<const CLI::Option*> default_only;
  std::vector<const CLI::Option*> paper_only;
  const CLI::Option* lowpass = nullptr;
  const CLI::Option* lowpass_order = nullptr;
  // Batch mode (batch.h): its own options, and those a worker does not get from the command.
  std::vector<std::string> formats;
  int jobs = 0;
  bool skip_existing = false;
  std::string shard;
  std::string settings_file;
  std::vector<const CLI::Option*> batch_only;
  std::vector<const CLI::Option*> not_forwarded;
  const CLI::App* command = nullptr;
};

// The keys each output needs (reduction_keys): the forms the run fits.
KeyForms forms_for(const std::vector<const FormatDescriptor*>& formats) {
  KeyForms forms;
  forms.euler = false;
  for (const FormatDescriptor* format : formats) {
    if (reduction_keys(*format) == ReductionKeys::quaternion) {
      forms.quaternion = true;
    } else {
      forms.euler = true;
    }
  }
  return forms;
}

// The first option of `given` that was on the command line; null if none.
const CLI::Option* first_given(const std::vector<const CLI::Option*>& given) {
  for (const CLI::Option* option : given) {
    if (option->count() > 0) return option;
  }
  return nullptr;
}

// The settings the command line gave; the option checks admit only these names.
ReduceSettings settings_of(const ReduceOptions& options) {
  ReduceSettings settings = options.settings;
  settings.method = method_named(options.method).value_or(Method::tolerance);
  settings.keys = key_sharing_named(options.keys).value_or(KeySharing::channel);
  settings.curve = curve_model_named(options.curve).value_or(CurveModel::weighted);
  settings.paper.fast = !options.direct_evaluation;
  for (const std::string& word : options.tolerance_rules) {
    // The option's check has parsed each word already.
    if (Result<JointBoundsRule> rule = parse_tolerance_rule(word)) {
      settings.joint_bounds.push_back(std::move(*rule));
    }
  }
  return settings;
}

// The method's own columns of the channel table.
std::vector<std::string> method_columns(const Reduction& reduction) {
  if (reduction.settings.method == Method::paper) return {"initial", "iter"};
  if (!reduction.settings.joint_bounds.empty()) return {"jitter", "tolerance", "source"};
  return {"jitter", "tolerance"};
}

// Where a tolerance came from, in a word: auto, given, joint, the pattern of the rule that gave
// it, or "joint PATTERN" for a share of a rule's joint bound.
std::string source_cell(const ReduceSettings& settings, const ToleranceOrigin& origin) {
  if (origin.rule >= 0) {
    const std::string& pattern = settings.joint_bounds[origin.rule].pattern;
    return origin.source == ToleranceSource::joint ? "joint " + pattern : pattern;
  }
  if (origin.source == ToleranceSource::automatic) return "auto";
  return std::string(tolerance_source_name(origin.source));
}

std::vector<std::string> method_cells(const Reduction& reduction, const ChannelFigures& channel) {
  if (reduction.settings.method == Method::paper) {
    return {fmt::format("{}", channel.initial_keys), fmt::format("{}", channel.iterations)};
  }
  std::vector<std::string> cells = {fmt::format("{:.4g}", channel.jitter),
                                    fmt::format("{:.4g}", channel.tolerance)};
  if (!reduction.settings.joint_bounds.empty()) {
    cells.push_back(source_cell(reduction.settings, channel.tolerance_origin));
  }
  return cells;
}

void print_channel_table(const Reduction& reduction) {
  const Clip& clip = reduction.target;
  std::size_t width = 7;
  const std::vector<std::string> columns = method_columns(reduction);
  std::vector<std::size_t> widths(columns.size(), 9);  // a rule's pattern may be wider
  for (int c = 0; c < clip.channel_count(); ++c) {
    width = std::max(width, clip.channel_label(c).size());
    const std::vector<std::string> cells = method_cells(reduction, reduction.channels[c]);
    for (std::size_t i = 0; i < cells.size(); ++i) widths[i] = std::max(widths[i], cells[i].size());
  }
  fmt::print("{:<{}}", "channel", width);
  for (std::size_t i = 0; i < columns.size(); ++i) fmt::print("  {:>{}}", columns[i], widths[i]);
  fmt::print("  {:>5}  {:>11}  {:>11}\n", "keys", "rms", "max");
  for (int c = 0; c < clip.channel_count(); ++c) {
    const ChannelFigures& channel = reduction.channels[c];
    fmt::print("{:<{}}", clip.channel_label(c), width);
    const std::vector<std::string> cells = method_cells(reduction, channel);
    for (std::size_t i = 0; i < cells.size(); ++i) fmt::print("  {:>{}}", cells[i], widths[i]);
    fmt::print("  {:>5}  {:>11.5g}  {:>11.5g}\n", channel.keys, channel.rms, channel.max);
  }
  fmt::print("\n");
}

// The quaternion keys' lines: rotation errors are angles.
void print_quaternion_summary(const QuaternionReduction& q) {
  const double samples = static_cast<double>(q.total.samples);
  fmt::print("glTF keys:     {} ({:.2f}% of track samples)\n", q.total.keys,
             100.0 * q.total.keys / samples);
  if (q.rotation.channels > 0) {
    fmt::print("  rotation:    rms {:.5g} deg, max {:.5g} deg (angle; {} tracks, {} keys)\n",
               q.rotation.rms, q.rotation.max, q.rotation.channels, q.rotation.keys);
  }
  if (q.translation.channels > 0) {
    fmt::print("  translation: rms {:.5g} units, max {:.5g} units ({} tracks, {} keys)\n",
               q.translation.rms, q.translation.max, q.translation.channels, q.translation.keys);
  }
  fmt::print("  joint error: max {:.5g} units\n", q.max_joint_error);
}

void print_marker_table(const Reduction& reduction) {
  const Markers& markers = reduction.target.markers;
  std::size_t width = 6;
  for (const std::string& name : markers.names) width = std::max(width, name.size());
  fmt::print("{:<{}}  {:>9}  {:>9}  {:>5}  {:>5}  {:>7}  {:>11}  {:>11}\n", "marker", width,
             "jitter", "tolerance", "keys", "gaps", "bridged", "rms", "max");
  for (const MarkerFigures& marker : reduction.markers) {
    const double jitter = std::hypot(marker.jitter[0], marker.jitter[1], marker.jitter[2]);
    fmt::print("{:<{}}  {:>9.4g}  {:>9.4g}  {:>5}  {:>5}  {:>7}  {:>11.5g}  {:>11.5g}\n",
               markers.names[marker.marker], width, jitter, marker.tolerance, marker.keys,
               marker.gaps, marker.bridged, marker.rms, marker.max);
  }
  fmt::print("\n");
}

// The markers' lines: errors are 3D distances at the frames each marker was seen.
void print_marker_summary(const Reduction& reduction) {
  const KindFigures& kind = reduction.marker;
  int gaps = 0;
  int bridged = 0;
  int filled = 0;
  for (const MarkerFigures& marker : reduction.markers) {
    gaps += marker.gaps;
    bridged += marker.bridged;
    filled += marker.filled_frames;
  }
  fmt::print("markers:       {} ({} frames, {} seen)\n", kind.channels,
             reduction.target.frame_count, kind.samples);
  fmt::print("marker keys:   {} ({:.2f}% of seen frames)\n", kind.keys,
             kind.samples > 0 ? 100.0 * kind.keys / static_cast<double>(kind.samples) : 0.0);
  fmt::print("marker error:  rms {:.5g} units, max {:.5g} units (3D distance)\n", kind.rms,
             kind.max);
  fmt::print("gaps:          {}, {} bridged ({} frames filled, --max-gap {})\n", gaps, bridged,
             filled, reduction.settings.gaps.max_frames_at(reduction.target.frame_time));
}

// What rule `i` set, as "rotation 0.25 deg on 6 channels, joint 0.5 units on 1 joint (12
// channels share it)"; empty when it set nothing that applies.
std::string rule_use(const Reduction& reduction, int i) {
  const JointBoundsRule& rule = reduction.settings.joint_bounds[i];
  const auto count = [](int n, std::string_view what) {
    return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s");
  };
  int rotations = 0;
  int translations = 0;
  int shares = 0;
  for (const ChannelFigures& channel : reduction.channels) {
    if (channel.tolerance_origin.rule != i) continue;
    if (channel.tolerance_origin.source == ToleranceSource::joint) {
      ++shares;
    } else {
      ++(channel.kind == ChannelKind::rotation ? rotations : translations);
    }
  }
  int joints = 0;
  int contacts = 0;
  double worst = 0;  // the largest world error of its joints
  const std::vector<Joint>& skeleton = reduction.target.skeleton.joints;
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    if (bound_for(reduction.settings, skeleton[j].name, &Bounds::joint).rule == i) {
      ++joints;
      if (j < reduction.joints.size()) worst = std::max(worst, reduction.joints[j].max);
    }
    contacts += contact_bound_for(reduction.settings, skeleton[j].name).rule == i;
  }
  int markers = 0;
  for (const MarkerFigures& marker : reduction.markers)
    markers += marker.tolerance_origin.rule == i;
  std::vector<std::string> parts;
  if (rotations > 0) {
    parts.push_back(
        fmt::format("rotation {:g} deg on {}", *rule.bounds.rotation, count(rotations, "channel")));
  }
  if (translations > 0) {
    parts.push_back(fmt::format("translation {:g} units on {}", *rule.bounds.translation,
                                count(translations, "channel")));
  }
  if (joints > 0) {
    parts.push_back(fmt::format("joint {:g} units on {} (max {:.5g}; {} share it)",
                                *rule.bounds.joint, count(joints, "joint"), worst,
                                count(shares, "channel")));
  }
  if (markers > 0) {
    parts.push_back(
        fmt::format("marker {:g} units on {}", *rule.bounds.marker, count(markers, "marker")));
  }
  if (contacts > 0) {
    parts.push_back(
        fmt::format("contact {:g} units on {}", *rule.contact_tolerance, count(contacts, "joint")));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

// One line per --tolerance-for rule: what it set, on how many channels, joints or markers.
void print_rules(const Reduction& reduction) {
  for (std::size_t i = 0; i < reduction.settings.joint_bounds.size(); ++i) {
    const std::string use = rule_use(reduction, static_cast<int>(i));
    fmt::print("tolerance for {}: {}\n", reduction.settings.joint_bounds[i].pattern,
               use.empty() ? "overridden by later rules" : use);
  }
}

// Per contact joint its contacts and skating, input -> output, and the largest distance of a
// contact joint from the data during its contacts.
void print_contacts(const Skeleton& skeleton, const ContactFigures& contacts) {
  fmt::print("contacts:      up {}, tolerance {:.4g} units, {}\n", "xyz"[contacts.up_axis],
             contacts.tolerance, contacts.kept ? "kept" : "not kept");
  for (std::size_t i = 0; i < contacts.input.size(); ++i) {
    const Skating& in = contacts.input[i];
    const std::string name = skeleton.joints[static_cast<std::size_t>(in.joint)].name + ":";
    fmt::print("  {:<12} {} contacts, {} frames, skating {:.4g}", name, in.contacts, in.frames,
               in.distance);
    if (i < contacts.output.size()) fmt::print(" -> {:.4g}", contacts.output[i].distance);
    fmt::print(" units\n");
  }
  if (!contacts.output.empty()) {
    fmt::print("contact error: max {:.5g} units (frame {})\n", contacts.max_error,
               contacts.max_error_frame);
  }
}

void print_budget(const BudgetFigures& budget) {
  fmt::print("key budget:    {} keys, met with every tolerance x{:.4g} ({} fits)\n",
             budget.max_keys, budget.tolerance_scale, budget.fits);
}

// The printed view of the reduction's figures.
void print_summary(const Reduction& reduction, bool quiet) {
  if (reduction.target.channel_count() == 0) {
    if (!quiet) print_marker_table(reduction);
    print_marker_summary(reduction);
    if (reduction.budget) print_budget(*reduction.budget);
    fmt::print("time:          {:.3f} s\n", reduction.seconds);
    return;
  }
  if (!reduction.settings.forms.euler) {
    fmt::print("channels:      {} ({} frames)\n", reduction.target.channel_count(),
               reduction.target.frame_count);
    if (reduction.quaternion) print_quaternion_summary(*reduction.quaternion);
    if (reduction.budget) print_budget(*reduction.budget);
    fmt::print("time:          {:.3f} s\n", reduction.seconds);
    return;
  }
  if (!quiet) print_channel_table(reduction);
  const ReduceSettings& settings = reduction.settings;
  const double samples = static_cast<double>(reduction.total.samples);
  fmt::print("channels:      {} ({} frames, {} samples)\n", reduction.total.channels,
             reduction.target.frame_count, reduction.total.samples);
  if (settings.method == Method::paper) {
    fmt::print("initial keys:  {} ({:.2f}% of samples)\n", reduction.initial_keys,
               100.0 * reduction.initial_keys / samples);
  }
  fmt::print("keys:          {} ({:.2f}% of samples)\n", reduction.total.keys,
             100.0 * reduction.total.keys / samples);
  for (const auto& [name, kind, unit] :
       {std::tuple{"rotation", &reduction.rotation, "deg"},
        std::tuple{"translation", &reduction.translation, "units"}}) {
    if (kind->channels == 0) continue;
    fmt::print("{:<14} rms {:.5g} {}, max {:.5g} {} ({} channels)\n", std::string(name) + ":",
               kind->rms, unit, kind->max, unit, kind->channels);
  }
  if (settings.method == Method::paper) {
    fmt::print("iterations:    {:.1f} per channel on average, {} at most\n",
               reduction.mean_iterations, reduction.max_iterations);
  } else {
    if (settings.prefilter.despike) fmt::print("despiked:      {} samples\n", reduction.despiked);
    print_rules(reduction);
    if (settings.bounds.joint) {
      fmt::print("joint error:   max {:.5g} units (tolerance {:g})\n", reduction.max_joint_error,
                 *settings.bounds.joint);
    }
  }
  if (reduction.contacts) print_contacts(reduction.target.skeleton, *reduction.contacts);
  if (reduction.quaternion) print_quaternion_summary(*reduction.quaternion);
  if (reduction.budget) print_budget(*reduction.budget);
  fmt::print("time:          {:.3f} s\n", reduction.seconds);
}

// A usage error when an output would overwrite the input or is named twice; empty if none.
std::string refuse_outputs(const std::string& input, const std::vector<std::string>& outputs) {
  std::set<std::string> seen;
  for (const std::string& output : outputs) {
    if (std::string refusal = output_overwrites_input(input, output); !refusal.empty()) {
      return refusal;
    }
    // absolute() first: weakly_canonical leaves "k.json" relative but makes "./k.json" absolute.
    const std::filesystem::path where =
        std::filesystem::weakly_canonical(std::filesystem::absolute(output));
    if (!seen.insert(where.string()).second) return fmt::format("output {} is given twice", output);
  }
  return {};
}

// Whether `output` can be created: its folder exists and it is not a folder itself.
Status can_create(const std::string& output) {
  const std::filesystem::path path(output);
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    return Error{
        fmt::format("{}: cannot create output: folder {} does not exist", output, folder.string())};
  }
  if (std::filesystem::is_directory(path, ec)) {
    return Error{fmt::format("{}: cannot create output: is a folder", output)};
  }
  return {};
}

Status write_report(const Reduction& reduction, const report_html::ReportInput& input,
                    const std::string& output) {
  Result<std::string> page = report_html::format(reduction, input);
  if (!page) return page.error();
  return write_file_atomically(output, *page);
}

// The usage error of an option the chosen method does not read, empty if none: a mistake to
// report, not to ignore.
std::string refuse_method_options(const ReduceOptions& options) {
  const bool paper_method = options.method == "paper";
  if (const CLI::Option* stray =
          first_given(paper_method ? options.default_only : options.paper_only)) {
    return fmt::format("{} applies to {}, not to --method {}", stray->get_name(),
                       paper_method ? "the default method" : "--method paper", options.method);
  }
  if (options.lowpass_order->count() > 0 && options.lowpass->count() == 0) {
    return "--lowpass-order needs --lowpass HZ";
  }
  return {};
}

int run_reduce(ReduceOptions options) {
  const bool paper_method = options.method == "paper";
  std::vector<const FormatDescriptor*> formats;
  for (const std::string& output : options.outputs) {
    Result<const FormatDescriptor*> format = reduction_output_format(output);
    if (!format) return report_usage_error(format.error().message, "reduce");
    formats.push_back(*format);
  }
  KeyForms forms = forms_for(formats);
  // The report shows the Euler keys' curves, so it needs them even when only glTF is written.
  if (!options.report.empty()) forms.euler = true;
  if (paper_method && forms.quaternion) {
    for (std::size_t i = 0; i < formats.size(); ++i) {
      if (reduction_keys(*formats[i]) != ReductionKeys::quaternion) continue;
      return report_usage_error(
          fmt::format("{} needs quaternion keys, which only the default method fits; --method "
                      "paper fits Euler channels with free time handles, which {} cannot hold",
                      options.outputs[i], formats[i]->name),
          "reduce");
    }
  }
  std::vector<std::string> written_files = options.outputs;
  if (!options.summary.empty()) written_files.push_back(options.summary);
  if (!options.report.empty()) written_files.push_back(options.report);
  if (std::string refusal = refuse_outputs(options.input, written_files); !refusal.empty()) {
    return report_usage_error(refusal, "reduce");
  }
  if (std::string unknown = unknown_clip_format(options.input, "input"); !unknown.empty()) {
    return report_usage_error(unknown, "reduce");
  }
  if (std::string refusal = refuse_input_options(options.input, options.input_options);
      !refusal.empty()) {
    return report_usage_error(refusal, "reduce");
  }
  Result<Clip> read = read_clip(options.input, read_options(options.input_options));
  if (!read) return report_failure(read.error());
  report_warnings(*read);
  for (std::size_t i = 0; i < formats.size(); ++i) {
    if (Status carried = can_carry(*formats[i], *read); !carried) {
      return report_usage_error(fmt::format("{}: {}", options.outputs[i], carried.error().message),
                                "reduce");
    }
  }
  const ResolvedUnit unit = apply_length_unit(*read, options.length_unit);
  // Outputs that cannot be placed fail the run now, before the fit, and before any is written.
  for (const std::string& output : written_files) {
    if (Status placed = can_create(output); !placed) return report_failure(placed.error());
  }

  ReduceSettings settings = settings_of(options);
  settings.forms = forms;
  // --progress auto shows nothing for the first 1.5 s, so that a short run's standard error
  // holds only warnings and errors; a style asked for by name shows from the start.
  const double quiet_start = options.progress == "auto" ? kProgressQuietStart : 0.0;
  RunProgress progress(
      progress_style(options.progress, options.quiet).value_or(ProgressStyle::none),
      std::filesystem::path(options.input).filename().string(), quiet_start);
  settings.progress = [&progress](double share) { progress.update(share); };
  Result<Reduction> done = reduce(*read, settings);
  progress.finish();
  if (!done) {
    return report_failure(Error{fmt::format("{}: {}", options.input, done.error().message)});
  }
  Reduction& reduction = *done;
  reduction.keyed.source = std::filesystem::path(options.input).filename().string();
  if (reduction.quaternion) reduction.quaternion->keys.source = reduction.keyed.source;
  fmt::print("length unit:   {}\n", describe(unit));
  print_summary(reduction, options.quiet);

  const Clip fitted = forms.euler ? sample_reduction(reduction) : Clip{};
  std::vector<summary_json::Output> outputs;
  for (std::size_t i = 0; i < formats.size(); ++i) {
    outputs.push_back({options.outputs[i], formats[i]->name,
                       std::string(reduction_keys_name(reduction_keys(*formats[i])))});
  }
  for (std::size_t i = 0; i < written_files.size(); ++i) {
    const std::string& output = written_files[i];
    Status written;
    if (i >= options.outputs.size() && output == options.report) {
      written = write_report(reduction, {options.input, outputs}, output);
    } else if (i >= options.outputs.size()) {
      written =
          write_file_atomically(output, summary_json::format(reduction, options.input, outputs));
    } else {
      written = write_reduction(*formats[i], reduction, fitted, output);
    }
    if (!written) {
      // A failed run leaves no outputs: remove the ones this run already wrote.
      for (std::size_t earlier = 0; earlier < i; ++earlier) {
        std::error_code ec;
        std::filesystem::remove(written_files[earlier], ec);
      }
      return report_failure(written.error());
    }
  }
  for (const std::string& output : written_files) fmt::print("wrote {}\n", output);
  return kExitSuccess;
}

bool listed(const std::vector<const CLI::Option*>& options, const CLI::Option* option) {
  return std::find(options.begin(), options.end(), option) != options.end();
}

// The batch's request: its own options, and the fitting options each worker gets.
BatchRequest batch_request(const ReduceOptions& options) {
  BatchRequest request;
  request.inputs = options.inputs;
  request.outdir = options.outputs.front();
  request.formats = options.formats.empty() ? std::vector<std::string>{"json"} : options.formats;
  request.jobs = options.jobs;
  request.summary = options.summary;
  request.skip_existing = options.skip_existing;
  request.shard = options.shard;
  request.settings = options.settings_file;
  request.progress = progress_style(options.progress, options.quiet).value_or(ProgressStyle::none);
  request.paper = options.method == "paper";
  std::vector<const CLI::Option*> all = options.command->get_options();
  for (const CLI::App* group : options.command->get_subcommands({})) {
    for (const CLI::Option* option : group->get_options()) all.push_back(option);
  }
  for (const CLI::Option* option : all) {
    if (listed(options.not_forwarded, option) || listed(options.batch_only, option)) continue;
    const bool flag = option->get_expected_max() == 0;  // add_flag: expected(0)
    request.settable[option->get_single_name()] = flag;
    if (option->count() == 0) continue;
    request.options[option->get_single_name()] =
        flag ? std::vector<std::string>{} : std::vector<std::string>(option->results());
  }
  return request;
}

int run_command(ReduceOptions options) {
  if (std::string refusal = refuse_method_options(options); !refusal.empty()) {
    return report_usage_error(refusal, "reduce");
  }
  if (is_batch(options.inputs, options.outputs)) {
    if (!options.report.empty()) {
      return report_usage_error("--report applies to a single run (one input, -o FILE)", "reduce");
    }
    if (options.outputs.size() != 1) {
      return report_usage_error(
          "a batch (several inputs, or a folder) writes into one folder: give -o OUTDIR/ once, "
          "and the formats with --format json,glb,...",
          "reduce");
    }
    return run_batch(batch_request(options));
  }
  if (const CLI::Option* stray = first_given(options.batch_only)) {
    return report_usage_error(
        fmt::format("{} applies to batch runs (several inputs, a folder, or -o OUTDIR/)",
                    stray->get_name()),
        "reduce");
  }
  options.input = options.inputs.front();
  return run_reduce(std::move(options));
}

// Ground contacts (contacts.h, docs/contacts.md): which joints, how they are found, what the
// default method keeps.
void add_contact_options(CLI::App& command, ContactSettings& contacts,
                         const CLI::Validator& positive) {
  auto* group = command.add_option_group("contacts (docs/contacts.md)");
  ContactDetection& detection = contacts.detection;
  group
      ->add_option("--contact-joints", detection.joints,
                   "Joints that touch the floor, names or patterns with * and ? in any case "
                   "[the feet and toes by name: *foot*, *toe*, *ankle*]")
      ->delimiter(',')
      ->type_name("A,B,...");
  group->add_flag_callback(
      "--no-contacts", [&contacts] { contacts.keep = false; },
      "Do not hold the contact joints to --contact-tolerance (contacts are still found and "
      "their skating measured)");
  group
      ->add_option("--contact-tolerance", contacts.tolerance,
                   "Largest distance of a contact joint from the data during its contacts, in "
                   "length units [0.0025 body sizes: 4.4 mm for a 175 cm body]")
      ->check(positive);
  group
      ->add_option("--contact-speed", detection.speed,
                   "A contact joint is slow below this speed, in body sizes a second")
      ->capture_default_str()
      ->check(positive);
  group
      ->add_option("--contact-height", detection.height,
                   "... and low within this height above its lowest, in body sizes")
      ->capture_default_str()
      ->check(positive);
  group
      ->add_option("--contact-hysteresis", detection.hysteresis,
                   "A contact ends only beyond this many times the speed or height")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e6));
  group
      ->add_option("--contact-min-duration", detection.min_seconds,
                   "Contacts shorter than this are dropped, in seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  group
      ->add_option_function<std::string>(
          "--up-axis",
          [&detection](const std::string& axis) {
            detection.up_axis = static_cast<int>(std::string_view("xyz").find(axis));
          },
          "The up axis [from the rest pose: the axis along which the feet lie farthest from "
          "the root]")
      ->check(CLI::IsMember({"x", "y", "z"}));
}

}  // namespace

Command add_reduce_command(CLI::App& app) {
  auto options = std::make_shared<ReduceOptions>();
  CLI::App* command = app.add_subcommand(
      "reduce", "Fit key frames with tangents to every channel, removing jitter.");
  const FormatRegistry& registry = builtin_formats();
  CLI::Option* inputs =
      command
          ->add_option("IN", options->inputs,
                       fmt::format("Input capture file ({}); several files or folders (searched "
                                   "recursively) make a batch",
                                   registry.clip_reader_extensions()))
          ->required();
  CLI::Option* outputs =
      command
          ->add_option(
              "-o,--output", options->outputs,
              fmt::format(
                  "Output file, format by extension ({}): .json and .anim get Euler "
                  "keys with their tangents, .gltf and .glb quaternion keys, the "
                  "others the fitted curves at every original frame; may be given "
                  "more than once, each output getting the keys it needs; in a batch, once: "
                  "the output folder (OUTDIR/)",
                  registry.reduction_writer_extensions()))
          ->required()
          ->allow_extra_args(false);
  command
      ->add_option("--method", options->method,
                   "Fitting method: default (a tolerance met with the fewest keys) or paper "
                   "(Önder et al. 2006)")
      ->capture_default_str()
      ->check(CLI::IsMember({"default", "paper"}));
  ReduceSettings& settings = options->settings;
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
      ->add_option("--rotation-tolerance", settings.bounds.rotation,
                   "Largest difference allowed at every frame on rotation channels, in degrees "
                   "[automatic: sqrt(2 ln N) + 0.5 times the channel's jitter for N frames (4.3 at "
                   "1200), at least 0.05]")
      ->check(positive);
  fitting
      ->add_option("--translation-tolerance", settings.bounds.translation,
                   "Largest difference allowed at every frame on translation channels, in "
                   "length units [automatic: sqrt(2 ln N) + 0.5 times the channel's jitter for N "
                   "frames, at least 0.01]")
      ->check(positive);
  fitting
      ->add_option("--joint-tolerance", settings.bounds.joint,
                   "Largest world-space distance allowed between every joint's position from "
                   "the curves and from the data, in length units")
      ->check(positive);
  fitting
      ->add_option("--shell-distance", settings.bounds.shell,
                   "With --joint-tolerance, hold the points at this distance from every joint "
                   "along its three axes to that bound too, so that every joint's own rotation "
                   "counts (3 cm for a human), in length units")
      ->check(positive);
  fitting
      ->add_option("--marker-tolerance", settings.bounds.marker,
                   "Largest 3D distance allowed between a marker's curve and its data at every "
                   "frame it was seen, in length units [automatic: from each axis's jitter, as "
                   "for translations]")
      ->check(positive);
  CLI::Option* max_keys =
      fitting
          ->add_option("--max-keys", settings.budget.max_keys,
                       "Key budget: the least error within this many keys (as the summary counts "
                       "them), every tolerance scaled together to meet it")
          ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  fitting
      ->add_option("--key-share", settings.budget.share,
                   "Key budget as a share of the samples (0.05 = 5%), above 0 and at most 1")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double value = 0;
            if (!CLI::detail::lexical_cast(text, value) || !(value > 0 && value <= 1)) {
              return "expected a share above 0 and at most 1, got " + text;
            }
            return {};
          },
          "SHARE"))
      ->excludes(max_keys);
  fitting
      ->add_option("--tolerance-for", options->tolerance_rules,
                   "Tolerances of the joints (and markers) whose names match PATTERN (* and ?, "
                   "any case) instead of the options above: KEY=VALUE pairs of rotation (deg), "
                   "translation, joint, marker or contact (length units), e.g. "
                   "'*Foot*:rotation=0.25,joint=0.5'; repeatable, the last matching rule winning")
      ->type_name("PATTERN:KEY=VALUE,...")
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            Result<JointBoundsRule> rule = parse_tolerance_rule(text);
            return rule ? std::string() : rule.error().message;
          },
          ""));
  fitting
      ->add_option("--max-gap", settings.gaps.max_frames,
                   "Bridge marker gaps of at most this many frames with the fitted curve "
                   "(filling them); longer gaps stay gaps [0.25 s worth of frames]")
      ->type_name("FRAMES")
      ->check(CLI::Range(0, 1000000));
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
              "--lowpass", settings.prefilter.lowpass_hz,
              "Zero-phase Butterworth low-pass before fitting, cutoff in Hz; tolerances are "
              "then measured against the filtered data")
          ->check(positive);
  options->lowpass_order = fitting
                               ->add_option("--lowpass-order", settings.prefilter.lowpass_order,
                                            "Order of the low-pass filter")
                               ->capture_default_str()
                               ->check(CLI::Range(1, 8));
  fitting->add_flag("--despike", settings.prefilter.despike,
                    "Replace single-frame outliers (marker swaps) before fitting");
  add_contact_options(*command, settings.contacts, positive);
  PaperOptions& paper = settings.paper;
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
  add_input_options(*command, options->input_options);
  add_length_unit_option(*command, options->length_unit);
  command->add_option("--threads", settings.threads, "Channels fitted at once; 0 = one per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  command
      ->add_option("--summary", options->summary,
                   "Also write the run's figures (per channel, per kind, per joint) as a JSON "
                   "summary (docs/summary-format.md); in a batch, the batch summary of every "
                   "file (docs/batch.md)")
      ->type_name("FILE.json");
  CLI::Option* report =
      command
          ->add_option(
              "--report", options->report,
              "Also write an HTML report: the summary, a stick-figure player of the data and "
              "the fitted motion with each joint's error, and every channel's data, curve, "
              "keys and residual, worst first; one self-contained file")
          ->type_name("FILE.html")
          ->check(CLI::Validator(
              [](std::string& text) -> std::string {
                std::string extension = std::filesystem::path(text).extension().string();
                std::transform(extension.begin(), extension.end(), extension.begin(),
                               [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
                if (extension == ".html") return {};
                return "expected a file name ending in .html, got " + text;
              },
              ""));
  CLI::Option* quiet =
      command->add_flag("-q,--quiet", options->quiet,
                        "Print the summary without the channel (or marker) table, and no progress");
  CLI::Option* progress =
      command
          ->add_option("--progress", options->progress,
                       "Progress on standard error: auto (a bar on a terminal, plain lines "
                       "otherwise, none with -q; a single run shows it once it has taken 1.5 s), "
                       "bar, lines or none")
          ->capture_default_str()
          ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));
  CLI::Option* summary = command->get_option("--summary");
  auto* batch = command->add_option_group("batch (several inputs, a folder, or -o OUTDIR/)");
  options->batch_only = {
      batch
          ->add_option("--format", options->formats,
                       "Output formats of every input, by extension (json,glb,...), written "
                       "to OUTDIR mirroring the inputs [json]")
          ->delimiter(',')
          ->type_name("EXT,..."),
      batch->add_option("--jobs", options->jobs, "Worker processes at once; 0 = one per core")
          ->capture_default_str()
          ->check(CLI::Range(0, 1024)),
      batch->add_flag("--skip-existing", options->skip_existing,
                      "Leave inputs whose outputs all exist (a restarted batch redoes the rest)"),
      batch
          ->add_option("--shard", options->shard,
                       "Take shard I (from 0) of N: the inputs whose index is I modulo N")
          ->type_name("I/N"),
      batch
          ->add_option("--settings", options->settings_file,
                       "Settings file for every input (JSON: option names and values); a "
                       "settings file beside an input wins over it and the command line "
                       "(docs/batch.md)")
          ->type_name("FILE.json"),
  };
  options->not_forwarded = {
      inputs, outputs, summary, report, quiet, progress, command->get_help_ptr()};
  options->command = command;
  for (const CLI::Option* option : fitting->get_options()) options->default_only.push_back(option);
  for (const CLI::Option* option : group->get_options()) options->paper_only.push_back(option);
  return {command, [options] { return run_command(*options); }};
}

}  // namespace keyfit::cli
