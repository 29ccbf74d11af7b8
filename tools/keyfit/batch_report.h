// What a batch did, file by file: the final table on standard output and the batch summary
// (`keyfit.batch`, version 1, docs/batch.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "batch_inputs.h"

namespace keyfit::cli {

// One input of the batch and what it is to write.
struct PlannedFile {
  BatchInput input;
  std::vector<std::filesystem::path> outputs;
  // Formats of --format this input's clip cannot carry (a C3D's markers in glTF): not written.
  struct Skipped {
    std::string format;
    std::string reason;
  };
  std::vector<Skipped> not_written;
  std::uint64_t bytes = 0;  // the input's size, for the time left
};

enum class FileState { ok, failed, skipped };

struct FileResult {
  FileState state = FileState::failed;
  std::string error;                  // failed: why, naming the file
  std::vector<std::string> warnings;  // what the reader repaired or ignored
  nlohmann::json summary;             // ok: the worker's keyfit.summary; null otherwise
  double seconds = 0;                 // wall time of its worker
  long peak_kib = 0;                  // peak resident memory of its worker
};

// The figures of a file's summary the table and the batch summary show.
struct FileFigures {
  std::int64_t frames = 0;
  std::int64_t keys = 0;
  std::int64_t samples = 0;
  std::optional<double> rotation_max;  // degrees
  std::optional<double> length_max;    // translations or markers, length units
};
FileFigures figures_of(const nlohmann::json& summary);

// "walk.bvh: 2061 keys, 1.4 s" or "bad.bvh: failed: MESSAGE": a progress line.
std::string result_line(const PlannedFile& file, const FileResult& result);

struct BatchTotals {
  double seconds = 0;  // wall time of the batch
  int jobs = 1;
};
// The final table: every file, its status, keys, share, largest errors and time, or its error.
void print_batch_table(const std::vector<PlannedFile>& files,
                       const std::vector<FileResult>& results, const BatchTotals& totals);

// The batch summary document.
std::string batch_summary(const std::vector<PlannedFile>& files,
                          const std::vector<FileResult>& results, const BatchTotals& totals);

}  // namespace keyfit::cli
