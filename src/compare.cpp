#include "keyfit/compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "keyfit/units.h"

namespace keyfit {
namespace {

std::vector<std::string> names_of(const Skeleton& skeleton, bool end_sites) {
  std::vector<std::string> names;
  for (const Joint& joint : skeleton.joints) {
    if (joint.end_site == end_sites) names.push_back(joint.name);
  }
  return names;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// "A has 31 joints, B 30: B lacks joint RightToe", when the counts differ.
std::optional<Error> count_difference(const std::vector<std::string>& a,
                                      const std::vector<std::string>& b, std::string_view what,
                                      std::string_view plural) {
  if (a.size() == b.size()) return std::nullopt;
  std::string message = fmt::format("A has {} {}, B {}", a.size(), plural, b.size());
  const bool b_fewer = b.size() < a.size();
  const std::vector<std::string>& more = b_fewer ? a : b;
  const std::vector<std::string>& fewer = b_fewer ? b : a;
  for (const std::string& name : more) {
    if (!contains(fewer, name)) {
      message += fmt::format(": {} lacks {} {}", b_fewer ? "B" : "A", what, name);
      break;
    }
  }
  return Error{message};
}

std::string channel_list(const Joint& joint) {
  if (joint.channels.empty()) return "none";
  std::string out;
  for (ChannelType type : joint.channels) {
    if (!out.empty()) out += ' ';
    out += channel_name(type);
  }
  return out;
}

std::string parent_name(const Skeleton& skeleton, const Joint& joint) {
  return joint.parent < 0 ? "none (the root)"
                          : skeleton.joints[static_cast<std::size_t>(joint.parent)].name;
}

// The first way joint j differs between A and B, given that both have as many joints.
std::optional<Error> joint_difference(const Skeleton& a, const Skeleton& b, std::size_t j) {
  const Joint& ja = a.joints[j];
  const Joint& jb = b.joints[j];
  if (ja.name != jb.name) {
    const bool elsewhere = contains(names_of(b, ja.end_site), ja.name);
    return Error{elsewhere ? fmt::format("joint {} is {} in A, {} in B: the joints must come in "
                                         "the same order",
                                         j, ja.name, jb.name)
                           : fmt::format("B lacks joint {} (A's joint {}; B has {} there)", ja.name,
                                         j, jb.name)};
  }
  if (ja.end_site != jb.end_site) {
    return Error{fmt::format("joint {}: an end site in {} only", ja.name, ja.end_site ? "A" : "B")};
  }
  if (parent_name(a, ja) != parent_name(b, jb)) {
    return Error{fmt::format("joint {}: parents differ: A {}, B {}", ja.name, parent_name(a, ja),
                             parent_name(b, jb))};
  }
  if (ja.channels != jb.channels) {
    return Error{fmt::format("joint {}: channels differ: A {}, B {}", ja.name, channel_list(ja),
                             channel_list(jb))};
  }
  return std::nullopt;
}

Status check_skeletons(const Skeleton& a, const Skeleton& b) {
  if (a.joints.empty() != b.joints.empty()) {
    return Error{fmt::format("{} has no skeleton (markers only), {} has {} joints",
                             a.joints.empty() ? "A" : "B", a.joints.empty() ? "B" : "A",
                             names_of(a.joints.empty() ? b : a, false).size())};
  }
  if (auto error = count_difference(names_of(a, false), names_of(b, false), "joint", "joints")) {
    return *error;
  }
  if (auto error =
          count_difference(names_of(a, true), names_of(b, true), "end site", "end sites")) {
    return *error;
  }
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    if (auto error = joint_difference(a, b, j)) return *error;
  }
  return {};
}

Status check_markers(const Markers& a, const Markers& b) {
  if (auto error = count_difference(a.names, b.names, "marker", "markers")) return *error;
  for (const std::string& name : a.names) {
    if (!contains(b.names, name)) return Error{fmt::format("B lacks marker {}", name)};
  }
  return {};
}

Status check_comparable(const Clip& a, const Clip& b) {
  if (Status skeletons = check_skeletons(a.skeleton, b.skeleton); !skeletons) return skeletons;
  if (Status markers = check_markers(a.markers, b.markers); !markers) return markers;
  if (a.frame_count != b.frame_count) {
    return Error{fmt::format("A has {} frames, B {}", a.frame_count, b.frame_count)};
  }
  return {};
}

// Folds one item (its max, frame and mean square over `samples` samples) into a total.
void add_to_total(ComparisonTotal& total, double& squares, long long& samples, int item,
                  const JointError& error, long long item_samples) {
  ++total.count;
  squares += error.rms * error.rms * static_cast<double>(item_samples);
  samples += item_samples;
  if (total.max_item < 0 || error.max > total.max) {
    total.max = error.max;
    total.max_item = item;
    total.max_frame = error.max_frame;
  }
  total.rms = samples > 0 ? std::sqrt(squares / static_cast<double>(samples)) : 0.0;
}

JointError as_joint_error(const ChannelError& error) {
  return {error.max, error.rms, error.max_frame};
}

void compare_channels(const Clip& a, const Clip& b, ClipComparison& out) {
  double squares[2] = {0, 0};
  long long samples[2] = {0, 0};
  for (int c = 0; c < a.channel_count(); ++c) {
    const ChannelKind kind = a.channel_kind(c);
    ChannelComparison channel{c, channel_error(a.channel(c), b.channel(c), kind)};
    const auto frame = static_cast<std::size_t>(channel.error.max_frame);
    channel.a_at_max = a.channel(c)[frame];
    channel.b_at_max = b.channel(c)[frame];
    const int k = kind == ChannelKind::rotation ? 1 : 0;
    add_to_total(k ? out.rotation : out.translation, squares[k], samples[k],
                 static_cast<int>(out.channels.size()), as_joint_error(channel.error),
                 a.frame_count);
    out.channels.push_back(channel);
  }
}

void compare_joints(const Clip& a, const Clip& b, ClipComparison& out) {
  const std::vector<JointError> errors = joint_errors(a, b);
  double squares = 0;
  long long samples = 0;
  for (std::size_t j = 0; j < errors.size(); ++j) {
    const auto& oa = a.skeleton.joints[j].offset;
    const auto& ob = b.skeleton.joints[j].offset;
    const double offset = std::hypot(ob[0] - oa[0], ob[1] - oa[1], ob[2] - oa[2]);
    const int index = static_cast<int>(j);
    add_to_total(out.world, squares, samples, index, errors[j], a.frame_count);
    out.joints.push_back({index, errors[j], offset});
    if (offset > out.max_offset_difference) {
      out.max_offset_difference = offset;
      out.max_offset_joint = index;
    }
  }
}

MarkerComparison compare_marker(const Clip& a, int ma, const Clip& b, int mb) {
  MarkerComparison out;
  out.name = a.markers.names[static_cast<std::size_t>(ma)];
  out.b_index = mb;
  const auto seen_a = a.marker_valid(ma);
  const auto seen_b = b.marker_valid(mb);
  double squares = 0;
  for (int f = 0; f < a.frame_count; ++f) {
    const auto i = static_cast<std::size_t>(f);
    if (!seen_a[i] || !seen_b[i]) {
      ++(seen_a[i] ? out.gaps_only_in_b : seen_b[i] ? out.gaps_only_in_a : out.gaps_in_both);
      continue;
    }
    double sum = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double d = b.marker_channel(mb, axis)[i] - a.marker_channel(ma, axis)[i];
      sum += d * d;
    }
    const double distance = std::sqrt(sum);
    squares += sum;
    ++out.frames_compared;
    if (distance > out.error.max) {
      out.error.max = distance;
      out.error.max_frame = f;
    }
  }
  if (out.frames_compared > 0) out.error.rms = std::sqrt(squares / out.frames_compared);
  return out;
}

void compare_markers(const Clip& a, const Clip& b, ClipComparison& out) {
  double squares = 0;
  long long samples = 0;
  for (int m = 0; m < a.markers.count(); ++m) {
    const auto at = std::find(b.markers.names.begin(), b.markers.names.end(),
                              a.markers.names[static_cast<std::size_t>(m)]);
    const int mb = static_cast<int>(at - b.markers.names.begin());
    MarkerComparison marker = compare_marker(a, m, b, mb);
    add_to_total(out.marker, squares, samples, m, marker.error, marker.frames_compared);
    out.markers.push_back(std::move(marker));
  }
}

void add_warnings(const Clip& a, const Clip& b, ClipComparison& out) {
  if (std::abs(a.frame_time - b.frame_time) > 1e-9 * std::max(a.frame_time, b.frame_time)) {
    out.warnings.push_back(fmt::format(
        "frame times differ: A {:.9g} s ({:.6g} fps), B {:.9g} s ({:.6g} fps); compared frame by "
        "frame",
        a.frame_time, 1.0 / a.frame_time, b.frame_time, 1.0 / b.frame_time));
  }
  if (a.length_unit && b.length_unit && *a.length_unit != *b.length_unit) {
    out.warnings.push_back(fmt::format(
        "length units differ: A declares {}, B {}; lengths are compared as the files store them",
        unit_name(*a.length_unit), unit_name(*b.length_unit)));
  }
  if (out.max_offset_joint >= 0) {
    out.warnings.push_back(fmt::format(
        "joint offsets differ (most: {}, by {:.6g} units); world positions pose each clip with "
        "its own offsets",
        a.skeleton.joints[static_cast<std::size_t>(out.max_offset_joint)].name,
        out.max_offset_difference));
  }
}

}  // namespace

Result<ClipComparison> compare_clips(const Clip& a, const Clip& b) {
  // Invalid clips would be read out of bounds below; readers give valid ones.
  if (Status valid = validate_clip(a); !valid) return Error{"A: " + valid.error().message};
  if (Status valid = validate_clip(b); !valid) return Error{"B: " + valid.error().message};
  if (Status comparable = check_comparable(a, b); !comparable) return comparable.error();
  ClipComparison out;
  out.frames = a.frame_count;
  compare_channels(a, b, out);
  compare_joints(a, b, out);
  compare_markers(a, b, out);
  add_warnings(a, b, out);
  return out;
}

}  // namespace keyfit
