// Reading and writing by file extension through a format registry (format_registry.h), so
// the program and later tools need not know which formats exist. Every function takes the
// registry to use, keyfit's built-in formats unless told. Errors name the path; writes are
// atomic (see write_file_atomically): no partial file on failure.
#pragma once

#include <filesystem>

#include "keyfit/clip.h"
#include "keyfit/io/format_registry.h"
#include "keyfit/keyed_clip.h"
#include "keyfit/quaternion_keys.h"
#include "keyfit/reduction.h"
#include "keyfit/result.h"

namespace keyfit {

// A clip (skeleton and motion, or markers), checked with validate_clip. A key file reads as
// its curves sampled at every frame of the clip they were fitted to (sample_keyed_clip). Unknown
// extension: "walk.txt: unknown input format '.txt'; expected a .bvh, .json, .c3d or .amc
// file". `options` are those of a motion file without its skeleton or rate (AMC); a format that
// does not take one refuses it: "walk.bvh: BVH stores its own frame rate; a frame rate is given
// only for .amc". A format that takes a skeleton gets the one find_skeleton_file finds.
Result<Clip> read_clip(const std::filesystem::path& path,
                       const FormatRegistry& registry = builtin_formats());
Result<Clip> read_clip(const std::filesystem::path& path, const ReadOptions& options,
                       const FormatRegistry& registry = builtin_formats());

// The skeleton file for `input`: options.skeleton when given, else the first file beside it
// with the same stem and the extension of a format that reads skeletons (walk.amc: walk.asf,
// then walk.ASF). None there: "x.amc: no skeleton file given and none beside it: looked for
// x.asf or x.ASF; name one with --skeleton FILE.asf".
Result<std::filesystem::path> find_skeleton_file(
    const std::filesystem::path& input, const ReadOptions& options,
    const FormatRegistry& registry = builtin_formats());
// A skeleton without motion (ASF), checked with validate_skeleton.
Result<Skeleton> read_skeleton(const std::filesystem::path& path,
                               const FormatRegistry& registry = builtin_formats());

// Fitted keys with their skeleton (a key file), checked with validate_keyed_clip. Unknown
// extension: "walk.bvh: unknown keys format '.bvh'; expected a .json file".
Result<KeyedClip> read_keyed_clip(const std::filesystem::path& path,
                                  const FormatRegistry& registry = builtin_formats());

// Every sample of a valid clip. Unknown extension:
// "out.txt: unknown output format '.txt'; expected .bvh".
Status write_clip(const Clip& clip, const std::filesystem::path& path,
                  const FormatRegistry& registry = builtin_formats());
// Valid keys (validate_keyed_clip), in a format that writes keys.
Status write_keys(const KeyedClip& keyed, const std::filesystem::path& path,
                  const FormatRegistry& registry = builtin_formats());
// Valid quaternion keys (validate_quaternion_keys), in a format that writes them (glTF).
Status write_quaternion_keys(const QuaternionKeys& keys, const std::filesystem::path& path,
                             const FormatRegistry& registry = builtin_formats());

// Whether `format` can carry what `clip` holds, before anything is written: a format that
// writes skeletons only (glTF, BVH) cannot carry a clip of markers alone, "glTF needs a
// skeleton; the clip has markers only". The program reports it as a usage error; write_clip
// refuses the same way.
Status can_carry(const FormatDescriptor& format, const Clip& clip);

// For `keyfit reduce`: the format an output path names (see
// FormatRegistry::reduction_writer), or the usage message
// "unknown output format '.txt' for x.txt; expected .json (keys) or .bvh".
Result<const FormatDescriptor*> reduction_output_format(
    const std::filesystem::path& output, const FormatRegistry& registry = builtin_formats());
// Which keys a reduction's output in `format` holds: the Euler keys (a format that writes keys:
// the key file, .anim), else the quaternion keys (one that writes them: glTF), else the Euler keys'
// curves sampled at every frame (the others: BVH, CSV). A run fits the forms its outputs need
// (KeyForms). A contacts file (.contacts.json) gets no keys, the contacts the run found.
// Names for the summary: "quaternion", "euler", "curves", "contacts".
enum class ReductionKeys : std::uint8_t { euler, quaternion, curves, contacts };
ReductionKeys reduction_keys(const FormatDescriptor& format);
std::string_view reduction_keys_name(ReductionKeys keys);

// Writes a reduction to `output` in `format` (from reduction_output_format), the keys
// reduction_keys says; `curves` are the curves at every frame (sample_reduction, reduce.h).
Status write_reduction(const FormatDescriptor& format, const Reduction& reduction,
                       const Clip& curves, const std::filesystem::path& output);

}  // namespace keyfit
