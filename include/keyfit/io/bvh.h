// BVH (Biovision Hierarchy) reading and writing.
//
// The reader accepts BVH as real files write it: LF, CRLF or mixed line ends, tabs and
// runs of spaces, keywords in any letter case, any channel order per joint, 3 or 6 channels
// on any joint, End Site blocks, and numbers in any decimal or exponent form. Errors name the
// place as "NAME:LINE:COLUMN: what was wrong" (1-based line and column).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "keyfit/clip.h"
#include "keyfit/result.h"

namespace keyfit::bvh {

// Limits that keep a hostile file from asking for absurd allocations.
struct ReadLimits {
  int max_joints = 4096;           // joints and end sites together
  int max_depth = 256;             // nesting of JOINT blocks
  long long max_samples = 1LL << 31;  // frames x channels
};

// `name` is used in error messages only (usually the file name).
Result<Clip> parse(std::string_view text, std::string_view name, const ReadLimits& limits = {});
Result<Clip> read_file(const std::filesystem::path& path, const ReadLimits& limits = {});

// Writes the clip as BVH text with LF line ends and tab indentation. Numbers are written in
// the shortest form that reads back to the same double (std::to_chars), so a round trip
// through text is exact.
std::string format(const Clip& clip);

}  // namespace keyfit::bvh
