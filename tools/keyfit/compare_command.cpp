// keyfit compare A B: how two clips of the same skeleton differ (keyfit/compare.h).
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>

#include "cli.h"
#include "keyfit/compare.h"
#include "keyfit/conform.h"
#include "keyfit/io/formats.h"
#include "keyfit/units.h"

namespace keyfit::cli {
namespace {

struct CompareOptions {
  std::string a;
  std::string b;
  bool json = false;
  int top = 20;
  std::string length_unit = "auto";
  InputOptions input_options;
};

// --skeleton and --fps go to each input whose format takes them; a usage error when neither
// does (the message of the first input's refusal).
std::string refuse_options(const CompareOptions& options) {
  const std::string for_a = refuse_input_options(options.a, options.input_options);
  const std::string for_b = refuse_input_options(options.b, options.input_options);
  return !for_a.empty() && !for_b.empty() ? for_a : std::string();
}

ReadOptions read_options_for(const std::string& input, const InputOptions& options) {
  ReadOptions read = read_options(options);
  const FormatDescriptor& format = *builtin_formats().clip_reader(input);
  if (!format.takes.skeleton) read.skeleton.reset();
  if (!format.takes.fps) read.fps.reset();
  return read;
}

Result<Clip> read_input(const std::string& input, const InputOptions& options) {
  Result<Clip> clip = read_clip(input, read_options_for(input, options));
  if (clip) report_warnings(*clip);
  return clip;
}

// Indices of the items of `list` that `keep`, ranked by `max` descending (ties in clip order).
template <class Item, class Keep>
std::vector<std::size_t> worst_first(const std::vector<Item>& list, Keep keep) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (keep(list[i])) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return list[x].error.max > list[y].error.max;
  });
  return order;
}

template <class Item>
std::vector<std::size_t> worst_first(const std::vector<Item>& list) {
  return worst_first(list, [](const Item&) { return true; });
}

// The first `top` of `ranked` (0: all), and a table title saying how many of how many.
std::string shorten(std::vector<std::size_t>& ranked, int top, const char* what) {
  const std::size_t all = ranked.size();
  if (top > 0 && all > static_cast<std::size_t>(top)) ranked.resize(static_cast<std::size_t>(top));
  return ranked.size() < all
             ? fmt::format("{} (worst {} of {}; --top 0 shows all)", what, ranked.size(), all)
             : fmt::format("{} (worst first)", what);
}

struct Inputs {
  const CompareOptions& options;
  const Clip& a;
  const Clip& b;
  const std::vector<std::string>& adjustments;
};

// The units of inputs that declare none: --length-unit when given, else, when the other input
// declares one, the guess from the figure's height. Unset when neither says.
void settle_units(Clip& a, Clip& b, const std::string& option,
                  std::vector<std::string>& adjustments) {
  const bool declared[2] = {a.length_unit.has_value(), b.length_unit.has_value()};
  Clip* clips[2] = {&a, &b};
  for (int i = 0; i < 2; ++i) {
    if (declared[i] || (option == "auto" && !declared[1 - i])) continue;
    const ResolvedUnit resolved = apply_length_unit(*clips[i], option);
    adjustments.push_back(
        fmt::format("length unit of {}: {}", i == 0 ? "A" : "B", describe(resolved)));
  }
}

// B in A's length unit and, when the joints agree but channels differ, in A's channels.
Status adjust_b(const Clip& a, Clip& b, std::vector<std::string>& adjustments) {
  if (a.length_unit && b.length_unit && *a.length_unit != *b.length_unit) {
    const double factor = metres_per(*b.length_unit) / metres_per(*a.length_unit);
    adjustments.push_back(fmt::format("B rescaled from {} to A's {} (lengths x {:.6g})",
                                      unit_name(*b.length_unit), unit_name(*a.length_unit),
                                      factor));
    b = scaled_lengths(std::move(b), factor);
    b.length_unit = a.length_unit;
  }
  if (!same_joints_other_channels(a.skeleton, b.skeleton)) return {};
  std::vector<std::string> dropped;
  Result<Clip> conformed = conform_to(b, a, &dropped);
  if (!conformed) return conformed.error();
  adjustments.push_back(
      "B conformed to A's channels (each joint's local rotation as A's Euler angles, its "
      "translation on A's position channels)");
  for (const std::string& line : dropped) adjustments.push_back("B conformed: " + line);
  b = std::move(*conformed);
  return {};
}

std::string format_name(const std::string& path) {
  return builtin_formats().clip_reader(path)->name;
}

nlohmann::ordered_json json_input(const std::string& path, const Clip& clip) {
  return {{"file", path},
          {"format", format_name(path)},
          {"frame_time", clip.frame_time},
          {"length_unit", clip.length_unit ? nlohmann::ordered_json(unit_name(*clip.length_unit))
                                           : nlohmann::ordered_json(nullptr)}};
}

// A total's fields, `count_name` and `item_name` naming its items ("channels", "max_channel").
nlohmann::ordered_json json_total(const ComparisonTotal& total, const char* count_name,
                                  const char* item_name, const std::string& item) {
  nlohmann::ordered_json out;
  out[count_name] = total.count;
  out["max"] = total.max;
  out["rms"] = total.rms;
  out[item_name] =
      total.max_item < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(item);
  out["max_frame"] = total.max_frame;
  return out;
}

std::string channel_label(const Inputs& in, const ClipComparison& c, int item) {
  return item < 0 ? "" : in.a.channel_label(c.channels[static_cast<std::size_t>(item)].channel);
}
std::string joint_name(const Inputs& in, int joint) {
  return joint < 0 ? "" : in.a.skeleton.joints[static_cast<std::size_t>(joint)].name;
}
std::string marker_name(const ClipComparison& c, int item) {
  return item < 0 ? "" : c.markers[static_cast<std::size_t>(item)].name;
}

nlohmann::ordered_json json_totals(const Inputs& in, const ClipComparison& c) {
  nlohmann::ordered_json totals;
  totals["rotation"] =
      json_total(c.rotation, "channels", "max_channel", channel_label(in, c, c.rotation.max_item));
  totals["translation"] = json_total(c.translation, "channels", "max_channel",
                                     channel_label(in, c, c.translation.max_item));
  totals["world"] = json_total(c.world, "joints", "max_joint", joint_name(in, c.world.max_item));
  totals["markers"] =
      json_total(c.marker, "markers", "max_marker", marker_name(c, c.marker.max_item));
  totals["offset"]["max"] = c.max_offset_difference;
  totals["offset"]["max_joint"] = c.max_offset_joint < 0
                                      ? nlohmann::ordered_json(nullptr)
                                      : nlohmann::ordered_json(joint_name(in, c.max_offset_joint));
  return totals;
}

nlohmann::ordered_json json_channel(const Inputs& in, const ChannelComparison& channel) {
  const ChannelRef ref = in.a.channel_ref(channel.channel);
  return {{"channel", in.a.channel_label(channel.channel)},
          {"joint", joint_name(in, ref.joint)},
          {"type", channel_name(ref.type)},
          {"kind", kind_name(kind_of(ref.type))},
          {"max", channel.error.max},
          {"rms", channel.error.rms},
          {"max_frame", channel.error.max_frame},
          {"a_at_max", channel.a_at_max},
          {"b_at_max", channel.b_at_max}};
}

nlohmann::ordered_json json_joint(const Inputs& in, const JointComparison& joint) {
  return {{"joint", joint_name(in, joint.joint)},
          {"end_site", in.a.skeleton.joints[static_cast<std::size_t>(joint.joint)].end_site},
          {"max", joint.error.max},
          {"rms", joint.error.rms},
          {"max_frame", joint.error.max_frame},
          {"offset_difference", joint.offset_difference}};
}

nlohmann::ordered_json json_marker(const MarkerComparison& marker) {
  return {{"marker", marker.name},
          {"max", marker.error.max},
          {"rms", marker.error.rms},
          {"max_frame", marker.error.max_frame},
          {"frames_compared", marker.frames_compared},
          {"gaps_only_in_a", marker.gaps_only_in_a},
          {"gaps_only_in_b", marker.gaps_only_in_b},
          {"gaps_in_both", marker.gaps_in_both}};
}

// The keyfit.compare document (docs/compare-format.md).
void print_json(const Inputs& in, const ClipComparison& c) {
  nlohmann::ordered_json out;
  out["format"] = "keyfit.compare";
  out["version"] = 1;
  out["a"] = json_input(in.options.a, in.a);
  out["b"] = json_input(in.options.b, in.b);
  out["frames"] = c.frames;
  out["adjustments"] = in.adjustments;
  out["warnings"] = c.warnings;
  out["totals"] = json_totals(in, c);
  auto& channels = out["channels"] = nlohmann::ordered_json::array();
  for (const ChannelComparison& channel : c.channels) channels.push_back(json_channel(in, channel));
  auto& joints = out["joints"] = nlohmann::ordered_json::array();
  for (const JointComparison& joint : c.joints) joints.push_back(json_joint(in, joint));
  auto& markers = out["markers"] = nlohmann::ordered_json::array();
  for (const MarkerComparison& marker : c.markers) markers.push_back(json_marker(marker));
  fmt::print("{}\n", out.dump(2));
}

// "max 1.1345 deg (Hips.Zrotation, frame 611), rms 0.24641 deg"
void print_total(const char* title, const ComparisonTotal& total, const std::string& item,
                 const char* unit) {
  if (total.count == 0) return;
  fmt::print("{:<13}max {:.6g} {} ({}, frame {}), rms {:.6g} {}\n", title, total.max, unit, item,
             total.max_frame, total.rms, unit);
}

void print_channel_table(const Inputs& in, const ClipComparison& c, ChannelKind kind) {
  const auto& list = c.channels;
  std::vector<std::size_t> all = worst_first(
      list, [&](const ChannelComparison& x) { return in.a.channel_kind(x.channel) == kind; });
  if (all.empty()) return;
  const bool rotation = kind == ChannelKind::rotation;
  fmt::print("\n{}\n",
             shorten(all, in.options.top,
                     rotation ? "rotation channels, degrees" : "translation channels, units"));
  std::size_t width = 7;
  for (std::size_t i : all) width = std::max(width, in.a.channel_label(list[i].channel).size());
  fmt::print("{:<{}}  {:>12}  {:>12}  {:>7}  {:>12}  {:>12}\n", "channel", width, "max", "rms",
             "frame", "A there", "B there");
  for (std::size_t i : all) {
    const ChannelComparison& channel = list[i];
    fmt::print("{:<{}}  {:>12.6g}  {:>12.6g}  {:>7}  {:>12.6g}  {:>12.6g}\n",
               in.a.channel_label(channel.channel), width, channel.error.max, channel.error.rms,
               channel.error.max_frame, channel.a_at_max, channel.b_at_max);
  }
}

void print_joint_table(const Inputs& in, const ClipComparison& c) {
  std::vector<std::size_t> shown = worst_first(c.joints);
  if (shown.empty()) return;
  fmt::print("\n{}\n", shorten(shown, in.options.top, "joints, world-space distance in units"));
  std::size_t width = 5;
  for (std::size_t i : shown) width = std::max(width, joint_name(in, c.joints[i].joint).size());
  fmt::print("{:<{}}  {:>12}  {:>12}  {:>7}  {:>12}\n", "joint", width, "max", "rms", "frame",
             "offset diff");
  for (std::size_t i : shown) {
    const JointComparison& joint = c.joints[i];
    fmt::print("{:<{}}  {:>12.6g}  {:>12.6g}  {:>7}  {:>12.6g}\n", joint_name(in, joint.joint),
               width, joint.error.max, joint.error.rms, joint.error.max_frame,
               joint.offset_difference);
  }
}

void print_marker_table(const Inputs& in, const ClipComparison& c) {
  std::vector<std::size_t> shown = worst_first(c.markers);
  if (shown.empty()) return;
  fmt::print("\n{}\n",
             shorten(shown, in.options.top, "markers, distance in units at frames both saw"));
  std::size_t width = 6;
  for (std::size_t i : shown) width = std::max(width, c.markers[i].name.size());
  fmt::print("{:<{}}  {:>12}  {:>12}  {:>7}  {:>8}  {:>8}  {:>8}  {:>8}\n", "marker", width, "max",
             "rms", "frame", "compared", "gap in A", "gap in B", "in both");
  for (std::size_t i : shown) {
    const MarkerComparison& m = c.markers[i];
    fmt::print("{:<{}}  {:>12.6g}  {:>12.6g}  {:>7}  {:>8}  {:>8}  {:>8}  {:>8}\n", m.name, width,
               m.error.max, m.error.rms, m.error.max_frame, m.frames_compared, m.gaps_only_in_a,
               m.gaps_only_in_b, m.gaps_in_both);
  }
}

void print_summary(const Inputs& in, const ClipComparison& c) {
  fmt::print("A:           {} ({})\n", in.options.a, format_name(in.options.a));
  fmt::print("B:           {} ({})\n", in.options.b, format_name(in.options.b));
  for (const std::string& line : in.adjustments) fmt::print("adjusted:    {}\n", line);
  fmt::print("frames:      {}\n", c.frames);
  if (!c.channels.empty()) {
    fmt::print("channels:    {} ({} rotation, {} translation)\n", c.channels.size(),
               c.rotation.count, c.translation.count);
  }
  print_total("rotation:", c.rotation, channel_label(in, c, c.rotation.max_item), "deg");
  print_total("translation:", c.translation, channel_label(in, c, c.translation.max_item), "units");
  print_total("joints:", c.world, joint_name(in, c.world.max_item), "units");
  if (c.marker.count > 0) {
    const auto sum = [&](int MarkerComparison::*field) {
      return std::accumulate(c.markers.begin(), c.markers.end(), 0LL,
                             [&](long long s, const MarkerComparison& m) { return s + m.*field; });
    };
    fmt::print(
        "markers:     {} ({} samples compared; gaps in A only {}, in B only {}, in both {})\n",
        c.marker.count, sum(&MarkerComparison::frames_compared),
        sum(&MarkerComparison::gaps_only_in_a), sum(&MarkerComparison::gaps_only_in_b),
        sum(&MarkerComparison::gaps_in_both));
    print_total("marker:", c.marker, marker_name(c, c.marker.max_item), "units");
  }
  for (const std::string& warning : c.warnings) fmt::print("warning:     {}\n", warning);
}

int run_compare(const CompareOptions& options) {
  for (const std::string* input : {&options.a, &options.b}) {
    if (std::string unknown = unknown_clip_format(*input, "input"); !unknown.empty()) {
      return report_usage_error(unknown, "compare");
    }
  }
  if (std::string refusal = refuse_options(options); !refusal.empty()) {
    return report_usage_error(refusal, "compare");
  }
  Result<Clip> a = read_input(options.a, options.input_options);
  if (!a) return report_failure(a.error());
  Result<Clip> b = read_input(options.b, options.input_options);
  if (!b) return report_failure(b.error());
  std::vector<std::string> adjustments;
  settle_units(*a, *b, options.length_unit, adjustments);
  if (Status adjusted = adjust_b(*a, *b, adjustments); !adjusted) {
    return report_failure(Error{fmt::format("cannot compare {} (A) with {} (B): {}", options.a,
                                            options.b, adjusted.error().message)});
  }
  Result<ClipComparison> comparison = compare_clips(*a, *b);
  if (!comparison) {
    return report_failure(Error{fmt::format("cannot compare {} (A) with {} (B): {}", options.a,
                                            options.b, comparison.error().message)});
  }
  const Inputs in{options, *a, *b, adjustments};
  if (options.json) {
    print_json(in, *comparison);
    return kExitSuccess;
  }
  print_summary(in, *comparison);
  print_channel_table(in, *comparison, ChannelKind::rotation);
  print_channel_table(in, *comparison, ChannelKind::translation);
  print_joint_table(in, *comparison);
  print_marker_table(in, *comparison);
  return kExitSuccess;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* command = app.add_subcommand(
      "compare",
      "Print how two clips of the same skeleton differ: per channel (rotations modulo 360), per "
      "joint in world space, per marker; the frames where it is largest.");
  const std::string formats = builtin_formats().clip_reader_extensions();
  command->add_option("A", options->a, fmt::format("First clip ({})", formats))->required();
  command
      ->add_option("B", options->b, fmt::format("Second clip ({}); differences are B - A", formats))
      ->required();
  command->add_flag("--json", options->json,
                    "Print every figure as JSON instead (docs/compare-format.md)");
  command
      ->add_option("--top", options->top,
                   "Rows of each table, worst first; 0 for all (--json always has all)")
      ->type_name("N")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            int value = 0;
            if (!CLI::detail::lexical_cast(text, value) || value < 0) {
              return "expected a number of rows, 0 or more (0: all), got " + text;
            }
            return {};
          },
          "N"))
      ->default_val(20);
  add_input_options(*command, options->input_options);
  add_length_unit_option(*command, options->length_unit)
      ->description(
          "The length unit of an input that declares none (BVH): m, cm, mm, in or ft. auto (the "
          "default): guessed from the figure's standing height when the other input declares a "
          "unit (glTF: metres), else none. B is compared in A's unit");
  return {command, [options] { return run_compare(*options); }};
}

}  // namespace keyfit::cli
