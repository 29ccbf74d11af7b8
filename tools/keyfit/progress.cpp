#include "progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace keyfit::cli {
namespace {

constexpr int kBarWidth = 24;
constexpr auto kRedraw = std::chrono::milliseconds(200);

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string bar(double share) {
  const int full = std::clamp(static_cast<int>(share * kBarWidth), 0, kBarWidth);
  return "[" + std::string(full, '#') + std::string(kBarWidth - full, '.') + "]";
}

}  // namespace

std::optional<ProgressStyle> progress_style(std::string_view choice, bool quiet) {
  if (choice == "bar") return ProgressStyle::bar;
  if (choice == "lines") return ProgressStyle::lines;
  if (choice == "none") return ProgressStyle::none;
  if (choice != "auto") return std::nullopt;
  if (quiet) return ProgressStyle::none;
  return isatty(STDERR_FILENO) ? ProgressStyle::bar : ProgressStyle::lines;
}

std::string human_duration(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, total / 60 % 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

BatchProgress::BatchProgress(ProgressStyle style, int files, std::uint64_t bytes)
    : style_(style), files_(files), bytes_(bytes) {}

void BatchProgress::file_done(const std::string& line, std::int64_t frames, std::uint64_t bytes) {
  ++done_;
  frames_ += frames;
  bytes_done_ += bytes;
  if (style_ == ProgressStyle::lines) {
    fmt::print(stderr, "keyfit: [{}/{}] {}\n", done_, files_, line);
  } else if (style_ == ProgressStyle::bar) {
    draw();
  }
}

void BatchProgress::tick() {
  if (style_ == ProgressStyle::bar && std::chrono::steady_clock::now() - drawn_ >= kRedraw) draw();
}

void BatchProgress::draw() {
  const double elapsed = seconds_since(start_);
  std::string left = "--";
  if (bytes_done_ > 0 && bytes_ > bytes_done_) {
    left = human_duration(elapsed * static_cast<double>(bytes_ - bytes_done_) /
                          static_cast<double>(bytes_done_));
  } else if (bytes_done_ >= bytes_) {
    left = "0s";
  }
  const double share = files_ > 0 ? static_cast<double>(done_) / files_ : 1.0;
  fmt::print(stderr, "\r{} {}/{} files, {:.0f} frames/s, {} left, {} elapsed\x1b[K", bar(share),
             done_, files_, elapsed > 0 ? static_cast<double>(frames_) / elapsed : 0.0, left,
             human_duration(elapsed));
  std::fflush(stderr);
  drawn_ = std::chrono::steady_clock::now();
}

void BatchProgress::finish() {
  if (style_ == ProgressStyle::bar) {
    fmt::print(stderr, "\r\x1b[K");
    std::fflush(stderr);
  }
}

RunProgress::RunProgress(ProgressStyle style, std::string name, double quiet_start)
    : style_(style), name_(std::move(name)), quiet_start_(quiet_start) {}

void RunProgress::update(double done) {
  if (style_ == ProgressStyle::none) return;
  const std::lock_guard lock(mutex_);
  const double elapsed = seconds_since(start_);
  if (elapsed < quiet_start_) return;
  done = std::clamp(done, 0.0, 1.0);
  const std::string left = done > 0 ? human_duration(elapsed * (1 - done) / done) : "--";
  if (style_ == ProgressStyle::bar) {
    if (std::chrono::steady_clock::now() - drawn_ < kRedraw) return;
    fmt::print(stderr, "\r{} {}: {:.0f}% fitted, {} left\x1b[K", bar(done), name_, 100 * done,
               left);
    std::fflush(stderr);
    drawn_ = std::chrono::steady_clock::now();
    shown_ = true;
    return;
  }
  const int tenth = static_cast<int>(done * 10);
  if (tenth <= last_tenth_ || tenth >= 10) return;
  last_tenth_ = tenth;
  fmt::print(stderr, "keyfit: {}: {}% fitted, {} left\n", name_, tenth * 10, left);
}

void RunProgress::finish() {
  const std::lock_guard lock(mutex_);
  if (shown_) {
    fmt::print(stderr, "\r\x1b[K");
    std::fflush(stderr);
  }
}

}  // namespace keyfit::cli
