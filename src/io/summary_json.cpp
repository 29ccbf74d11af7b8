#include "keyfit/io/summary_json.h"

#include <nlohmann/json.hpp>
#include <optional>

#include "contacts_json.h"
#include "keyfit/kinematics.h"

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

// The per-joint rules as given: unset bounds are left out.
Json joint_bounds_json(const std::vector<JointBoundsRule>& rules) {
  Json json = Json::array();
  for (const JointBoundsRule& rule : rules) {
    Json entry = {{"pattern", rule.pattern}};
    for (const auto& [key, value] :
         {std::pair{"rotation", rule.bounds.rotation},
          std::pair{"translation", rule.bounds.translation}, std::pair{"joint", rule.bounds.joint},
          std::pair{"marker", rule.bounds.marker}, std::pair{"contact", rule.contact_tolerance}}) {
      if (value) entry[key] = *value;
    }
    json.push_back(std::move(entry));
  }
  return json;
}

// Where a tolerance came from, and the pattern of the rule that set it (null: none).
void add_origin(Json& json, const ReduceSettings& settings, const ToleranceOrigin& origin) {
  json["tolerance_source"] = tolerance_source_name(origin.source);
  json["tolerance_rule"] =
      origin.rule >= 0 ? Json(settings.joint_bounds[origin.rule].pattern) : Json(nullptr);
}

// The settings of the method that ran; the translation floor as resolved for the clip's body.
Json settings_json(const ReduceSettings& settings, const Clip& target) {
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
          {"auto_translation_floor",
           settings.automatic.translation_floor_for(body_size(target.skeleton))},
          {"marker_tolerance", optional_number(settings.bounds.marker)},
          {"max_gap", settings.gaps.max_frames ? Json(*settings.gaps.max_frames) : Json(nullptr)},
          {"threads", settings.threads},
          {"forms", forms_json(settings.forms)},
          {"joint_bounds", joint_bounds_json(settings.joint_bounds)}};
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
  if (!paper) add_origin(json, reduction.settings, channel.tolerance_origin);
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
    Json entry = {{"marker", reduction.target.markers.names[marker.marker]},
                  {"jitter", marker.jitter},
                  {"tolerance", marker.tolerance},
                  {"keys", marker.keys},
                  {"seen", marker.seen},
                  {"rms", marker.rms},
                  {"max", marker.max},
                  {"max_frame", marker.max_frame},
                  {"gaps", marker.gaps},
                  {"bridged", marker.bridged},
                  {"filled_frames", marker.filled_frames}};
    add_origin(entry, reduction.settings, marker.tolerance_origin);
    markers.push_back(std::move(entry));
  }
  return {{"max_gap", reduction.settings.gaps.max_frames_at(reduction.target.frame_time)},
          {"markers", std::move(markers)},
          {"totals", kind_json(reduction.marker)}};
}

// The contacts found, per joint its spans and skating, and how close the curves kept them.
Json contact_figures(const Skeleton& skeleton, const ContactFigures& contacts) {
  Json joints = contacts_json::spans_by_joint(skeleton, contacts.spans, 0);
  for (std::size_t i = 0; i < contacts.input.size(); ++i) {
    const Skating& in = contacts.input[i];
    Json spans = std::move(joints[skeleton.joints[in.joint].name]);
    Json& joint = joints[skeleton.joints[in.joint].name];
    joint = {{"spans", std::move(spans)},
             {"contacts", in.contacts},
             {"frames", in.frames},
             {"skating_input", in.distance},
             {"skating_output",
              i < contacts.output.size() ? Json(contacts.output[i].distance) : Json(nullptr)}};
  }
  const bool measured = !contacts.output.empty();
  return {{"up_axis", std::string(1, "xyz"[contacts.up_axis])},
          {"tolerance", contacts.tolerance},
          {"kept", contacts.kept},
          {"joints", std::move(joints)},
          {"max_error", measured ? Json(contacts.max_error) : Json(nullptr)},
          {"max_error_frame", measured ? Json(contacts.max_error_frame) : Json(nullptr)}};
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
                   {"settings", settings_json(reduction.settings, reduction.target)},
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
  if (reduction.contacts) document["contacts"] = contact_figures(skeleton, *reduction.contacts);
  if (reduction.budget) document["budget"] = budget_json(reduction);
  // A name that is not UTF-8 (a Latin-1 file) gets U+FFFD rather than failing the run.
  return document.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace keyfit::summary_json
