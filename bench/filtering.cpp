// keyfit_filtering: does keyfit's default method take capture jitter out better than the
// filters of biomechanics? Gaussian noise of known size is added to smooth clips, and the
// result of each method is compared with the clean clip (design.md, 'Figures to beat', last
// paragraph). The target: closer to the clean clip than the best filter, with at most 10% of
// the samples as keys.
//
//   keyfit_filtering [--files a.bvh,b.bvh] [--mocap DIR] [--rotation-noise DEG]
//                    [--translation-noise UNITS] [--seed N] [--markdown] [--threads N]
//                    [--rotation-tolerance DEG] [--translation-tolerance UNITS]
//                    [--auto-factor K] [--keys channel|joint|pose] [--curve weighted|hermite]
//
// Noise model: white Gaussian noise of the given deviation added to every sample of the clip
// as read (degrees on rotation channels, file units on translation channels), channel by
// channel in clip order, from one std::mt19937_64 seeded with --seed for each file. Normal
// numbers come from Box-Muller on the engine's raw output, which the standard fixes bit for
// bit (std::normal_distribution's output differs between standard libraries), so the noise is
// the same everywhere up to the last bits of log/sin/cos. Noisy values keep full precision: a
// BVH file would round them to about 6 decimals, a quantisation error (1e-6 / sqrt(12)) far
// below the noise, which would only make the model less exactly Gaussian.
//
// Methods, each given the noisy clip:
//   keyfit    reduce (default ReduceSettings unless options say otherwise); its
//             keys sampled at every frame (sample_keyed_clip).
//   butter    zero-phase 4th-order Butterworth low-pass (butterworth_lowpass, no correction
//             for the two passes: -6 dB at the cutoff) at 4, 6, 8, 10 and 12 Hz, on every
//             unwrapped channel.
//   savgol    Savitzky-Golay (savitzky_golay), quadratic and cubic, over 7, 11, 15, 21 and 31
//             frames at 120 fps (scaled with the frame rate, kept odd), on every unwrapped
//             channel.
//   noisy     the noisy input itself, the error of doing nothing.
//
// Metric: clip_error (metrics.h) against the clean clip unwrapped, rotations modulo 360: RMS
// and max over all samples of rotation channels (degrees) and of translation channels (file
// units). A filter smears a real jump, such as an Euler flip that unwrapping cannot remove,
// over many frames, and that dominates its rotation error; so the rotation RMS and max are
// also given over the "no-flip" channels only: rotation channels whose clean unwrapped data
// never steps by more than 30 degrees between frames. Keys are a share of samples (keys over
// channels x frames), rotation keys a share of rotation samples. Seconds are the method's own
// work (fitting or filtering), not the error measurement; they are the only figures that vary
// between runs.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "keyfit/fit/filters.h"
#include "keyfit/io/formats.h"
#include "keyfit/metrics.h"
#include "keyfit/noise.h"
#include "keyfit/reduce.h"
#include "keyfit/rotation.h"
#include "numerics/robust_stats.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kFlipStepDegrees = 30.0;
constexpr double kMaxKeyShare = 0.10;  // the requirement's "at most 10% of the frames as keys"

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Rotation channels with a frame-to-frame step above kFlipStepDegrees after unwrapping.
std::vector<bool> flip_channels(const Clip& clean) {
  std::vector<bool> flips(static_cast<std::size_t>(clean.channel_count()), false);
  for (int c = 0; c < clean.channel_count(); ++c) {
    if (clean.channel_kind(c) != ChannelKind::rotation) continue;
    const auto v = clean.channel(c);
    for (std::size_t f = 1; f < v.size(); ++f) {
      if (std::abs(v[f] - v[f - 1]) > kFlipStepDegrees) flips[static_cast<std::size_t>(c)] = true;
    }
  }
  return flips;
}

// The compared figures, in table order; the best filter is marked in each.
enum Metric { rot_rms, rot_rms_no_flip, rot_max, rot_max_no_flip, trans_rms, trans_max, kMetrics };
using Errors = std::array<double, kMetrics>;

Errors measure(const Clip& clean, const Clip& estimate, const std::vector<bool>& flips) {
  const ClipError error = clip_error(clean, estimate);
  double square_sum = 0.0;
  double worst = 0.0;
  int channels = 0;
  for (int c = 0; c < clean.channel_count(); ++c) {
    if (clean.channel_kind(c) != ChannelKind::rotation || flips[static_cast<std::size_t>(c)])
      continue;
    const ChannelError& e = error.channels[static_cast<std::size_t>(c)];
    square_sum += e.rms * e.rms;  // every channel has the same frame count
    worst = std::max(worst, e.max);
    ++channels;
  }
  const double nan = std::nan("");
  const auto kind = [nan](const KindError& k, double value) { return k.channels ? value : nan; };
  Errors out;
  out[rot_rms] = kind(error.rotation, error.rotation.rms);
  out[rot_max] = kind(error.rotation, error.rotation.max);
  out[rot_rms_no_flip] = channels ? std::sqrt(square_sum / channels) : nan;
  out[rot_max_no_flip] = channels ? worst : nan;
  out[trans_rms] = kind(error.translation, error.translation.rms);
  out[trans_max] = kind(error.translation, error.translation.max);
  return out;
}

struct Row {
  std::string method;
  std::string setting;
  bool is_filter = false;
  std::optional<Errors> errors;  // unset when the method failed (see note)
  std::string keys = "-";
  std::string rotation_keys = "-";
  double seconds = 0.0;
  std::string note;
};

std::string percent(double part, double whole) {
  return fmt::format("{:.1f}%", 100.0 * part / whole);
}

// `filter` applied to every channel of `noisy`.
template <typename Filter>
Row filter_row(std::string method, std::string setting, const Clip& clean, const Clip& noisy,
               const std::vector<bool>& flips, Filter filter) {
  Row row;
  row.method = std::move(method);
  row.setting = std::move(setting);
  row.is_filter = true;
  Clip filtered = noisy;
  const auto start = Clock::now();
  for (int c = 0; c < noisy.channel_count(); ++c) {
    Result<std::vector<double>> values = filter(noisy.channel(c));
    if (!values) {
      row.note = values.error().message;
      return row;
    }
    std::copy(values->begin(), values->end(), filtered.channel(c).begin());
  }
  row.seconds = seconds_since(start);
  row.errors = measure(clean, filtered, flips);
  return row;
}

double median(std::vector<double> values) {
  return values.empty() ? std::nan("") : numerics::upper_median(values);
}

// The options that differ from ReduceSettings' defaults, for the table.
std::string describe(const ReduceSettings& options) {
  std::vector<std::string> parts;
  if (options.bounds.rotation)
    parts.push_back(fmt::format("rot tol {:g}", *options.bounds.rotation));
  if (options.bounds.translation)
    parts.push_back(fmt::format("trans tol {:g}", *options.bounds.translation));
  if (options.automatic.jitter_factor)
    parts.push_back(fmt::format("auto {:g} sigma", *options.automatic.jitter_factor));
  if (options.keys == KeySharing::joint) parts.push_back("joint keys");
  if (options.keys == KeySharing::pose) parts.push_back("pose keys");
  if (options.curve == CurveModel::hermite) parts.push_back("hermite");
  return parts.empty() ? "default" : fmt::format("{}", fmt::join(parts, ", "));
}

Row keyfit_row(const Clip& clean, const Clip& noisy, const std::vector<bool>& flips,
               const ReduceSettings& options, double& key_share) {
  const std::string setting = describe(options);
  Row row;
  row.method = "keyfit";
  row.setting = setting;
  const auto start = Clock::now();
  Result<Reduction> fit = reduce(noisy, options);
  row.seconds = seconds_since(start);
  if (!fit) {
    row.note = fit.error().message;
    return row;
  }
  double keys = 0, rotation_keys = 0, rotation_channels = 0;
  std::vector<double> tolerance[2], jitter[2];  // [0] translation, [1] rotation channels
  for (int c = 0; c < noisy.channel_count(); ++c) {
    const auto count =
        static_cast<double>(fit->keyed.channels[static_cast<std::size_t>(c)].keys.size());
    const bool rotation = noisy.channel_kind(c) == ChannelKind::rotation;
    keys += count;
    rotation_keys += rotation ? count : 0.0;
    rotation_channels += rotation ? 1.0 : 0.0;
    const ChannelFigures& report = fit->channels[static_cast<std::size_t>(c)];
    tolerance[rotation].push_back(report.tolerance);
    jitter[rotation].push_back(report.jitter);
  }
  const double frames = noisy.frame_count;
  key_share = keys / (noisy.channel_count() * frames);
  row.keys = percent(keys, noisy.channel_count() * frames);
  if (rotation_channels > 0) row.rotation_keys = percent(rotation_keys, rotation_channels * frames);
  row.errors = measure(clean, sample_keyed_clip(fit->keyed), flips);
  // The estimated jitter should come out near the noise added; the tolerance follows from it.
  row.note = fmt::format(
      "median tolerance {:.3g} deg, {:.3g} units; median jitter estimate "
      "{:.3g} deg, {:.3g} units",
      median(tolerance[1]), median(tolerance[0]), median(jitter[1]), median(jitter[0]));
  return row;
}

// ---------------------------------------------------------------------------------------------

struct Options {
  std::string mocap = KEYFIT_MOCAP_DIR;
  std::vector<std::string> files{"cmu_131_01.bvh", "cmu_131_02.bvh"};
  double rotation_noise = 0.5;
  double translation_noise = 0.3;
  std::uint64_t seed = 20261214;
  bool markdown = false;
  ReduceSettings fit;
};

// The lowest figure of any filter in each metric (NaN where no filter has one).
Errors best_filter(const std::vector<Row>& rows) {
  Errors best;
  best.fill(std::nan(""));
  for (const Row& row : rows) {
    if (!row.is_filter || !row.errors) continue;
    for (int m = 0; m < kMetrics; ++m) best[m] = std::fmin(best[m], (*row.errors)[m]);
  }
  return best;
}

std::string number(double value) {
  return std::isnan(value) ? "-" : fmt::format("{:.4f}", value);
}

// One row per method; the best filter in each metric is marked.
void print_table(const std::vector<Row>& rows, bool markdown) {
  const Errors best = best_filter(rows);
  const std::vector<std::string> header{
      "method",  "setting",         "keys %",    "rot keys %", "rot rms", "rot rms no-flip",
      "rot max", "rot max no-flip", "trans rms", "trans max",  "s",       "note"};
  std::vector<std::vector<std::string>> cells;
  for (const Row& row : rows) {
    std::vector<std::string> line{row.method, row.setting, row.keys, row.rotation_keys};
    for (int m = 0; m < kMetrics; ++m) {
      const double value = row.errors ? (*row.errors)[m] : std::nan("");
      std::string text = number(value);
      if (row.is_filter && value == best[m]) text = markdown ? "**" + text + "**" : text + "*";
      line.push_back(text);
    }
    line.push_back(row.errors ? fmt::format("{:.3f}", row.seconds) : "-");
    line.push_back(row.note);
    cells.push_back(std::move(line));
  }
  if (markdown) {
    const auto print_row = [](const std::vector<std::string>& row) {
      std::string text = "|";
      for (const std::string& cell : row) text += " " + cell + " |";
      std::puts(text.c_str());
    };
    print_row(header);
    std::string rule = "|";
    for (std::size_t c = 0; c < header.size(); ++c)
      rule += c < 2 || c + 1 == header.size() ? "---|" : "--:|";
    std::puts(rule.c_str());
    for (const auto& row : cells) print_row(row);
  } else {
    std::vector<std::size_t> width(header.size());
    for (std::size_t c = 0; c < header.size(); ++c) {
      width[c] = header[c].size();
      for (const auto& row : cells) width[c] = std::max(width[c], row[c].size());
    }
    const auto print_row = [&](const std::vector<std::string>& row) {
      std::string text;
      for (std::size_t c = 0; c < row.size(); ++c) {
        // Names and notes left-aligned, numbers right-aligned.
        const bool left = c < 2 || c + 1 == row.size();
        text += left ? fmt::format("{:<{}}  ", row[c], width[c])
                     : fmt::format("{:>{}}  ", row[c], width[c]);
      }
      while (!text.empty() && text.back() == ' ') text.pop_back();
      std::puts(text.c_str());
    };
    print_row(header);
    for (const auto& row : cells) print_row(row);
  }
  std::puts("");
}

// keyfit against the best filter of each metric, and whether the target is met.
void print_verdict(const std::vector<Row>& rows, double key_share) {
  const Row& keyfit = rows.front();
  const Errors best = best_filter(rows);
  if (!keyfit.errors) {
    std::printf("keyfit vs best filter: keyfit failed: %s\n\n", keyfit.note.c_str());
    return;
  }
  const Errors& k = *keyfit.errors;
  // The target, as design.md reads it: lower RMS than the best filter over all rotation
  // channels, over the no-flip ones and over translations, with at most 10% keys. NaN (no
  // channel of a kind) compares false, so a missing kind does not fail it.
  std::vector<std::string> missed;
  if (k[rot_rms] >= best[rot_rms]) missed.push_back("rot");
  if (k[rot_rms_no_flip] >= best[rot_rms_no_flip]) missed.push_back("rot no-flip");
  if (k[trans_rms] >= best[trans_rms]) missed.push_back("trans");
  if (key_share > kMaxKeyShare) missed.push_back("keys");
  const std::string verdict =
      missed.empty() ? "met" : fmt::format("not met ({})", fmt::join(missed, ", "));
  std::printf(
      "keyfit vs best filter: rot %s vs %s deg (no-flip %s vs %s), trans %s vs %s units, keys "
      "%.1f%%: target %s\n\n",
      number(k[rot_rms]).c_str(), number(best[rot_rms]).c_str(), number(k[rot_rms_no_flip]).c_str(),
      number(best[rot_rms_no_flip]).c_str(), number(k[trans_rms]).c_str(),
      number(best[trans_rms]).c_str(), 100.0 * key_share, verdict.c_str());
}

// Odd, at least `smallest`: a window of `frames_at_120` frames at 120 fps, at `fps`.
int scaled_window(int frames_at_120, double fps, int smallest) {
  int window = static_cast<int>(std::lround(frames_at_120 * fps / 120.0));
  window = std::max(window, smallest);
  return window % 2 ? window : window + 1;
}

bool run_file(const fs::path& path, const Options& options) {
  Result<Clip> read = read_clip(path);
  if (!read) {
    std::fprintf(stderr, "keyfit_filtering: %s\n", read.error().message.c_str());
    return false;
  }
  Clip clean = *read;
  unwrap_rotations(clean);
  // Noise on the clip as read, as a capture's jitter would be; unwrapped again for filtering.
  Clip noisy_raw = *read;
  add_jitter(noisy_raw, options.rotation_noise, options.translation_noise, options.seed);
  Clip noisy = noisy_raw;
  unwrap_rotations(noisy);
  const std::vector<bool> flips = flip_channels(clean);
  const double fps = 1.0 / clean.frame_time;

  int rotation_channels = 0;
  for (int c = 0; c < clean.channel_count(); ++c)
    rotation_channels += clean.channel_kind(c) == ChannelKind::rotation;
  std::printf(
      "%s: %d frames at %.4g fps, %d channels (%d rotation); noise %g deg, %g units, seed %llu; "
      "%d of %d rotation channels step by more than %g deg in the clean clip (left out of the "
      "no-flip columns)\n\n",
      path.filename().string().c_str(), clean.frame_count, fps, clean.channel_count(),
      rotation_channels, options.rotation_noise, options.translation_noise,
      static_cast<unsigned long long>(options.seed),
      static_cast<int>(std::count(flips.begin(), flips.end(), true)), rotation_channels,
      kFlipStepDegrees);

  std::vector<Row> rows;
  double key_share = 0.0;
  rows.push_back(keyfit_row(clean, noisy_raw, flips, options.fit, key_share));
  for (double hz : {4.0, 6.0, 8.0, 10.0, 12.0}) {
    rows.push_back(
        filter_row("butter", fmt::format("order 4, {:g} Hz", hz), clean, noisy, flips,
                   [&](std::span<const double> v) { return butterworth_lowpass(v, hz, fps, 4); }));
  }
  for (int order : {2, 3}) {
    for (int frames : {7, 11, 15, 21, 31}) {
      const int window = scaled_window(frames, fps, order + 2);
      rows.push_back(filter_row(
          "savgol", fmt::format("{}, {} frames", order == 2 ? "quadratic" : "cubic", window), clean,
          noisy, flips,
          [&](std::span<const double> v) { return savitzky_golay(v, window, order); }));
    }
  }
  Row input;
  input.method = "noisy";
  input.setting = "no filtering";
  input.errors = measure(clean, noisy, flips);
  rows.push_back(std::move(input));

  print_table(rows, options.markdown);
  print_verdict(rows, key_share);
  std::fflush(stdout);
  return true;
}

int run(int argc, char** argv) {
  Options options;
  CLI::App app{
      "keyfit's filtering benchmark: keyfit's default method against Butterworth and "
      "Savitzky-Golay filters on clips with Gaussian noise of known size added"};
  app.add_option("--files", options.files, "BVH files: names in MOCAP/bvh (or MOCAP), or paths")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--mocap", options.mocap, "Folder of BVH files, or one with a bvh/ subfolder")
      ->capture_default_str();
  app.add_option("--rotation-noise", options.rotation_noise,
                 "Deviation of the noise added to rotations, degrees")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--translation-noise", options.translation_noise,
                 "Deviation of the noise added to translations, file units")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of the noise")->capture_default_str();
  app.add_flag("--markdown", options.markdown, "Print Markdown tables");
  app.add_option("--rotation-tolerance", options.fit.bounds.rotation,
                 "keyfit: tolerance on rotations, degrees (default automatic)")
      ->check(CLI::PositiveNumber);
  app.add_option("--translation-tolerance", options.fit.bounds.translation,
                 "keyfit: tolerance on translations, file units (default automatic)")
      ->check(CLI::PositiveNumber);
  app.add_option("--auto-factor", options.fit.automatic.jitter_factor,
                 "keyfit: automatic tolerance in jitter deviations (default sqrt(2 ln N) + 0.5)")
      ->check(CLI::PositiveNumber);
  std::string keys = "channel";
  std::string curve = "weighted";
  app.add_option("--keys", keys, "keyfit: key times per channel, joint or pose")
      ->check(CLI::IsMember({"channel", "joint", "pose"}))
      ->capture_default_str();
  app.add_option("--curve", curve, "keyfit: weighted (free time handles) or hermite")
      ->check(CLI::IsMember({"weighted", "hermite"}))
      ->capture_default_str();
  app.add_option("--threads", options.fit.threads,
                 "keyfit: threads (0 = one per hardware thread); results do not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  options.fit.keys = key_sharing_named(keys).value_or(KeySharing::channel);
  options.fit.curve = curve_model_named(curve).value_or(CurveModel::weighted);

  fs::path folder = options.mocap;
  if (fs::is_directory(folder / "bvh")) folder /= "bvh";
  bool ok = true;
  for (const std::string& name : options.files) {
    const fs::path path = fs::exists(name) ? fs::path(name) : folder / name;
    ok = run_file(path, options) && ok;
  }
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace keyfit

int main(int argc, char** argv) {
  return keyfit::run(argc, argv);
}
