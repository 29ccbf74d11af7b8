#include "keyfit/io/formats.h"

#include <fmt/format.h>

#include <cctype>
#include <system_error>
#include <vector>

#include "keyfit/io/file.h"

namespace keyfit {
namespace {

Error unknown_format(const std::filesystem::path& path, std::string_view role,
                     std::string_view expected) {
  return Error{fmt::format("{}: unknown {} format '{}'; expected {}", path.string(), role,
                           path.extension().string(), expected)};
}

Error not_written(const std::filesystem::path& path, const Error& why) {
  return Error{fmt::format("{}: not written: {}", path.string(), why.message)};
}

// The output and its companions beside it, all or none.
Status write_files(const std::filesystem::path& path, Result<WrittenFiles> written) {
  if (!written) return not_written(path, written.error());
  std::vector<FileContents> files{{path, std::move(written->bytes)}};
  const std::filesystem::path folder = path.parent_path();
  for (WrittenFiles::Companion& companion : written->companions) {
    const std::filesystem::path name(companion.file_name);
    if (name.empty() || name != name.filename() || name == "." || name == "..") {
      return not_written(path, Error{fmt::format("companion file name '{}' is not a file name",
                                                 companion.file_name)});
    }
    files.push_back({folder / name, std::move(companion.bytes)});
  }
  return write_files_atomically(files);
}

Status write_clip_as(const FormatDescriptor& format, const Clip& clip,
                     const std::filesystem::path& path) {
  if (Status valid = validate_clip(clip); !valid) return not_written(path, valid.error());
  if (Status carried = can_carry(format, clip); !carried) {
    return not_written(path, carried.error());
  }
  return write_files(path, format.write_clip(clip, path));
}

Status write_keys_as(const FormatDescriptor& format, const KeyedClip& keyed,
                     const std::filesystem::path& path) {
  if (Status valid = validate_keyed_clip(keyed); !valid) return not_written(path, valid.error());
  return write_files(path, format.write_keys(keyed, path));
}

Status write_quaternion_keys_as(const FormatDescriptor& format, const QuaternionKeys& keys,
                                const std::filesystem::path& path) {
  if (Status valid = validate_quaternion_keys(keys); !valid)
    return not_written(path, valid.error());
  return write_files(path, format.write_quaternion_keys(keys, path));
}

}  // namespace

Result<Clip> read_clip(const std::filesystem::path& path, const FormatRegistry& registry) {
  return read_clip(path, ReadOptions{}, registry);
}

Result<Clip> read_clip(const std::filesystem::path& path, const ReadOptions& options,
                       const FormatRegistry& registry) {
  const FormatDescriptor* format = registry.clip_reader(path);
  if (!format) {
    return unknown_format(path, "input",
                          fmt::format("a {} file", registry.clip_reader_extensions()));
  }
  if (options.fps && !format->takes.fps) {
    return Error{fmt::format(
        "{}: {} stores its own frame rate; a frame rate is given only for {}", path.string(),
        format->name,
        registry.clip_reader_extensions([](const FormatDescriptor& f) { return f.takes.fps; }))};
  }
  if (options.skeleton && !format->takes.skeleton) {
    return Error{fmt::format("{}: {} holds its own skeleton; a skeleton file is given only for {}",
                             path.string(), format->name,
                             registry.clip_reader_extensions(
                                 [](const FormatDescriptor& f) { return f.takes.skeleton; }))};
  }
  ReadOptions taken = options;
  if (format->takes.skeleton) {
    Result<std::filesystem::path> skeleton = find_skeleton_file(path, options, registry);
    if (!skeleton) return skeleton.error();
    taken.skeleton = *skeleton;
  }
  Result<Clip> clip = format->read_clip(path, taken);
  if (!clip) return clip;
  // Readers check their files; this keeps a reader's own mistake from reaching the fitter.
  if (Status valid = validate_clip(*clip); !valid) {
    return Error{fmt::format("{}: {}", path.string(), valid.error().message)};
  }
  return clip;
}

Result<std::filesystem::path> find_skeleton_file(const std::filesystem::path& input,
                                                 const ReadOptions& options,
                                                 const FormatRegistry& registry) {
  if (options.skeleton) return *options.skeleton;
  std::vector<std::string> looked_for;
  std::string first_extension;
  for (const FormatDescriptor& format : registry.formats()) {
    if (!format.read_skeleton) continue;
    for (const std::string& extension : format.extensions) {
      if (first_extension.empty()) first_extension = extension;
      std::string upper = extension;
      for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      for (const std::string& spelling : {extension, upper}) {
        std::filesystem::path candidate = input;
        candidate.replace_extension(spelling);
        std::error_code ec;
        if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
        looked_for.push_back(candidate.filename().string());
      }
    }
  }
  if (looked_for.empty()) {
    return Error{
        fmt::format("{}: needs a skeleton file, and no format reads skeletons", input.string())};
  }
  std::string list;
  for (std::size_t i = 0; i < looked_for.size(); ++i) {
    if (i > 0) list += i + 1 == looked_for.size() ? " or " : ", ";
    list += looked_for[i];
  }
  const std::filesystem::path folder =
      input.has_parent_path() ? input.parent_path() : std::filesystem::path(".");
  return Error{
      fmt::format("{}: no skeleton file given and none beside it: looked for {} in {}; "
                  "name one with --skeleton FILE{}",
                  input.string(), list, folder.string(), first_extension)};
}

Result<Skeleton> read_skeleton(const std::filesystem::path& path, const FormatRegistry& registry) {
  const FormatDescriptor* format = registry.skeleton_reader(path);
  if (!format) {
    const std::string known = registry.skeleton_reader_extensions();
    return unknown_format(path, "skeleton",
                          known.empty() ? "a format that reads skeletons alone; none is known"
                                        : fmt::format("a {} file", known));
  }
  Result<Skeleton> skeleton = format->read_skeleton(path);
  if (!skeleton) return skeleton;
  if (Status valid = validate_skeleton(*skeleton); !valid) {
    return Error{fmt::format("{}: {}", path.string(), valid.error().message)};
  }
  return skeleton;
}

Result<KeyedClip> read_keyed_clip(const std::filesystem::path& path,
                                  const FormatRegistry& registry) {
  const FormatDescriptor* format = registry.keys_reader(path);
  if (!format) {
    const std::string known = registry.keys_reader_extensions();
    return unknown_format(path, "keys",
                          known.empty() ? "a format that reads keys; none is known"
                                        : fmt::format("a {} file", known));
  }
  Result<KeyedClip> keyed = format->read_keys(path);
  if (!keyed) return keyed;
  if (Status valid = validate_keyed_clip(*keyed); !valid) {
    return Error{fmt::format("{}: {}", path.string(), valid.error().message)};
  }
  return keyed;
}

Status write_clip(const Clip& clip, const std::filesystem::path& path,
                  const FormatRegistry& registry) {
  const FormatDescriptor* format = registry.dense_writer(path);
  if (!format) return unknown_format(path, "output", registry.dense_writer_extensions());
  return write_clip_as(*format, clip, path);
}

Status write_keys(const KeyedClip& keyed, const std::filesystem::path& path,
                  const FormatRegistry& registry) {
  const FormatDescriptor* format = registry.keys_writer(path);
  if (!format) return unknown_format(path, "output", registry.keys_writer_extensions());
  return write_keys_as(*format, keyed, path);
}

Status write_quaternion_keys(const QuaternionKeys& keys, const std::filesystem::path& path,
                             const FormatRegistry& registry) {
  const FormatDescriptor* format = registry.quaternion_keys_writer(path);
  if (!format) {
    const std::string known = registry.quaternion_keys_writer_extensions();
    return unknown_format(
        path, "output",
        known.empty() ? "a format that writes quaternion keys; none is known" : known);
  }
  return write_quaternion_keys_as(*format, keys, path);
}

Status can_carry(const FormatDescriptor& format, const Clip& clip) {
  if (clip.skeleton.joints.empty() && !format.writes.markers) {
    return Error{fmt::format("{} needs a skeleton; the clip has markers only", format.name)};
  }
  return {};
}

Result<const FormatDescriptor*> reduction_output_format(const std::filesystem::path& output,
                                                        const FormatRegistry& registry) {
  if (const FormatDescriptor* format = registry.reduction_writer(output)) return format;
  return Error{fmt::format("unknown output format '{}' for {}; expected {}",
                           output.extension().string(), output.string(),
                           registry.reduction_writer_extensions())};
}

ReductionKeys reduction_keys(const FormatDescriptor& format) {
  if (format.write_contacts) return ReductionKeys::contacts;
  if (format.write_keys) return ReductionKeys::euler;
  if (format.write_quaternion_keys) return ReductionKeys::quaternion;
  return ReductionKeys::curves;
}

std::string_view reduction_keys_name(ReductionKeys keys) {
  switch (keys) {
    case ReductionKeys::euler:
      return "euler";
    case ReductionKeys::quaternion:
      return "quaternion";
    case ReductionKeys::contacts:
      return "contacts";
    case ReductionKeys::curves:
      break;
  }
  return "curves";
}

Status write_reduction(const FormatDescriptor& format, const Reduction& reduction,
                       const Clip& curves, const std::filesystem::path& output) {
  switch (reduction_keys(format)) {
    case ReductionKeys::quaternion:
      if (!reduction.quaternion) {
        return Error{fmt::format("{}: the reduction has no quaternion keys for {}", output.string(),
                                 format.name)};
      }
      return write_quaternion_keys_as(format, reduction.quaternion->keys, output);
    case ReductionKeys::euler:
      return write_keys_as(format, reduction.keyed, output);
    case ReductionKeys::contacts:
      if (!reduction.contacts) {
        return Error{
            fmt::format("{}: the clip has no contact joints (feet or toes by name, or "
                        "--contact-joints), so there are no contacts to write",
                        output.string())};
      }
      return write_files(output, format.write_contacts(reduction, output));
    case ReductionKeys::curves:
      break;
  }
  return write_clip_as(format, curves, output);
}

}  // namespace keyfit
