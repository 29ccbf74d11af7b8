#include "batch_inputs.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <system_error>

#include "keyfit/io/format_registry.h"

namespace keyfit::cli {
namespace {

namespace fs = std::filesystem;

bool hidden(const fs::path& path) {
  return path.filename().string().starts_with('.');
}

// A capture a folder search takes: a clip reader's extension, not a key file's.
bool capture_file(const fs::path& path) {
  const FormatDescriptor* format = builtin_formats().clip_reader(path);
  return format != nullptr && !format->reads.keys;
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

Status add_folder(const fs::path& folder, const fs::path& outdir, std::vector<BatchInput>& inputs) {
  std::vector<BatchInput> found;
  std::error_code ec;
  fs::recursive_directory_iterator it(folder, ec);
  if (ec) return Error{fmt::format("{}: cannot read folder: {}", folder.string(), ec.message())};
  for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) return Error{fmt::format("{}: cannot read folder: {}", folder.string(), ec.message())};
    if (hidden(it->path()) || (it->is_directory(ec) && same_folder(it->path(), outdir))) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(ec) || !capture_file(it->path())) continue;
    found.push_back({it->path(), it->path().lexically_relative(folder)});
  }
  if (found.empty()) {
    return Error{
        fmt::format("{}: no capture file in this folder (looked for {}, in subfolders too)",
                    folder.string(), builtin_formats().clip_reader_extensions())};
  }
  std::sort(found.begin(), found.end(), [](const BatchInput& a, const BatchInput& b) {
    return a.relative.generic_string() < b.relative.generic_string();
  });
  inputs.insert(inputs.end(), found.begin(), found.end());
  return {};
}

}  // namespace

Result<std::vector<BatchInput>> discover_inputs(const std::vector<std::string>& given,
                                                const fs::path& outdir) {
  std::vector<BatchInput> inputs;
  for (const std::string& name : given) {
    const fs::path path(name);
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      if (Status added = add_folder(path, outdir, inputs); !added) return added.error();
    } else if (fs::exists(path, ec)) {
      inputs.push_back({path, path.filename()});
    } else {
      return Error{fmt::format("{}: no such file or folder", name)};
    }
  }
  return inputs;
}

fs::path output_path(const fs::path& outdir, const BatchInput& input,
                     const std::string& extension) {
  fs::path relative = input.relative;
  relative.replace_extension(extension);
  return outdir / relative;
}

Result<Shard> parse_shard(const std::string& text) {
  const auto error = [&] {
    return Error{fmt::format(
        "--shard: expected I/N with 0 <= I < N (I counts from 0, as $SLURM_ARRAY_TASK_ID of "
        "--array=0-15), got {}",
        text)};
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return error();
  Shard shard;
  const char* begin = text.data();
  const char* middle = begin + slash;
  const char* end = begin + text.size();
  const auto [index_end, index_ec] = std::from_chars(begin, middle, shard.index);
  const auto [count_end, count_ec] = std::from_chars(middle + 1, end, shard.count);
  if (index_ec != std::errc{} || index_end != middle || count_ec != std::errc{} ||
      count_end != end || shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    return error();
  }
  return shard;
}

bool in_shard(std::size_t index, Shard shard) {
  return index % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index);
}

}  // namespace keyfit::cli
