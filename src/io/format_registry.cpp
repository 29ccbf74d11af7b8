#include "keyfit/io/format_registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "builtin_formats.h"

namespace keyfit {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

bool well_formed_extension(std::string_view extension) {
  return extension.size() >= 2 && extension[0] == '.' &&
         std::none_of(extension.begin(), extension.end(),
                      [](unsigned char c) { return std::isupper(c) || std::isspace(c); });
}

// "a", "a or b", "a, b or c"
std::string alternatives(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += i + 1 == words.size() ? " or " : ", ";
    out += words[i];
  }
  return out;
}

// What a format can do, by the functions it has (add checks they agree with its flags).
bool reads_clips(const FormatDescriptor& format) {
  return bool(format.read_clip);
}
bool reads_skeletons(const FormatDescriptor& format) {
  return bool(format.read_skeleton);
}
bool reads_keys(const FormatDescriptor& format) {
  return bool(format.read_keys);
}
bool writes_dense(const FormatDescriptor& format) {
  return bool(format.write_clip);
}
bool writes_keys(const FormatDescriptor& format) {
  return bool(format.write_keys);
}
bool writes_quaternion_keys(const FormatDescriptor& format) {
  return bool(format.write_quaternion_keys);
}
bool writes_contacts(const FormatDescriptor& format) {
  return bool(format.write_contacts);
}

// Each flag of what a format does must come with the function that does it.
Status check_capabilities(const FormatDescriptor& format) {
  const struct {
    bool flag;
    bool function;
    const char* what;
  } pairs[] = {
      {format.reads.clip || format.reads.markers, bool(format.read_clip),
       "reads.clip/reads.markers and read_clip"},
      {format.reads.skeleton, bool(format.read_skeleton), "reads.skeleton and read_skeleton"},
      {format.reads.keys, bool(format.read_keys), "reads.keys and read_keys"},
      {format.writes.dense, bool(format.write_clip), "writes.dense and write_clip"},
      {format.writes.keys, bool(format.write_keys), "writes.keys and write_keys"},
      {format.writes.keys, !format.curve_models.empty(), "writes.keys and curve_models"},
      {format.writes.quaternion_keys, bool(format.write_quaternion_keys),
       "writes.quaternion_keys and write_quaternion_keys"},
      {format.writes.contacts, bool(format.write_contacts), "writes.contacts and write_contacts"},
  };
  for (const auto& pair : pairs) {
    if (pair.flag != pair.function) {
      return Error{fmt::format("format '{}': {} disagree", format.name, pair.what)};
    }
  }
  if ((format.takes.skeleton || format.takes.fps) && !format.read_clip) {
    return Error{fmt::format("format '{}': takes.skeleton/takes.fps need read_clip", format.name)};
  }
  if (format.writes.markers && !format.writes.dense && !format.writes.keys) {
    return Error{
        fmt::format("format '{}': writes.markers needs writes.dense or writes.keys", format.name)};
  }
  const auto& forms = format.rotation_forms;
  if (format.writes.quaternion_keys &&
      std::find(forms.begin(), forms.end(), RotationForm::quaternion) == forms.end()) {
    return Error{fmt::format("format '{}': writes.quaternion_keys needs RotationForm::quaternion",
                             format.name)};
  }
  return {};
}

}  // namespace

const FormatDescriptor* FormatRegistry::by_extension(std::string_view extension) const {
  for (const FormatDescriptor& format : formats_) {
    const auto& own = format.extensions;
    if (std::find(own.begin(), own.end(), extension) != own.end()) return &format;
  }
  return nullptr;
}

Status FormatRegistry::check_new(const FormatDescriptor& format) const {
  if (format.name.empty()) return Error{"a format needs a name"};
  const bool named = std::any_of(formats_.begin(), formats_.end(),
                                 [&](const FormatDescriptor& f) { return f.name == format.name; });
  if (named) return Error{fmt::format("format name '{}' is registered already", format.name)};
  const auto& extensions = format.extensions;
  if (extensions.empty()) return Error{fmt::format("format '{}' has no extensions", format.name)};
  for (const std::string& extension : extensions) {
    if (!well_formed_extension(extension)) {
      return Error{fmt::format("format '{}': extension '{}' must be a dot and lower-case text",
                               format.name, extension)};
    }
    const FormatDescriptor* owner = by_extension(extension);
    if (owner || std::count(extensions.begin(), extensions.end(), extension) > 1) {
      return Error{fmt::format("format '{}' cannot register {}: format '{}' has it already",
                               format.name, extension, owner ? owner->name : format.name)};
    }
  }
  return check_capabilities(format);
}

Status FormatRegistry::add(FormatDescriptor format) {
  if (Status valid = check_new(format); !valid) return valid;
  formats_.push_back(std::move(format));
  return {};
}

const FormatDescriptor* FormatRegistry::find(const std::filesystem::path& path) const {
  const std::filesystem::path stem = path.stem();
  if (stem.has_extension()) {
    if (const FormatDescriptor* format =
            by_extension(lower_extension(stem) + lower_extension(path)))
      return format;
  }
  return by_extension(lower_extension(path));
}

const FormatDescriptor* FormatRegistry::find_if(const std::filesystem::path& path,
                                                bool (*can)(const FormatDescriptor&)) const {
  const FormatDescriptor* format = find(path);
  return format && can(*format) ? format : nullptr;
}

const FormatDescriptor* FormatRegistry::clip_reader(const std::filesystem::path& path) const {
  return find_if(path, reads_clips);
}

const FormatDescriptor* FormatRegistry::skeleton_reader(const std::filesystem::path& path) const {
  return find_if(path, reads_skeletons);
}

const FormatDescriptor* FormatRegistry::keys_reader(const std::filesystem::path& path) const {
  return find_if(path, reads_keys);
}

const FormatDescriptor* FormatRegistry::dense_writer(const std::filesystem::path& path) const {
  return find_if(path, writes_dense);
}

const FormatDescriptor* FormatRegistry::keys_writer(const std::filesystem::path& path) const {
  return find_if(path, writes_keys);
}

const FormatDescriptor* FormatRegistry::quaternion_keys_writer(
    const std::filesystem::path& path) const {
  return find_if(path, writes_quaternion_keys);
}

const FormatDescriptor* FormatRegistry::reduction_writer(const std::filesystem::path& path) const {
  return find_if(path, [](const FormatDescriptor& f) {
    return writes_keys(f) || writes_quaternion_keys(f) || writes_dense(f) || writes_contacts(f);
  });
}

std::vector<std::string> FormatRegistry::extensions_where(bool (*can)(const FormatDescriptor&),
                                                          std::string_view mark) const {
  std::vector<std::string> words;
  for (const FormatDescriptor& format : formats_) {
    if (!can(format)) continue;
    for (const std::string& extension : format.extensions) {
      words.push_back(extension + std::string(mark));
    }
  }
  return words;
}

std::string FormatRegistry::clip_reader_extensions() const {
  return alternatives(extensions_where(reads_clips));
}

std::string FormatRegistry::clip_reader_extensions(bool (*also)(const FormatDescriptor&)) const {
  std::vector<std::string> words;
  for (const FormatDescriptor& format : formats_) {
    if (!reads_clips(format) || !also(format)) continue;
    words.insert(words.end(), format.extensions.begin(), format.extensions.end());
  }
  return words.empty() ? std::string("no format") : alternatives(words);
}

std::string FormatRegistry::skeleton_reader_extensions() const {
  return alternatives(extensions_where(reads_skeletons));
}

std::string FormatRegistry::keys_reader_extensions() const {
  return alternatives(extensions_where(reads_keys));
}

std::string FormatRegistry::dense_writer_extensions() const {
  return alternatives(extensions_where(writes_dense));
}

std::string FormatRegistry::keys_writer_extensions() const {
  return alternatives(extensions_where(writes_keys));
}

std::string FormatRegistry::quaternion_keys_writer_extensions() const {
  return alternatives(extensions_where(writes_quaternion_keys));
}

std::string FormatRegistry::reduction_writer_extensions() const {
  std::vector<std::string> words = extensions_where(
      [](const FormatDescriptor& f) { return writes_keys(f) || writes_quaternion_keys(f); },
      " (keys)");
  for (std::string& word : extensions_where([](const FormatDescriptor& f) {
         return !writes_keys(f) && !writes_quaternion_keys(f) && writes_dense(f);
       })) {
    words.push_back(std::move(word));
  }
  for (std::string& word : extensions_where(writes_contacts, " (contacts)")) {
    words.push_back(std::move(word));
  }
  return alternatives(words);
}

Status register_builtin_formats(FormatRegistry& registry) {
  for (FormatDescriptor (*describe)() :
       {&bvh::descriptor, &keys_json::descriptor, &maya_anim::descriptor, &csv::descriptor,
        &gltf::descriptor, &c3d::descriptor, &asf_amc::asf_descriptor, &asf_amc::amc_descriptor,
        &contacts_json::descriptor}) {
    if (Status added = registry.add(describe()); !added) return added;
  }
  return {};
}

const FormatRegistry& builtin_formats() {
  static const FormatRegistry registry = [] {
    FormatRegistry made;
    // Only a programmer's mistake in the built-in descriptors gets here.
    if (Status added = register_builtin_formats(made); !added) {
      throw std::logic_error(added.error().message);
    }
    return made;
  }();
  return registry;
}

}  // namespace keyfit
