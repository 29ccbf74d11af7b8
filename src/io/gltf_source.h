// Inside the glTF reader (gltf_reader.cpp): a glTF file's JSON and its buffers, loaded from a
// .gltf (with its .bin, or data: URIs) or a .glb, and its accessors read as floats with every
// index, offset, stride and count checked against what is there. Errors name the file and
// the JSON path ("walk.glb: accessors[3].count: ...") or byte offset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/result.h"

namespace keyfit::gltf {

// Limits checked before anything is allocated (docs/limits.md).
struct ReadLimits {
  std::uint64_t max_bytes = 1ull << 30;     // the file, and each buffer
  int max_depth = 64;                       // nesting of the JSON
  std::uint64_t max_elements = 1ull << 26;  // an accessor's count
  std::uint64_t max_samples = 1ull << 28;   // frames x channels of the clip
  int max_nodes = 4096;                     // joints
};

class Source {
 public:
  static Result<Source> load(const std::filesystem::path& path, const ReadLimits& limits);
  // The same from the file's bytes; `path` names it and locates relative buffer URIs.
  static Result<Source> parse(const std::string& bytes, const std::filesystem::path& path,
                              const ReadLimits& limits);

  const nlohmann::json& json() const { return json_; }
  // "walk.glb: <where>: <what>"
  Error error(std::string_view where, std::string_view what) const;
  // The float elements of accessor `index`, `components` each (1 SCALAR, 3 VEC3, 4 VEC4),
  // flattened; `where` names the JSON place that refers to it.
  Result<std::vector<float>> floats(const nlohmann::json& index, int components,
                                    std::string_view where) const;
  // An accessor's count, checked as floats() checks it.
  Result<std::uint64_t> count(const nlohmann::json& index, std::string_view where) const;

 private:
  Status load_buffers();
  Result<std::string> buffer_bytes(const nlohmann::json& buffer, std::size_t i) const;

  std::filesystem::path path_;
  ReadLimits limits_;
  nlohmann::json json_;
  std::string glb_bin_;
  bool has_glb_bin_ = false;
  std::vector<std::string> buffers_;
};

// A non-negative integer member of `object` (or `fallback` when it is absent); an error when
// it is there and not such an integer.
Result<std::uint64_t> index_member(const Source& source, const nlohmann::json& object,
                                   std::string_view key, std::string_view where,
                                   std::optional<std::uint64_t> fallback = std::nullopt);

// The clip of a glTF file (gltf_reader.cpp; docs/gltf.md, "Reading glTF").
Result<Clip> read(const std::filesystem::path& path, const ReadLimits& limits);
// The same from the file's bytes (for the fuzzer); `path` names it and locates .bin files.
Result<Clip> parse(const std::string& bytes, const std::filesystem::path& path,
                   const ReadLimits& limits);

}  // namespace keyfit::gltf
