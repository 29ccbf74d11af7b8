// glTF 2.0 output: a .gltf (JSON) with its .bin beside it, or one .glb. The scene is in
// gltf_scene.cpp, the animation in gltf_animation.cpp; this file picks the curves and the
// unit, and lays out the containers.
//
// glTF is in metres with Y up. BVH and ASF are Y-up already, so only lengths change: they are
// scaled by metres_per(unit), where the unit is the clip's (or the keys') length_unit, or when
// that is unset the guess from the figure's standing height (units.h).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>

#include "builtin_formats.h"
#include "gltf_document.h"
#include "gltf_source.h"
#include "keyfit/units.h"

namespace keyfit::gltf {
namespace {

// The figure's height in its units, as standing_height measures a clip: the median over up to
// 101 frames of the extent along Y of every joint.
double standing_height(const QuaternionKeys& keys) {
  const int step = std::max(1, keys.frame_count / 100);
  std::vector<double> heights;
  std::vector<Eigen::Vector3d> world;
  for (int f = 0; f < keys.frame_count; f += step) {
    joint_positions(keys, f, world);
    const auto [low, high] = std::minmax_element(
        world.begin(), world.end(),
        [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.y() < b.y(); });
    heights.push_back(high->y() - low->y());
  }
  auto middle = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
  std::nth_element(heights.begin(), middle, heights.end());
  return *middle;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// A file name as a relative URI: RFC 3986's unreserved characters as they are, the rest
// percent-encoded.
std::string uri_of(std::string_view name) {
  std::string uri;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      uri.push_back(static_cast<char>(c));
    } else {
      uri += fmt::format("%{:02X}", c);
    }
  }
  return uri;
}

void append_u32(std::string& bytes, std::uint32_t value) {
  append(bytes, std::vector<std::uint32_t>{value});
}

// The binary container: a 12-byte header, the JSON chunk padded with spaces and the BIN chunk
// padded with zeros, each to a multiple of 4 bytes.
std::string glb(std::string json, std::string bin) {
  while (json.size() % 4 != 0) json.push_back(' ');
  while (bin.size() % 4 != 0) bin.push_back('\0');
  std::string out;
  append_u32(out, 0x46546C67);  // "glTF"
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  append_u32(out, static_cast<std::uint32_t>(json.size()));
  append_u32(out, 0x4E4F534A);  // "JSON"
  out += json;
  append_u32(out, static_cast<std::uint32_t>(bin.size()));
  append_u32(out, 0x004E4942);  // "BIN\0"
  out += bin;
  return out;
}

}  // namespace

Result<WrittenFiles> write(const QuaternionKeys& keys, Curves curves,
                           const std::filesystem::path& output) {
  const LengthUnit unit =
      keys.length_unit ? *keys.length_unit : guess_length_unit(standing_height(keys));
  const double scale = metres_per(unit);
  Document document;
  document.json["asset"]["version"] = "2.0";
  document.json["asset"]["generator"] = "keyfit " KEYFIT_VERSION;
  add_scene(document, keys.skeleton, scale);
  add_animation(document, keys, curves, scale,
                keys.source.empty() ? output.stem().string() : keys.source);
  const bool binary = lower_extension(output) == ".glb";
  nlohmann::ordered_json buffer = nlohmann::ordered_json::object();
  buffer["byteLength"] = document.buffer.size();
  WrittenFiles files;
  if (binary) {
    document.json["buffers"] = nlohmann::ordered_json::array({std::move(buffer)});
    files.bytes = glb(document.json.dump(), std::move(document.buffer));
  } else {
    const std::string bin = output.stem().string() + ".bin";
    buffer["uri"] = uri_of(bin);
    document.json["buffers"] = nlohmann::ordered_json::array({std::move(buffer)});
    files.bytes = document.json.dump();
    files.companions.push_back({bin, std::move(document.buffer)});
  }
  return files;
}

FormatDescriptor descriptor() {
  FormatDescriptor gltf;
  gltf.name = "glTF";
  gltf.extensions = {".gltf", ".glb"};
  gltf.reads.clip = true;
  gltf.writes.dense = true;
  gltf.writes.quaternion_keys = true;
  gltf.rotation_forms = {RotationForm::quaternion};
  gltf.read_clip = [](const std::filesystem::path& path, const ReadOptions&) {
    return read(path, ReadLimits{});
  };
  // A clip: a key at every frame, LINEAR.
  gltf.write_clip = [](const Clip& clip, const std::filesystem::path& output) {
    QuaternionKeys keys = dense_quaternion_keys(clip);
    keys.length_unit = resolve_length_unit(clip, clip.length_unit).unit;
    return write(keys, Curves::linear, output);
  };
  gltf.write_quaternion_keys = [](const QuaternionKeys& keys, const std::filesystem::path& output) {
    return write(keys, Curves::cubic, output);
  };
  return gltf;
}

}  // namespace keyfit::gltf
