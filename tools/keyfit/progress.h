// Progress on standard error: a bar redrawn in place when standard error is a terminal, plain
// lines when it is not (logs, pipes), nothing with --quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace keyfit::cli {

enum class ProgressStyle { bar, lines, none };

// Seconds a single run goes without progress under --progress auto.
inline constexpr double kProgressQuietStart = 1.5;

// --progress auto|bar|lines|none. auto: a bar when standard error is a terminal, plain lines
// when it is not, none with --quiet; the others as named (they win over --quiet). Unset for
// another name.
std::optional<ProgressStyle> progress_style(std::string_view choice, bool quiet);

// A batch's progress: files done of the total, frames a second, and the time left, estimated
// from the input bytes still to do at the rate of those done.
class BatchProgress {
 public:
  BatchProgress(ProgressStyle style, int files, std::uint64_t bytes);
  // A file ended: `line` says how ("walk.bvh: 2061 keys, 1.4 s"), `frames` and `bytes` count
  // towards the rates.
  void file_done(const std::string& line, std::int64_t frames, std::uint64_t bytes);
  // Redraws the bar (at most a few times a second) while files are running.
  void tick();
  // Clears the bar before the final table.
  void finish();

 private:
  void draw();
  ProgressStyle style_;
  int files_;
  std::uint64_t bytes_;
  int done_ = 0;
  std::int64_t frames_ = 0;
  std::uint64_t bytes_done_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point drawn_{};
};

// A single fit's progress: the bar (or a plain line every 10%) with the share done and the
// time left; nothing for the first `quiet_start` seconds, so that a short run prints none.
class RunProgress {
 public:
  RunProgress(ProgressStyle style, std::string name, double quiet_start);
  // `done` from 0 to 1; called from any thread.
  void update(double done);
  void finish();

 private:
  std::mutex mutex_;  // update() comes from the fitting threads
  ProgressStyle style_;
  std::string name_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point drawn_{};
  int last_tenth_ = 0;
  double quiet_start_ = 0.0;
  bool shown_ = false;
};

// "1h02m", "3m05s", "12s": a duration for people.
std::string human_duration(double seconds);

}  // namespace keyfit::cli
