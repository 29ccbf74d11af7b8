// File access shared by all readers and writers.
#pragma once

#include <filesystem>
#include <string>

#include "keyfit/result.h"

namespace keyfit {

// Reads a whole file. The error names the path and the system's reason.
Result<std::string> read_text_file(const std::filesystem::path& path);

// Writes `contents` to a temporary file in the destination's folder and renames it into
// place only when complete, so a failed run never leaves a partial output file.
Status write_file_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace keyfit
