#include "keyfit/io/file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

namespace keyfit {

Result<std::string> read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Error{fmt::format("{}: is a directory, not a file", path.string())};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno))};
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) return Error{fmt::format("{}: read failed", path.string())};
  return contents.str();
}

Status write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  const std::filesystem::path folder =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::random_device entropy;
  const std::filesystem::path temporary =
      folder / fmt::format(".{}.{}-{:08x}.tmp", path.filename().string(), ::getpid(), entropy());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      return Error{
          fmt::format("{}: cannot create output: {}", path.string(), std::strerror(errno))};
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(temporary);
      return Error{fmt::format("{}: write failed", path.string())};
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    return Error{fmt::format("{}: cannot move output into place: {}", path.string(), ec.message())};
  }
  return {};
}

}  // namespace keyfit
