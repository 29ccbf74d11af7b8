#include "keyfit/io/keys_json.h"

#include <fmt/format.h>

#include <climits>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "builtin_formats.h"
#include "json_depth.h"
#include "keyfit/io/file.h"

namespace keyfit::keys_json {

using Json = nlohmann::ordered_json;

namespace {

// Markers' keys share frames across x, y and z; slopes are per frame (the hermite model).
Json markers_json(const std::vector<MarkerKeys>& markers) {
  Json out = Json::array();
  for (const MarkerKeys& marker : markers) {
    Json spans = Json::array();
    for (const MarkerSpan& span : marker.spans) {
      Json keys = Json::array();
      for (const MarkerKey& key : span.keys) {
        keys.push_back({{"frame", key.frame},
                        {"value", key.value},
                        {"in", key.in_slope},
                        {"out", key.out_slope}});
      }
      spans.push_back({{"first", span.first}, {"last", span.last}, {"keys", std::move(keys)}});
    }
    out.push_back({{"name", marker.name}, {"spans", std::move(spans)}});
  }
  return out;
}

}  // namespace

std::string format(const KeyedClip& keyed) {
  Json skeleton = Json::array();
  for (const Joint& joint : keyed.skeleton.joints) {
    Json channels = Json::array();
    for (ChannelType type : joint.channels) channels.push_back(channel_name(type));
    Json entry = {{"name", joint.name},
                  {"parent", joint.parent},
                  {"offset", {joint.offset[0], joint.offset[1], joint.offset[2]}},
                  {"channels", std::move(channels)}};
    if (joint.end_site) entry["end_site"] = true;
    skeleton.push_back(std::move(entry));
  }
  Json channels = Json::array();
  for (std::size_t c = 0; c < keyed.channels.size(); ++c) {
    const ChannelRef ref = keyed.skeleton.channel_ref(static_cast<int>(c));
    Json keys = Json::array();
    for (const Key& key : keyed.channels[c].keys) {
      keys.push_back({{"frame", key.frame},
                      {"value", key.value},
                      {"in", {key.in.frame, key.in.value}},
                      {"out", {key.out.frame, key.out.value}}});
    }
    channels.push_back({{"joint", keyed.skeleton.joints[ref.joint].name},
                        {"channel", channel_name(ref.type)},
                        {"keys", std::move(keys)}});
  }
  Json document = {{"format", "keyfit.keys"},
                   {"version", 1},
                   {"source", keyed.source},
                   {"frame_time", keyed.frame_time},
                   {"frame_count", keyed.frame_count}};
  if (keyed.length_unit) document["length_unit"] = unit_name(*keyed.length_unit);
  document["skeleton"] = std::move(skeleton);
  document["channels"] = std::move(channels);
  if (!keyed.markers.empty()) document["markers"] = markers_json(keyed.markers);
  return document.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

namespace {

// Where a value sits in the document, for messages: "channels[2].keys[0].in".
std::string member_path(std::string_view parent, std::string_view member) {
  return parent.empty() ? std::string(member) : fmt::format("{}.{}", parent, member);
}
std::string index_path(std::string_view parent, std::size_t index) {
  return fmt::format("{}[{}]", parent, index);
}

std::string_view kind_of_value(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "a number";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::object:
      return "an object";
    default:
      break;
  }
  return "something else";
}

std::optional<ChannelType> channel_named(std::string_view name) {
  for (int i = 0; i < 6; ++i) {
    const auto type = static_cast<ChannelType>(i);
    if (channel_name(type) == name) return type;
  }
  return std::nullopt;
}

class DocumentReader {
 public:
  explicit DocumentReader(const ReadLimits& limits) : limits_(limits) {}

  Result<KeyedClip> read(const Json& document, const Skeleton* given) {
    if (!document.is_object()) {
      return Error{fmt::format("not a keyfit key file: the document is {}, not an object",
                               kind_of_value(document))};
    }
    Result<const Json*> format = member(document, "", "format");
    if (!format) return format.error();
    if (!(*format)->is_string() || (*format)->get_ref<const std::string&>() != "keyfit.keys") {
      return Error{"format: not a keyfit key file (\"format\" is not \"keyfit.keys\")"};
    }
    Result<long long> version = integer(document, "", "version", LLONG_MIN, LLONG_MAX);
    if (!version) return version.error();
    if (*version != 1) {
      return Error{fmt::format("version: unsupported version {}; expected 1", *version)};
    }
    KeyedClip keyed;
    Result<std::string> source = name(document, "", "source");
    if (!source) return source.error();
    keyed.source = std::move(*source);
    Result<double> frame_time = number(document, "", "frame_time");
    if (!frame_time) return frame_time.error();
    if (!(*frame_time > 0)) {
      return Error{
          fmt::format("frame_time: expected a positive number of seconds, found {}", *frame_time)};
    }
    keyed.frame_time = *frame_time;
    Result<long long> frame_count = integer(document, "", "frame_count", 1, INT_MAX);
    if (!frame_count) return frame_count.error();
    keyed.frame_count = static_cast<int>(*frame_count);
    if (const auto unit = document.find("length_unit"); unit != document.end()) {
      const std::optional<LengthUnit> named =
          unit->is_string() ? length_unit_named(unit->get_ref<const std::string&>()) : std::nullopt;
      if (!named) return Error{"length_unit: expected \"mm\", \"cm\", \"m\", \"in\" or \"ft\""};
      keyed.length_unit = named;
    }
    if (given) {
      keyed.skeleton = *given;
    } else {
      Result<Skeleton> skeleton = read_skeleton(document);
      if (!skeleton) return skeleton.error();
      keyed.skeleton = std::move(*skeleton);
    }
    const long long channel_count = keyed.skeleton.channel_count();
    if (channel_count > 0 && keyed.frame_count > limits_.max_samples / channel_count) {
      return Error{
          fmt::format("frame_count: {} frames of {} channels are more than the limit of {} samples",
                      keyed.frame_count, channel_count, limits_.max_samples)};
    }
    if (Status channels = read_channels(document, keyed); !channels) return channels.error();
    if (Status markers = read_markers(document, keyed); !markers) return markers.error();
    if (Status valid = validate_keyed_clip(keyed); !valid) return valid.error();
    return keyed;
  }

 private:
  static Result<const Json*> member(const Json& object, std::string_view where,
                                    std::string_view key) {
    const auto found = object.find(key);
    if (found == object.end()) {
      return Error{fmt::format("{}: missing", member_path(where, key))};
    }
    return &*found;
  }

  static Result<double> number_value(const Json& value, const std::string& where) {
    if (!value.is_number()) {
      return Error{fmt::format("{}: expected a number, found {}", where, kind_of_value(value))};
    }
    const double number = value.get<double>();
    if (!std::isfinite(number)) return Error{fmt::format("{}: not a finite number", where)};
    return number;
  }

  static Result<double> number(const Json& object, std::string_view where, std::string_view key) {
    Result<const Json*> value = member(object, where, key);
    if (!value) return value.error();
    return number_value(**value, member_path(where, key));
  }

  static Result<long long> integer(const Json& object, std::string_view where, std::string_view key,
                                   long long low, long long high) {
    Result<const Json*> found = member(object, where, key);
    if (!found) return found.error();
    const Json& value = **found;
    const std::string path = member_path(where, key);
    if (!value.is_number_integer()) {
      return Error{
          fmt::format("{}: expected a whole number, found {}", path, kind_of_value(value))};
    }
    // nlohmann_json keeps a number without a minus sign as unsigned, one with it as signed.
    bool in_range = false;
    if (value.is_number_unsigned()) {
      const std::uint64_t n = value.get<std::uint64_t>();
      in_range = high >= 0 && n <= static_cast<std::uint64_t>(high) &&
                 (low <= 0 || n >= static_cast<std::uint64_t>(low));
    } else {
      const std::int64_t n = value.get<std::int64_t>();
      in_range = n >= low && n <= high;
    }
    if (!in_range) {
      return Error{fmt::format("{}: expected a whole number from {} to {}", path, low, high)};
    }
    return value.is_number_unsigned() ? static_cast<long long>(value.get<std::uint64_t>())
                                      : static_cast<long long>(value.get<std::int64_t>());
  }

  Result<std::string> string_value(const Json& value, const std::string& where) const {
    if (!value.is_string()) {
      return Error{fmt::format("{}: expected a string, found {}", where, kind_of_value(value))};
    }
    const auto& text = value.get_ref<const std::string&>();
    if (text.size() > limits_.max_name_bytes) {
      return Error{fmt::format("{}: a name of {} bytes is longer than the limit of {} bytes", where,
                               text.size(), limits_.max_name_bytes)};
    }
    return text;
  }

  Result<std::string> name(const Json& object, std::string_view where, std::string_view key) const {
    Result<const Json*> value = member(object, where, key);
    if (!value) return value.error();
    return string_value(**value, member_path(where, key));
  }

  static Result<const Json*> array(const Json& object, std::string_view where,
                                   std::string_view key) {
    Result<const Json*> value = member(object, where, key);
    if (!value) return value;
    if (!(*value)->is_array()) {
      return Error{fmt::format("{}: expected an array, found {}", member_path(where, key),
                               kind_of_value(**value))};
    }
    return value;
  }

  static Result<Vec2> tangent(const Json& key, std::string_view where, std::string_view which) {
    Result<const Json*> found = member(key, where, which);
    if (!found) return found.error();
    const Json& value = **found;
    const std::string path = member_path(where, which);
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
      return Error{fmt::format("{}: expected an array of two numbers, (frames, value)", path)};
    }
    Result<double> frames = number_value(value[0], index_path(path, 0));
    if (!frames) return frames.error();
    Result<double> change = number_value(value[1], index_path(path, 1));
    if (!change) return change.error();
    return Vec2{*frames, *change};
  }

  Result<Skeleton> read_skeleton(const Json& document) const {
    if (document.find("skeleton") == document.end()) {
      return Error{
          "skeleton: missing; a key file without its skeleton can only be read with the clip it "
          "was fitted to"};
    }
    Result<const Json*> entries = array(document, "", "skeleton");
    if (!entries) return entries.error();
    const Json& joints = **entries;
    if (joints.empty()) {
      if (document.contains("markers")) return Skeleton{};  // markers alone (a C3D's)
      return Error{"skeleton: the skeleton has no joints"};
    }
    if (joints.size() > static_cast<std::size_t>(std::max(limits_.max_joints, 0))) {
      return Error{fmt::format("skeleton: {} joints are more than the limit of {}", joints.size(),
                               limits_.max_joints)};
    }
    Skeleton skeleton;
    skeleton.joints.reserve(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const std::string where = index_path("skeleton", j);
      const Json& entry = joints[j];
      if (!entry.is_object()) {
        return Error{fmt::format("{}: expected an object, found {}", where, kind_of_value(entry))};
      }
      Joint joint;
      Result<std::string> joint_name = name(entry, where, "name");
      if (!joint_name) return joint_name.error();
      joint.name = std::move(*joint_name);
      Result<long long> parent =
          integer(entry, where, "parent", j == 0 ? -1 : 0, static_cast<long long>(j) - 1);
      if (!parent) {
        return Error{
            fmt::format("{}.parent: expected {}", where,
                        j == 0 ? std::string("-1 (the first joint is the root)")
                               : fmt::format("the index of an earlier joint, 0 to {}", j - 1))};
      }
      joint.parent = static_cast<int>(*parent);
      Result<const Json*> offset = member(entry, where, "offset");
      if (!offset) return offset.error();
      if (!(*offset)->is_array() || (*offset)->size() != 3) {
        return Error{fmt::format("{}.offset: expected an array of three numbers", where)};
      }
      for (std::size_t a = 0; a < 3; ++a) {
        Result<double> value = number_value((**offset)[a], index_path(where + ".offset", a));
        if (!value) return value.error();
        joint.offset[a] = *value;
      }
      Result<const Json*> channels = array(entry, where, "channels");
      if (!channels) return channels.error();
      if ((*channels)->size() > 6) {
        return Error{fmt::format("{}.channels: {} channels; a joint has at most 6", where,
                                 (*channels)->size())};
      }
      for (std::size_t c = 0; c < (*channels)->size(); ++c) {
        const Json& channel = (**channels)[c];
        const std::optional<ChannelType> type =
            channel.is_string() ? channel_named(channel.get_ref<const std::string&>())
                                : std::nullopt;
        if (!type) {
          return Error{fmt::format(
              "{}: expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation",
              index_path(where + ".channels", c))};
        }
        joint.channels.push_back(*type);
      }
      if (const auto end_site = entry.find("end_site"); end_site != entry.end()) {
        if (!end_site->is_boolean()) {
          return Error{fmt::format("{}.end_site: expected true or false, found {}", where,
                                   kind_of_value(*end_site))};
        }
        joint.end_site = end_site->get<bool>();
      }
      skeleton.joints.push_back(std::move(joint));
    }
    finalize_skeleton(skeleton);
    if (Status valid = validate_skeleton(skeleton); !valid) {
      return Error{fmt::format("skeleton: {}", valid.error().message)};
    }
    return skeleton;
  }

  Status read_channels(const Json& document, KeyedClip& keyed) const {
    Result<const Json*> found = array(document, "", "channels");
    if (!found) return found.error();
    const Json& channels = **found;
    const int expected = keyed.skeleton.channel_count();
    if (channels.size() != static_cast<std::size_t>(expected)) {
      return Error{
          fmt::format("channels: expected {} channels (one per channel of the skeleton), "
                      "found {}",
                      expected, channels.size())};
    }
    // Count the keys before storing any.
    long long total = 0;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const std::string where = index_path("channels", c);
      if (!channels[c].is_object()) {
        return Error{
            fmt::format("{}: expected an object, found {}", where, kind_of_value(channels[c]))};
      }
      Result<const Json*> keys = array(channels[c], where, "keys");
      if (!keys) return keys.error();
      total += static_cast<long long>((*keys)->size());
    }
    if (total > limits_.max_keys) {
      return Error{
          fmt::format("channels: {} keys are more than the limit of {}", total, limits_.max_keys)};
    }
    keyed.channels.reserve(channels.size());
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const std::string where = index_path("channels", c);
      const Json& channel = channels[c];
      const ChannelRef ref = keyed.skeleton.channel_ref(static_cast<int>(c));
      const std::string& joint = keyed.skeleton.joints[static_cast<std::size_t>(ref.joint)].name;
      Result<std::string> joint_name = name(channel, where, "joint");
      if (!joint_name) return joint_name.error();
      Result<std::string> channel_label = name(channel, where, "channel");
      if (!channel_label) return channel_label.error();
      if (*joint_name != joint || *channel_label != channel_name(ref.type)) {
        return Error{fmt::format("channel {} should be {}.{}", c, joint, channel_name(ref.type))};
      }
      const Json& keys = channel["keys"];
      if (keys.empty()) return Error{fmt::format("{}.keys: the channel has no keys", where)};
      KeyedChannel out;
      out.keys.reserve(keys.size());
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const std::string key_path = index_path(where + ".keys", k);
        const Json& key = keys[k];
        if (!key.is_object()) {
          return Error{
              fmt::format("{}: expected an object, found {}", key_path, kind_of_value(key))};
        }
        Result<double> frame = number(key, key_path, "frame");
        if (!frame) return frame.error();
        Result<double> value = number(key, key_path, "value");
        if (!value) return value.error();
        Result<Vec2> in = tangent(key, key_path, "in");
        if (!in) return in.error();
        Result<Vec2> out_tangent = tangent(key, key_path, "out");
        if (!out_tangent) return out_tangent.error();
        out.keys.push_back({*frame, *value, *in, *out_tangent});
      }
      keyed.channels.push_back(std::move(out));
    }
    return {};
  }

  static Result<std::array<double, 3>> triple(const Json& object, std::string_view where,
                                              std::string_view key) {
    Result<const Json*> found = member(object, where, key);
    if (!found) return found.error();
    const Json& value = **found;
    const std::string path = member_path(where, key);
    if (!value.is_array() || value.size() != 3) {
      return Error{fmt::format("{}: expected an array of three numbers, (x, y, z)", path)};
    }
    std::array<double, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      Result<double> n = number_value(value[i], index_path(path, i));
      if (!n) return n.error();
      out[i] = *n;
    }
    return out;
  }

  Result<MarkerSpan> read_span(const Json& span, const std::string& where, long long& keys) const {
    if (!span.is_object()) {
      return Error{fmt::format("{}: expected an object, found {}", where, kind_of_value(span))};
    }
    MarkerSpan out;
    Result<long long> first = integer(span, where, "first", 0, INT_MAX);
    if (!first) return first.error();
    Result<long long> last = integer(span, where, "last", 0, INT_MAX);
    if (!last) return last.error();
    out.first = static_cast<int>(*first);
    out.last = static_cast<int>(*last);
    Result<const Json*> found = array(span, where, "keys");
    if (!found) return found.error();
    keys += static_cast<long long>((*found)->size());
    if (keys > limits_.max_keys) {
      return Error{fmt::format("{}.keys: more keys than the limit of {}", where, limits_.max_keys)};
    }
    out.keys.reserve((*found)->size());
    for (std::size_t k = 0; k < (*found)->size(); ++k) {
      const std::string key_path = index_path(where + ".keys", k);
      const Json& key = (**found)[k];
      if (!key.is_object()) {
        return Error{fmt::format("{}: expected an object, found {}", key_path, kind_of_value(key))};
      }
      MarkerKey& to = out.keys.emplace_back();
      Result<double> frame = number(key, key_path, "frame");
      if (!frame) return frame.error();
      to.frame = *frame;
      for (auto [field, slot] : {std::pair{"value", &to.value}, std::pair{"in", &to.in_slope},
                                 std::pair{"out", &to.out_slope}}) {
        Result<std::array<double, 3>> v = triple(key, key_path, field);
        if (!v) return v.error();
        *slot = *v;
      }
    }
    return out;
  }

  // Optional: a clip's markers, each a list of spans of keys (marker_keys.h).
  Status read_markers(const Json& document, KeyedClip& keyed) const {
    if (!document.contains("markers")) return {};
    Result<const Json*> found = array(document, "", "markers");
    if (!found) return found.error();
    const Json& markers = **found;
    if (markers.size() > static_cast<std::size_t>(std::max(limits_.max_joints, 0))) {
      return Error{fmt::format("markers: {} markers are more than the limit of {}", markers.size(),
                               limits_.max_joints)};
    }
    long long keys = keyed.key_count();
    for (std::size_t m = 0; m < markers.size(); ++m) {
      const std::string where = index_path("markers", m);
      if (!markers[m].is_object()) {
        return Error{
            fmt::format("{}: expected an object, found {}", where, kind_of_value(markers[m]))};
      }
      MarkerKeys& marker = keyed.markers.emplace_back();
      Result<std::string> label = name(markers[m], where, "name");
      if (!label) return label.error();
      marker.name = std::move(*label);
      Result<const Json*> spans = array(markers[m], where, "spans");
      if (!spans) return spans.error();
      for (std::size_t s = 0; s < (*spans)->size(); ++s) {
        Result<MarkerSpan> span = read_span((**spans)[s], index_path(where + ".spans", s), keys);
        if (!span) return span.error();
        marker.spans.push_back(std::move(*span));
      }
    }
    return {};
  }

  ReadLimits limits_;
};

Error size_limit(std::string_view name, std::uint64_t size, std::uint64_t limit) {
  return Error{
      fmt::format("{}: the file is {} bytes, more than the limit of {} bytes", name, size, limit)};
}

Result<KeyedClip> parse_with(std::string_view text, std::string_view name, const ReadLimits& limits,
                             const Skeleton* skeleton) {
  if (text.size() > limits.max_bytes) return size_limit(name, text.size(), limits.max_bytes);
  if (text.empty()) return Error{fmt::format("{}: the file is empty; expected a key file", name)};
  if (const std::optional<std::size_t> byte = io::too_deep(text, limits.max_depth)) {
    return Error{
        fmt::format("{}: byte {}: arrays and objects are nested more than {} deep (the "
                    "limit)",
                    name, *byte, limits.max_depth)};
  }
  Json document;
  try {
    document = Json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::string_view what = e.what();
    if (const std::size_t end = what.find("] "); end != std::string_view::npos) {
      what.remove_prefix(end + 2);
    }
    return Error{fmt::format("{}: byte {}: not valid JSON: {}", name, e.byte, what)};
  } catch (const nlohmann::json::exception& e) {
    return Error{fmt::format("{}: not a valid key file: {}", name, e.what())};
  }
  Result<KeyedClip> keyed = DocumentReader(limits).read(document, skeleton);
  if (!keyed) return Error{fmt::format("{}: {}", name, keyed.error().message)};
  return keyed;
}

}  // namespace

Result<KeyedClip> parse(std::string_view text, std::string_view name, const ReadLimits& limits) {
  return parse_with(text, name, limits, nullptr);
}

Result<KeyedClip> parse(std::string_view text, std::string_view name, const Skeleton& skeleton) {
  return parse_with(text, name, ReadLimits{}, &skeleton);
}

Result<KeyedClip> read_file(const std::filesystem::path& path, const ReadLimits& limits) {
  Result<std::string> text = read_text_file(path, limits.max_bytes);
  if (!text) return text.error();
  return parse(*text, path.string(), limits);
}

}  // namespace keyfit::keys_json

namespace keyfit::keys_json {

FormatDescriptor descriptor() {
  FormatDescriptor keys;
  keys.name = "keyfit keys";
  keys.extensions = {".json"};
  keys.reads.keys = true;
  keys.reads.clip = true;
  keys.writes.keys = true;
  keys.writes.markers = true;
  keys.curve_models = {CurveModel::weighted, CurveModel::hermite};
  keys.rotation_forms = {RotationForm::euler_degrees};
  keys.read_keys = [](const std::filesystem::path& path) { return read_file(path); };
  // As a clip: the curves sampled at every frame of the clip they were fitted to.
  keys.read_clip = [](const std::filesystem::path& path, const ReadOptions&) -> Result<Clip> {
    Result<KeyedClip> keyed = read_file(path);
    if (!keyed) return keyed.error();
    return sample_keyed_clip(*keyed);
  };
  keys.write_keys = [](const KeyedClip& keyed,
                       const std::filesystem::path&) -> Result<WrittenFiles> {
    return WrittenFiles{format(keyed), {}};
  };
  return keys;
}

}  // namespace keyfit::keys_json
