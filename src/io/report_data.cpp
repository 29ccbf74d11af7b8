#include "io/report_data.h"

#include <cmath>
#include <limits>
#include <vector>

#include "io/base64.h"
#include "keyfit/kinematics.h"
#include "keyfit/reduce.h"

namespace keyfit::report_html {
namespace {

using Json = nlohmann::ordered_json;

// End sites are named after their joint, as in the summary file.
std::string joint_label(const Skeleton& skeleton, int j) {
  const Joint& joint = skeleton.joints[j];
  if (!joint.name.empty() || joint.parent < 0) return joint.name;
  return skeleton.joints[joint.parent].name + "_End";
}

// What the page's forward kinematics needs (kinematics.h's convention).
Json joints_json(const Skeleton& skeleton) {
  Json joints = Json::array();
  for (int j = 0; j < static_cast<int>(skeleton.joints.size()); ++j) {
    const Joint& joint = skeleton.joints[j];
    Json channels = Json::array();
    for (ChannelType type : joint.channels) channels.push_back(channel_name(type));
    joints.push_back({{"name", joint_label(skeleton, j)},
                      {"parent", joint.parent},
                      {"end_site", joint.end_site},
                      {"offset", joint.offset},
                      {"channels", std::move(channels)},
                      {"channel_offset", joint.channel_offset},
                      {"rotation_order", joint.rotation_order}});
  }
  return joints;
}

// Every joint's world position at a few frames, x y z joint by joint, for the page's tests:
// the page computes the positions at every frame itself, which keeps the file small.
Json world_positions(const Clip& clip, const std::vector<int>& frames) {
  Json all = Json::array();
  std::vector<Eigen::Vector3d> world;
  for (int f : frames) {
    joint_positions(clip, f, world);
    for (const Eigen::Vector3d& p : world) all.insert(all.end(), {p.x(), p.y(), p.z()});
  }
  return all;
}

std::string key_data(const std::vector<Key>& keys) {
  std::vector<double> numbers;
  numbers.reserve(6 * keys.size());
  for (const Key& k : keys) {
    numbers.insert(numbers.end(),
                   {k.frame, k.value, k.in.frame, k.in.value, k.out.frame, k.out.value});
  }
  return io::base64_float64(numbers);
}

Json channel_json(const Reduction& reduction, int c, const std::string& length_unit) {
  const Clip& clip = reduction.target;
  const ChannelFigures& figures = reduction.channels[c];
  const bool rotation = figures.kind == ChannelKind::rotation;
  const std::span<const double> data = clip.channel(c);
  return {{"label", clip.channel_label(c)},
          {"joint", figures.joint},
          {"channel", channel_name(figures.type)},
          {"kind", kind_name(figures.kind)},
          {"unit", rotation ? std::string("deg") : length_unit},
          {"jitter", figures.jitter},
          {"tolerance", figures.tolerance},
          {"keys", figures.keys},
          {"rms", figures.rms},
          {"max", figures.max},
          {"max_frame", figures.max_frame},
          {"data", io::base64_float32(data)},
          {"key_data", key_data(reduction.keyed.channels[c].keys)}};
}

Json span_json(const MarkerSpan& span) {
  std::vector<double> numbers;
  numbers.reserve(10 * span.keys.size());
  for (const MarkerKey& k : span.keys) {
    numbers.push_back(k.frame);
    numbers.insert(numbers.end(), k.value.begin(), k.value.end());
    numbers.insert(numbers.end(), k.in_slope.begin(), k.in_slope.end());
    numbers.insert(numbers.end(), k.out_slope.begin(), k.out_slope.end());
  }
  return {{"first", span.first}, {"last", span.last}, {"key_data", io::base64_float64(numbers)}};
}

Json markers_json(const Reduction& reduction) {
  Json markers = Json::array();
  for (const MarkerFigures& figures : reduction.markers) {
    Json spans = Json::array();
    for (const MarkerSpan& span : reduction.keyed.markers[figures.marker].spans) {
      spans.push_back(span_json(span));
    }
    markers.push_back(
        {{"name", reduction.target.markers.names[figures.marker]},
         {"jitter", std::hypot(figures.jitter[0], figures.jitter[1], figures.jitter[2])},
         {"tolerance", figures.tolerance},
         {"keys", figures.keys},
         {"seen", figures.seen},
         {"gaps", figures.gaps},
         {"bridged", figures.bridged},
         {"rms", figures.rms},
         {"max", figures.max},
         {"max_frame", figures.max_frame},
         {"spans", std::move(spans)}});
  }
  return markers;
}

// The markers' data frame-major, NaN where a marker was not seen (the clip stores 0 there).
std::string marker_positions(const Clip& clip) {
  const int count = clip.markers.count();
  std::vector<double> all;
  all.reserve(3 * static_cast<std::size_t>(count) * static_cast<std::size_t>(clip.frame_count));
  for (int f = 0; f < clip.frame_count; ++f) {
    for (int m = 0; m < count; ++m) {
      const bool seen = clip.marker_valid(m)[f] != 0;
      for (int axis = 0; axis < 3; ++axis) {
        all.push_back(seen ? clip.marker_channel(m, axis)[f]
                           : std::numeric_limits<double>::quiet_NaN());
      }
    }
  }
  return io::base64_float32(all);
}

}  // namespace

nlohmann::ordered_json report_data(const Reduction& reduction, const ReportInput& input) {
  const Clip& clip = reduction.target;
  const std::string unit =
      clip.length_unit ? std::string(unit_name(*clip.length_unit)) : std::string("units");
  Json data = {{"format", "keyfit.report"},
               {"version", 1},
               {"input", input.name},
               {"frames", clip.frame_count},
               {"frame_time", clip.frame_time},
               {"unit", unit},
               {"up", clip.skeleton.joints.empty() ? "z" : "y"},
               {"summary", Json::parse(summary_json::format(reduction, input.name, input.outputs))},
               {"joints", joints_json(clip.skeleton)}};
  if (!clip.skeleton.joints.empty()) {
    const std::vector<int> frames = {0, clip.frame_count / 2, clip.frame_count - 1};
    data["check_positions"] = {{"frames", frames},
                               {"data", world_positions(clip, frames)},
                               {"fitted", world_positions(sample_reduction(reduction), frames)}};
  }
  Json channels = Json::array();
  for (int c = 0; c < clip.channel_count(); ++c)
    channels.push_back(channel_json(reduction, c, unit));
  data["channels"] = std::move(channels);
  data["markers"] = markers_json(reduction);
  data["marker_data"] = marker_positions(clip);
  return data;
}

}  // namespace keyfit::report_html
