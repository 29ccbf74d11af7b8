#include "keyfit/io/formats.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "keyfit/io/bvh.h"
#include "keyfit/io/file.h"

namespace keyfit {

std::string_view format_name(ClipFormat format) {
  switch (format) {
    case ClipFormat::bvh:
      return "BVH";
  }
  return "?";
}

std::optional<ClipFormat> clip_format_of(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".bvh") return ClipFormat::bvh;
  return std::nullopt;
}

std::vector<std::string> clip_extensions() {
  return {".bvh"};
}

Result<Clip> read_clip(const std::filesystem::path& path) {
  const auto format = clip_format_of(path);
  if (!format) {
    return Error{fmt::format("{}: unknown input format '{}'; expected a .bvh file", path.string(),
                             path.extension().string())};
  }
  return bvh::read_file(path);
}

Status write_clip(const Clip& clip, const std::filesystem::path& path) {
  const auto format = clip_format_of(path);
  if (!format) {
    return Error{fmt::format("{}: unknown output format '{}'; expected .bvh", path.string(),
                             path.extension().string())};
  }
  if (Status valid = validate_clip(clip); !valid) {
    return Error{fmt::format("{}: not written: {}", path.string(), valid.error().message)};
  }
  return write_file_atomically(path, bvh::format(clip));
}

}  // namespace keyfit
