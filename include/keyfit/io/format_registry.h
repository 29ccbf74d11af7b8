// Every file format keyfit reads or writes, described once, so that the program and the
// library find readers and writers by a path's extension and never switch on extensions
// themselves (ozz-animation's OzzImporter is the model: one interface, a file per format).
//
// A format is a FormatDescriptor: its name, its extensions, what it reads and writes, and the
// functions that do it. Adding a format is one file that defines its descriptor plus one line
// in register_builtin_formats (src/io/format_registry.cpp); tests add their own formats to a
// registry of their own.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/keyed_clip.h"
#include "keyfit/quaternion_keys.h"
#include "keyfit/result.h"
#include "keyfit/settings.h"  // CurveModel

namespace keyfit {

struct Reduction;  // reduction.h

// What a reader may be told beyond the path, for formats whose file does not say it all (an
// AMC needs its ASF skeleton and a frame rate). Formats that take neither refuse both
// (read_clip in formats.h): a BVH stores its own skeleton and rate.
struct ReadOptions {
  // The skeleton file of a motion that has none inside (FormatDescriptor::Takes::skeleton).
  // Unset: read_clip looks beside the input for a file of the same stem with a skeleton
  // format's extension (walk.amc: walk.asf), and gives the reader the one it found.
  std::optional<std::filesystem::path> skeleton;
  // Frames a second, for a format that stores no rate (Takes::fps); unset: the format's
  // default (120 for AMC, as CMU captured).
  std::optional<double> fps;
};

// How a file stores rotations.
enum class RotationForm : std::uint8_t { euler_degrees, quaternion };

// What a writer makes of one output: the output file's bytes and, for a format that keeps data
// beside it (a .gltf's .bin), companion files in the output's folder. The registry's callers
// write them all atomically (write_files_atomically): every file or none.
struct WrittenFiles {
  struct Companion {
    std::string file_name;  // a name alone, no folder: the file goes beside the output
    std::string bytes;
  };
  std::string bytes;  // the output file itself
  std::vector<Companion> companions;
};

// A writer gets valid input and the output's path, for the names of its companions (a .gltf
// names its .bin), and returns the bytes; it never touches files.
template <typename Input>
using Writer =
    std::function<Result<WrittenFiles>(const Input&, const std::filesystem::path& output)>;

// A writer of one file from a function that formats it: `format` gives the file's bytes.
template <class In, class Format>
Writer<In> single_file_writer(Format format) {
  return [format](const In& input, const std::filesystem::path&) -> Result<WrittenFiles> {
    Result<std::string> bytes = format(input);
    if (!bytes) return bytes.error();
    return WrittenFiles{std::move(*bytes), {}};
  };
}

struct FormatDescriptor {
  std::string name;                     // for people: "BVH", shown by `keyfit info`
  std::vector<std::string> extensions;  // lower case, with the dot: {".bvh"}
  struct Reads {
    bool clip = false;      // a skeleton with its motion (read_clip)
    bool markers = false;   // a clip of markers without a skeleton (read_clip)
    bool skeleton = false;  // a skeleton alone, motion in another file (read_skeleton)
    bool keys = false;      // fitted keys with their skeleton (read_keys)
  } reads;
  // The ReadOptions read_clip uses; read_clip refuses those a format does not take.
  struct Takes {
    bool skeleton = false;  // a skeleton file beside the motion (AMC: its ASF)
    bool fps = false;       // a frame rate, which the file does not store
  } takes;
  struct Writes {
    bool dense = false;  // a clip, every sample (write_clip)
    // write_clip takes a clip of markers without a skeleton, write_keys the keys of one
    bool markers = false;
    bool keys = false;             // fitted keys (write_keys)
    bool quaternion_keys = false;  // keys of quaternions and translations (write_quaternion_keys)
    bool contacts = false;         // a reduction's ground contacts (write_contacts)
  } writes;
  // Curve models write_keys stores exactly; empty when the format writes no keys.
  std::vector<CurveModel> curve_models;
  std::vector<RotationForm> rotation_forms;  // what the file can hold
  // Set exactly when `reads` or `writes` says so (FormatRegistry::add checks). Writers get
  // valid input (validate_clip, validate_keyed_clip, validate_quaternion_keys; write_clip a
  // clip with a skeleton unless writes.markers) and return the files' bytes, which the
  // registry's callers write atomically: no writer handles files or partial output.
  // read_clip gets the options `takes` names (for Takes::skeleton the skeleton is always set,
  // found beside the input when not given) and no others.
  std::function<Result<Clip>(const std::filesystem::path&, const ReadOptions&)> read_clip;
  std::function<Result<Skeleton>(const std::filesystem::path&)> read_skeleton;
  std::function<Result<KeyedClip>(const std::filesystem::path&)> read_keys;
  Writer<Clip> write_clip;
  Writer<KeyedClip> write_keys;
  Writer<QuaternionKeys> write_quaternion_keys;  // needs RotationForm::quaternion
  Writer<Reduction> write_contacts;              // a reduction with contacts (Reduction::contacts)
};

class FormatRegistry {
 public:
  // Refused, with a message naming the format, when the descriptor has no name or
  // extensions, an extension is not lower case with a dot, `reads`/`writes` disagree with the
  // functions set (or writes.markers is set without writes.dense or writes.keys, or
  // writes.quaternion_keys without RotationForm::quaternion), or its name or an extension is
  // registered already. Nothing is added then.
  Status add(FormatDescriptor format);

  const std::vector<FormatDescriptor>& formats() const { return formats_; }
  // The format a path's extension (in any letter case) belongs to; null when none. A double
  // extension wins over the last one alone: "walk.contacts.json" is a contacts file, not a key
  // file.
  const FormatDescriptor* find(const std::filesystem::path& path) const;
  // As find, and null unless the format can do what is asked.
  const FormatDescriptor* clip_reader(const std::filesystem::path& path) const;
  const FormatDescriptor* skeleton_reader(const std::filesystem::path& path) const;
  const FormatDescriptor* keys_reader(const std::filesystem::path& path) const;
  const FormatDescriptor* dense_writer(const std::filesystem::path& path) const;
  const FormatDescriptor* keys_writer(const std::filesystem::path& path) const;
  const FormatDescriptor* quaternion_keys_writer(const std::filesystem::path& path) const;
  // For a reduction's output: a format that writes keys gets the keys, any other that writes
  // dense clips gets the fitted curves at every frame.
  const FormatDescriptor* reduction_writer(const std::filesystem::path& path) const;

  // Extensions for messages, in registration order: ".bvh", ".bvh or .c3d", ".a, .b or .c".
  std::string clip_reader_extensions() const;
  // Those of the clip readers for which `also` holds too (".amc" for those that take a frame
  // rate); "no format" when none.
  std::string clip_reader_extensions(bool (*also)(const FormatDescriptor&)) const;
  std::string skeleton_reader_extensions() const;
  std::string keys_reader_extensions() const;
  std::string dense_writer_extensions() const;
  std::string keys_writer_extensions() const;
  std::string quaternion_keys_writer_extensions() const;
  // Keys writers first, marked, then the other dense writers: ".json (keys) or .bvh".
  std::string reduction_writer_extensions() const;

 private:
  const FormatDescriptor* by_extension(std::string_view extension) const;
  Status check_new(const FormatDescriptor& format) const;
  const FormatDescriptor* find_if(const std::filesystem::path& path,
                                  bool (*can)(const FormatDescriptor&)) const;
  // The extensions of the formats that `can`, each followed by `mark`.
  std::vector<std::string> extensions_where(bool (*can)(const FormatDescriptor&),
                                            std::string_view mark = "") const;

  std::vector<FormatDescriptor> formats_;
};

// Adds keyfit's own formats: BVH (reads and writes clips), keyfit's key file (.json, writes
// and reads keys, and reads as a clip its curves sampled at every frame), Maya .anim (writes keys
// and clips), CSV (writes clips and markers), glTF 2.0 (.gltf with its .bin, and .glb; writes
// clips and quaternion keys, reads clips), C3D (reads and writes markers), ASF (reads skeletons)
// and AMC (reads clips, with their ASF and a frame rate). Each format's file defines a function
// that returns its descriptor (src/io/builtin_formats.h), and this calls them from one list.
// Self-registration by static initialisers would need no list, but the linker leaves out an
// object file of a static library (.a) that nothing references, and its format with it, without
// a word.
Status register_builtin_formats(FormatRegistry& registry);

// The built-in formats, registered on first use (thread-safe) and never changed after: the
// default of every function of formats.h. Other formats go into a registry of one's own.
const FormatRegistry& builtin_formats();

}  // namespace keyfit
