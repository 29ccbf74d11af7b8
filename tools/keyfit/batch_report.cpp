#include "batch_report.h"

#include <fmt/format.h>

#include <algorithm>

namespace keyfit::cli {
namespace {

using nlohmann::json;

std::optional<double> max_of(const json& kind) {
  if (!kind.is_object() || kind.value("channels", 0) == 0) return std::nullopt;
  return kind.at("max").get<double>();
}

std::string_view state_name(FileState state) {
  switch (state) {
    case FileState::ok:
      return "ok";
    case FileState::skipped:
      return "skipped";
    case FileState::failed:
      break;
  }
  return "failed";
}

std::string cell(const std::optional<double>& value) {
  return value ? fmt::format("{:.5g}", *value) : "-";
}

json optional_number(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

int count(const std::vector<FileResult>& results, FileState state) {
  return static_cast<int>(std::count_if(results.begin(), results.end(),
                                        [&](const FileResult& r) { return r.state == state; }));
}

}  // namespace

FileFigures figures_of(const json& summary) {
  FileFigures figures;
  if (!summary.is_object()) return figures;
  figures.frames = summary.value("frames", std::int64_t{0});
  // The Euler keys when fitted, else the quaternion keys (glTF only), else the markers'.
  json totals = summary.value("totals", json(nullptr));
  if (totals.is_null() && summary.contains("quaternion")) totals = summary["quaternion"]["totals"];
  const auto channels = [](const json& kinds) {
    if (!kinds.is_object()) return 0;
    return kinds["rotation"].value("channels", 0) + kinds["translation"].value("channels", 0);
  };
  if (channels(totals) == 0 && summary.contains("markers") && summary["markers"].is_object()) {
    const json& markers = summary["markers"]["totals"];
    figures.keys = markers.value("keys", std::int64_t{0});
    figures.samples = markers.value("samples", std::int64_t{0});
    figures.length_max = max_of(markers);
    return figures;
  }
  if (!totals.is_object()) return figures;
  figures.keys = totals.value("keys", std::int64_t{0});
  figures.samples = totals.value("samples", std::int64_t{0});
  figures.rotation_max = max_of(totals.value("rotation", json(nullptr)));
  figures.length_max = max_of(totals.value("translation", json(nullptr)));
  return figures;
}

std::string result_line(const PlannedFile& file, const FileResult& result) {
  const std::string name = file.input.input.string();
  switch (result.state) {
    case FileState::ok:
      return fmt::format("{}: {} keys, {:.1f} s", name, figures_of(result.summary).keys,
                         result.seconds);
    case FileState::skipped:
      return fmt::format("{}: skipped, its outputs exist", name);
    case FileState::failed:
      break;
  }
  return fmt::format("{}: failed: {}", name, result.error);
}

void print_batch_table(const std::vector<PlannedFile>& files,
                       const std::vector<FileResult>& results, const BatchTotals& totals) {
  std::size_t width = 4;
  for (const PlannedFile& file : files) width = std::max(width, file.input.input.string().size());
  fmt::print("{:<{}}  {:<7}  {:>8}  {:>7}  {:>9}  {:>9}  {:>8}\n", "file", width, "status", "keys",
             "share", "rot max", "len max", "time");
  std::int64_t frames = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const FileResult& result = results[i];
    const std::string name = files[i].input.input.string();
    if (result.state != FileState::ok) {
      fmt::print("{:<{}}  {:<7}  {}\n", name, width, state_name(result.state),
                 result.state == FileState::failed ? result.error : "outputs exist");
      continue;
    }
    const FileFigures figures = figures_of(result.summary);
    frames += figures.frames;
    const double share = figures.samples > 0 ? 100.0 * static_cast<double>(figures.keys) /
                                                   static_cast<double>(figures.samples)
                                             : 0.0;
    fmt::print("{:<{}}  {:<7}  {:>8}  {:>6.2f}%  {:>9}  {:>9}  {:>6.1f} s\n", name, width, "ok",
               figures.keys, share, cell(figures.rotation_max), cell(figures.length_max),
               result.seconds);
    for (const PlannedFile::Skipped& skipped : files[i].not_written) {
      fmt::print("{:<{}}  not written as {}: {}\n", "", width, skipped.format, skipped.reason);
    }
  }
  fmt::print("files: {} ({} ok, {} failed, {} skipped); {} frames in {:.1f} s with {} jobs",
             files.size(), count(results, FileState::ok), count(results, FileState::failed),
             count(results, FileState::skipped), frames, totals.seconds, totals.jobs);
  if (totals.seconds > 0)
    fmt::print(", {:.0f} frames/s", static_cast<double>(frames) / totals.seconds);
  fmt::print("\n");
}

std::string batch_summary(const std::vector<PlannedFile>& files,
                          const std::vector<FileResult>& results, const BatchTotals& totals) {
  json entries = json::array();
  std::int64_t frames = 0;
  std::int64_t keys = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const FileResult& result = results[i];
    const FileFigures figures = figures_of(result.summary);
    frames += figures.frames;
    keys += figures.keys;
    json outputs = json::array();
    for (const std::filesystem::path& output : files[i].outputs) outputs.push_back(output.string());
    json not_written = json::array();
    for (const PlannedFile::Skipped& skipped : files[i].not_written) {
      not_written.push_back({{"format", skipped.format}, {"reason", skipped.reason}});
    }
    const bool ok = result.state == FileState::ok;
    entries.push_back({
        {"input", files[i].input.input.string()},
        {"outputs", outputs},
        {"not_written", not_written},
        {"status", state_name(result.state)},
        {"frames", ok ? json(figures.frames) : json(nullptr)},
        {"keys", ok ? json(figures.keys) : json(nullptr)},
        {"samples", ok ? json(figures.samples) : json(nullptr)},
        {"rotation_max", optional_number(figures.rotation_max)},
        {"length_max", optional_number(figures.length_max)},
        {"seconds", result.state == FileState::skipped ? json(nullptr) : json(result.seconds)},
        {"peak_memory_kib",
         result.state == FileState::skipped ? json(nullptr) : json(result.peak_kib)},
        {"error", result.state == FileState::failed ? json(result.error) : json(nullptr)},
        {"warnings", result.warnings},
        {"summary", ok ? result.summary : json(nullptr)},
    });
  }
  const json document = {
      {"format", "keyfit.batch"},
      {"version", 1},
      {"files", entries},
      {"totals",
       {{"files", files.size()},
        {"ok", count(results, FileState::ok)},
        {"failed", count(results, FileState::failed)},
        {"skipped", count(results, FileState::skipped)},
        {"frames", frames},
        {"keys", keys},
        {"seconds", totals.seconds},
        {"jobs", totals.jobs}}},
  };
  return document.dump(1) + "\n";
}

}  // namespace keyfit::cli
