#include "keyfit/io/summary_json.h"

#include <nlohmann/json.hpp>
#include <optional>

namespace keyfit::summary_json {
namespace {

using Json = nlohmann::ordered_json;

Json optional_number(const std::optional<double>& value) {
  return value ? Json(*value) : Json(nullptr);
}

Json paper_settings(const PaperOptions& paper) {
  return {{"smoothing_frames", optional_number(paper.initial.smoothing_frames)},
          {"hysteresis", paper.initial.hysteresis},
          {"jump_ratio", paper.initial.jump_ratio},
          {"frame_step", paper.frame_step},
          {"value_step", paper.value_step},
          {"tangent_frame_step", paper.tangent_frame_step},
          {"tangent_value_step", paper.tangent_value_step},
          {"accuracy", paper.accuracy},
          {"max_iterations", paper.max_iterations},
          {"refine_below", paper.refine_below},
          {"subdivision_tolerance", paper.subdivision_tolerance},
          {"fast", paper.fast}};
}

Json forms_json(const KeyForms& forms) {
  Json names = Json::array();
  if (forms.euler) names.push_back("euler");
  if (forms.quaternion) names.push_back("quaternion");
  return names;
}

// The settings of the method that ran.
Json settings_json(const ReduceSettings& settings) {
  if (settings.method == Method::paper) {
    return {{"threads", settings.threads}, {"paper", paper_settings(settings.paper)}};
  }
  return {{"rotation_tolerance", optional_number(settings.bounds.rotation)},
          {"translation_tolerance", optional_number(settings.bounds.translation)},
          {"joint_tolerance", optional_number(settings.bounds.joint)},
          {"keys", key_sharing_name(settings.keys)},
          {"curve", curve_model_name(settings.curve)},
          {"lowpass_hz", optional_number(settings.prefilter.lowpass_hz)},
          {"lowpass_order", settings.prefilter.lowpass_order},
          {"despike", settings.prefilter.despike},
          {"auto_tolerance_jitter", optional_number(settings.automatic.jitter_factor)},
          {"auto_rotation_floor", settings.automatic.rotation_floor},
          {"auto_translation_floor", settings.automatic.translation_floor},
          {"marker_tolerance", optional_number(settings.bounds.marker)},
          {"max_gap", settings.gaps.max_frames ? Json(*settings.gaps.max_frames) : Json(nullptr)},
          {"threads", settings.threads},
          {"forms", forms_json(settings.forms)}};
}

Json channel_json(const Reduction& reduction, const ChannelFigures& channel) {
  const bool paper = reduction.settings.method == Method::paper;
  Json json = {{"joint", reduction.target.skeleton.joints[channel.joint].name},
               {"channel", channel_name(channel.type)},
               {"kind", kind_name(channel.kind)},
               {"jitter", channel.jitter},
               {"tolerance", paper ? Json(nullptr) : Json(channel.tolerance)},
               {"keys", channel.keys},
               {"rms", channel.rms},
               {"max", channel.max},
               {"max_frame", channel.max_frame}};
  if (paper) {
    json["initial_keys"] = channel.initial_keys;
    json["iterations"] = channel.iterations;
  }
  if (reduction.settings.prefilter.despike && !paper) json["despiked"] = channel.despiked;
  return json;
}

// End sites have no name in BVH: they are called after their joint, as "<joint>_End".
std::string joint_label(const Skeleton& skeleton, int j) {
  const Joint& joint = skeleton.joints[j];
  if (!joint.name.empty() || joint.parent < 0) return joint.name;
  return skeleton.joints[joint.parent].name + "_End";
}

Json kind_json(const KindFigures& kind) {
  return {{"channels", kind.channels},
          {"keys", kind.keys},
          {"samples", kind.samples},
          {"rms", kind.rms},
          {"max", kind.max}};
}

Json method_figures(const Reduction& reduction) {
  if (reduction.settings.method == Method::paper) {
    return {{"initial_keys", reduction.initial_keys},
            {"iterations_mean", reduction.mean_iterations},
            {"iterations_max", reduction.max_iterations}};
  }
  return {{"max_joint_error", reduction.max_joint_error}, {"despiked", reduction.despiked}};
}

Json joints_json(const Skeleton& skeleton, const std::vector<JointError>& errors) {
  Json joints = Json::array();
  for (std::size_t j = 0; j < errors.size(); ++j) {
    const JointError& joint = errors[j];
    joints.push_back({{"joint", joint_label(skeleton, static_cast<int>(j))},
                      {"end_site", skeleton.joints[j].end_site},
                      {"rms", joint.rms},
                      {"max", joint.max},
                      {"max_frame", joint.max_frame}});
  }
  return joints;
}

Json track_json(const Skeleton& skeleton, const TrackFigures& track, std::string_view kind) {
  return {{"joint", skeleton.joints[track.joint].name},
          {"kind", kind},
          {"keys", track.keys},
          {"tolerance", track.tolerance},
          {"rms", track.rms},
          {"max", track.max},
          {"max_frame", track.max_frame}};
}

// The quaternion keys' figures: rotation errors are angles in degrees.
Json quaternion_json(const Skeleton& skeleton, const QuaternionReduction& q) {
  Json tracks = Json::array();
  for (const TrackFigures& track : q.rotations)
    tracks.push_back(track_json(skeleton, track, "rotation"));
  for (const TrackFigures& track : q.translations) {
    tracks.push_back(track_json(skeleton, track, "translation"));
  }
  return {{"tracks", std::move(tracks)},
          {"totals",
           {{"keys", q.total.keys},
            {"samples", q.total.samples},
            {"rotation", kind_json(q.rotation)},
            {"translation", kind_json(q.translation)}}},
          {"joints", joints_json(skeleton, q.joints)},
          {"max_joint_error", q.max_joint_error}};
}

// Per marker: 3D distances at the frames it was seen, and its gaps.
Json markers_json(const Reduction& reduction) {
  Json markers = Json::array();
  for (const MarkerFigures& marker : reduction.markers) {
    markers.push_back({{"marker", reduction.target.markers.names[marker.marker]},
                       {"jitter", marker.jitter},
                       {"tolerance", marker.tolerance},
                       {"keys", marker.keys},
                       {"seen", marker.seen},
                       {"rms", marker.rms},
                       {"max", marker.max},
                       {"max_frame", marker.max_frame},
                       {"gaps", marker.gaps},
                       {"bridged", marker.bridged},
                       {"filled_frames", marker.filled_frames}});
  }
  return {{"max_gap", reduction.settings.gaps.max_frames_at(reduction.target.frame_time)},
          {"markers", std::move(markers)},
          {"totals", kind_json(reduction.marker)}};
}

// The key budget asked (max_keys or share), the keys it allowed and the scale that met it.
Json budget_json(const Reduction& reduction) {
  const KeyBudget& asked = reduction.settings.budget;
  return {{"max_keys", asked.max_keys ? Json(*asked.max_keys) : Json(nullptr)},
          {"share", optional_number(asked.share)},
          {"allowed_keys", reduction.budget->max_keys},
          {"tolerance_scale", reduction.budget->tolerance_scale},
          {"fits", reduction.budget->fits}};
}

}  // namespace

std::string format(const Reduction& reduction, std::string_view input,
                   std::span<const Output> outputs) {
  Json channels = Json::array();
  for (const ChannelFigures& channel : reduction.channels) {
    if (reduction.settings.forms.euler) channels.push_back(channel_json(reduction, channel));
  }
  const Skeleton& skeleton = reduction.target.skeleton;
  const bool euler = reduction.settings.forms.euler;
  const Json totals = euler ? Json{{"keys", reduction.total.keys},
                                   {"samples", reduction.total.samples},
                                   {"rotation", kind_json(reduction.rotation)},
                                   {"translation", kind_json(reduction.translation)}}
                            : Json(nullptr);
  Json written = Json::array();
  for (const Output& output : outputs) {
    written.push_back({{"file", output.file}, {"format", output.format}, {"keys", output.keys}});
  }
  const std::optional<LengthUnit>& unit = reduction.keyed.length_unit;
  Json document = {{"format", "keyfit.summary"},
                   {"version", 1},
                   {"input", std::string(input)},
                   {"method", method_name(reduction.settings.method)},
                   {"settings", settings_json(reduction.settings)},
                   {"frames", reduction.target.frame_count},
                   {"frame_time", reduction.target.frame_time},
                   {"channels", std::move(channels)},
                   {"totals", totals},
                   {"joints", euler ? joints_json(skeleton, reduction.joints) : Json::array()},
                   {"method_figures", method_figures(reduction)},
                   {"seconds", reduction.seconds},
                   {"length_unit", unit ? Json(unit_name(*unit)) : Json(nullptr)},
                   {"outputs", std::move(written)}};
  if (reduction.quaternion)
    document["quaternion"] = quaternion_json(skeleton, *reduction.quaternion);
  if (!reduction.markers.empty()) document["markers"] = markers_json(reduction);
  if (reduction.budget) document["budget"] = budget_json(reduction);
  // A name that is not UTF-8 (a Latin-1 file) gets U+FFFD rather than failing the run.
  return document.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace keyfit::summary_json
