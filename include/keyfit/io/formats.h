// Reading and writing clips by file extension, so the program and later tools need not know
// which formats exist. Readers and writers for each format live in their own files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/result.h"

namespace keyfit {

enum class ClipFormat { bvh };

std::string_view format_name(ClipFormat format);  // "BVH"
// The format a path's extension names (case-insensitive), if keyfit reads or writes it.
std::optional<ClipFormat> clip_format_of(const std::filesystem::path& path);
// Extensions of the formats clips can be read from or written to, e.g. {".bvh"}.
std::vector<std::string> clip_extensions();

Result<Clip> read_clip(const std::filesystem::path& path);
// Writes atomically (see write_file_atomically): no partial file on failure.
Status write_clip(const Clip& clip, const std::filesystem::path& path);

}  // namespace keyfit
