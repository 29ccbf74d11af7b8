// Loading a glTF file for the reader: the containers (.glb chunks, .gltf with buffers in
// files or data: URIs) and accessor data, bounds-checked before anything is copied.
#include "gltf_source.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "base64.h"
#include "json_depth.h"
#include "keyfit/io/file.h"

namespace keyfit::gltf {
namespace {

constexpr int kFloatComponent = 5126;

std::uint32_t u32_at(std::string_view bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);
  return value;
}

// A relative URI's percent-escapes decoded; unset for a malformed escape.
std::optional<std::string> percent_decoded(std::string_view uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out.push_back(uri[i]);
      continue;
    }
    if (i + 2 >= uri.size() || !std::isxdigit(static_cast<unsigned char>(uri[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      return std::nullopt;
    }
    out.push_back(static_cast<char>(std::stoi(std::string(uri.substr(i + 1, 2)), nullptr, 16)));
    i += 2;
  }
  return out;
}

struct Glb {
  std::string_view json;
  std::optional<std::string_view> bin;
};

// The chunks of a .glb (glTF 2.0 section 4.4), each within the file.
Result<Glb> split_glb(const std::filesystem::path& path, std::string_view bytes) {
  auto fail = [&](std::size_t at, std::string_view what) {
    return Error{fmt::format("{}: byte {}: {}", path.string(), at, what)};
  };
  if (bytes.size() < 20) return fail(bytes.size(), "the file ends inside the .glb header");
  if (u32_at(bytes, 0) != 0x46546C67) return fail(0, "not a .glb file (no 'glTF' magic)");
  if (u32_at(bytes, 4) != 2) {
    return fail(4, fmt::format("glTF container version {}; expected 2", u32_at(bytes, 4)));
  }
  if (u32_at(bytes, 8) > bytes.size()) {
    return fail(8, fmt::format("the header says {} bytes; the file has {}", u32_at(bytes, 8),
                               bytes.size()));
  }
  Glb glb;
  std::size_t at = 12;
  for (int chunk = 0; at + 8 <= bytes.size(); ++chunk) {
    const std::uint64_t length = u32_at(bytes, at);
    const std::uint32_t type = u32_at(bytes, at + 4);
    if (at + 8 + length > bytes.size()) {
      return fail(at, fmt::format("a chunk of {} bytes runs past the end of the file", length));
    }
    const std::string_view data = bytes.substr(at + 8, length);
    if (chunk == 0 && type != 0x4E4F534A) return fail(at + 4, "the first chunk is not JSON");
    if (chunk == 0) glb.json = data;
    if (chunk == 1 && type == 0x004E4942) glb.bin = data;
    at += 8 + length;
  }
  if (at == 12) return fail(12, "the file has no JSON chunk");
  return glb;
}

std::string where_index(std::string_view array, std::uint64_t i) {
  return fmt::format("{}[{}]", array, i);
}

}  // namespace

Error Source::error(std::string_view where, std::string_view what) const {
  return Error{fmt::format("{}: {}: {}", path_.string(), where, what)};
}

Result<std::uint64_t> index_member(const Source& source, const nlohmann::json& object,
                                   std::string_view key, std::string_view where,
                                   std::optional<std::uint64_t> fallback) {
  const std::string place = fmt::format("{}.{}", where, key);
  if (!object.is_object() || !object.contains(key)) {
    if (fallback) return *fallback;
    return source.error(place, "missing");
  }
  const nlohmann::json& value = object.at(std::string(key));
  if (!value.is_number_unsigned() &&
      !(value.is_number_integer() && value.get<std::int64_t>() >= 0)) {
    return source.error(place, fmt::format("expected an integer 0 or more, got {}", value.dump()));
  }
  return value.get<std::uint64_t>();
}

Result<Source> Source::load(const std::filesystem::path& path, const ReadLimits& limits) {
  Result<std::string> bytes = read_text_file(path, limits.max_bytes);
  if (!bytes) return bytes.error();
  return parse(*bytes, path, limits);
}

Result<Source> Source::parse(const std::string& file, const std::filesystem::path& path,
                             const ReadLimits& limits) {
  if (file.size() > limits.max_bytes) {
    return Error{fmt::format("{}: the file is {} bytes, more than the limit of {} bytes",
                             path.string(), file.size(), limits.max_bytes)};
  }
  Source source;
  source.path_ = path;
  source.limits_ = limits;
  std::string_view text = file;
  std::optional<std::string_view> bin;
  if (file.size() >= 4 && u32_at(file, 0) == 0x46546C67) {
    Result<Glb> glb = split_glb(path, file);
    if (!glb) return glb.error();
    text = glb->json;
    bin = glb->bin;
  }
  if (std::optional<std::size_t> byte = io::too_deep(text, limits.max_depth)) {
    return Error{
        fmt::format("{}: byte {}: arrays and objects are nested more than {} deep (the "
                    "limit)",
                    path.string(), *byte, limits.max_depth)};
  }
  source.json_ = nlohmann::json::parse(text, nullptr, false);
  if (source.json_.is_discarded() || !source.json_.is_object()) {
    return Error{fmt::format("{}: not glTF: the JSON does not parse as an object", path.string())};
  }
  const nlohmann::json& asset = source.json_.value("asset", nlohmann::json::object());
  const std::string version = asset.is_object() ? asset.value("version", "") : "";
  if (version.rfind("2.", 0) != 0) {
    return source.error("asset.version", fmt::format("expected 2.x, got '{}'", version));
  }
  if (bin) {
    source.glb_bin_ = std::string(*bin);
    source.has_glb_bin_ = true;
  }
  if (Status loaded = source.load_buffers(); !loaded) return loaded.error();
  return source;
}

Result<std::string> Source::buffer_bytes(const nlohmann::json& buffer, std::size_t i) const {
  const std::string where = where_index("buffers", i);
  Result<std::uint64_t> length = index_member(*this, buffer, "byteLength", where);
  if (!length) return length.error();
  if (*length > limits_.max_bytes) {
    return error(where,
                 fmt::format("{} bytes are more than the limit of {}", *length, limits_.max_bytes));
  }
  std::string bytes;
  if (!buffer.contains("uri")) {
    if (i != 0 || !has_glb_bin_) return error(where, "no uri, and no .glb BIN chunk to use");
    bytes = glb_bin_;
  } else if (!buffer["uri"].is_string()) {
    return error(where + ".uri", "expected a string");
  } else {
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      const std::size_t comma = uri.find(',');
      if (comma == std::string::npos || uri.substr(0, comma).find(";base64") == std::string::npos) {
        return error(where + ".uri", "a data: URI that is not base64");
      }
      std::optional<std::string> decoded =
          io::base64_decode(std::string_view(uri).substr(comma + 1));
      if (!decoded) return error(where + ".uri", "the data: URI's base64 is malformed");
      bytes = std::move(*decoded);
    } else {
      std::optional<std::string> name = percent_decoded(uri);
      if (!name || uri.find(':') != std::string::npos) {
        return error(where + ".uri", fmt::format("'{}' is not a relative file URI", uri));
      }
      Result<std::string> file = read_text_file(path_.parent_path() / *name, limits_.max_bytes);
      if (!file) return error(where + ".uri", file.error().message);
      bytes = std::move(*file);
    }
  }
  if (bytes.size() < *length) {
    return error(where, fmt::format("byteLength is {}, but the data has only {} bytes", *length,
                                    bytes.size()));
  }
  bytes.resize(static_cast<std::size_t>(*length));
  return bytes;
}

Status Source::load_buffers() {
  if (!json_.contains("buffers")) return {};
  const nlohmann::json& buffers = json_["buffers"];
  if (!buffers.is_array()) return error("buffers", "expected an array");
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    Result<std::string> bytes = buffer_bytes(buffers[i], i);
    if (!bytes) return bytes.error();
    buffers_.push_back(std::move(*bytes));
  }
  return {};
}

Result<std::uint64_t> Source::count(const nlohmann::json& index, std::string_view where) const {
  const nlohmann::json& accessors = json_.value("accessors", nlohmann::json::array());
  if (!index.is_number_integer() || index.get<std::int64_t>() < 0 || !accessors.is_array() ||
      index.get<std::uint64_t>() >= accessors.size()) {
    return error(where, fmt::format("no accessor {} (the file has {})", index.dump(),
                                    accessors.is_array() ? accessors.size() : 0));
  }
  const std::string place = where_index("accessors", index.get<std::uint64_t>());
  Result<std::uint64_t> n =
      index_member(*this, accessors[index.get<std::size_t>()], "count", place);
  if (!n) return n;
  if (*n == 0 || *n > limits_.max_elements) {
    return error(place + ".count",
                 fmt::format("{} elements; expected 1 to {}", *n, limits_.max_elements));
  }
  return n;
}

Result<std::vector<float>> Source::floats(const nlohmann::json& index, int components,
                                          std::string_view where) const {
  Result<std::uint64_t> count = this->count(index, where);
  if (!count) return count.error();
  const std::size_t a = index.get<std::size_t>();
  const nlohmann::json& accessor = json_["accessors"][a];
  const std::string place = where_index("accessors", a);
  static const char* const kTypes[] = {"", "SCALAR", "", "VEC3", "VEC4"};
  if (accessor.value("type", "") != kTypes[components]) {
    return error(place + ".type", fmt::format("expected {}, got {}", kTypes[components],
                                              accessor.value("type", nlohmann::json()).dump()));
  }
  if (accessor.value("componentType", 0) != kFloatComponent) {
    return error(place + ".componentType",
                 fmt::format("{}: only float (5126) animation data is read",
                             accessor.value("componentType", nlohmann::json()).dump()));
  }
  if (accessor.contains("sparse")) return error(place + ".sparse", "sparse accessors are not read");
  Result<std::uint64_t> view_index = index_member(*this, accessor, "bufferView", place);
  if (!view_index) return view_index.error();
  const nlohmann::json& views = json_.value("bufferViews", nlohmann::json::array());
  if (!views.is_array() || *view_index >= views.size()) {
    return error(place + ".bufferView", fmt::format("no bufferView {}", *view_index));
  }
  const nlohmann::json& view = views[*view_index];
  const std::string vplace = where_index("bufferViews", *view_index);
  Result<std::uint64_t> buffer = index_member(*this, view, "buffer", vplace);
  Result<std::uint64_t> view_offset = index_member(*this, view, "byteOffset", vplace, 0);
  Result<std::uint64_t> view_length = index_member(*this, view, "byteLength", vplace);
  const std::uint64_t element = 4ull * static_cast<std::uint64_t>(components);
  Result<std::uint64_t> stride = index_member(*this, view, "byteStride", vplace, element);
  Result<std::uint64_t> offset = index_member(*this, accessor, "byteOffset", place, 0);
  for (const auto* r : {&buffer, &view_offset, &view_length, &stride, &offset}) {
    if (!*r) return r->error();
  }
  if (*buffer >= buffers_.size()) {
    return error(vplace + ".buffer",
                 fmt::format("no buffer {} (the file has {})", *buffer, buffers_.size()));
  }
  const std::string& bytes = buffers_[*buffer];
  if (*view_offset > bytes.size() || *view_length > bytes.size() - *view_offset) {
    return error(
        vplace, fmt::format("bytes {} to {} are past the end of buffer {} ({} bytes)", *view_offset,
                            *view_offset + *view_length, *buffer, bytes.size()));
  }
  if (*stride < element || *stride > 252 || *stride % 4 != 0 || *offset % 4 != 0) {
    return error(place, fmt::format("byteOffset {} / byteStride {} do not fit {}-byte elements",
                                    *offset, *stride, element));
  }
  const std::uint64_t needed = *offset + (*count - 1) * *stride + element;
  if (needed > *view_length) {
    return error(place, fmt::format("{} elements need {} bytes of bufferView {}, which has {}",
                                    *count, needed, *view_index, *view_length));
  }
  std::vector<float> out(static_cast<std::size_t>(*count * static_cast<std::uint64_t>(components)));
  const char* base = bytes.data() + *view_offset + *offset;
  for (std::uint64_t i = 0; i < *count; ++i) {
    std::memcpy(out.data() + i * static_cast<std::uint64_t>(components), base + i * *stride,
                static_cast<std::size_t>(element));
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(out[i])) {
      return error(place, fmt::format("element {} is not a finite number", i / components));
    }
  }
  return out;
}

}  // namespace keyfit::gltf
