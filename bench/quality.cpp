// keyfit_quality: keys kept and error of keyfit's default method and of the baselines, per file
// of a folder of BVH captures, per method and tolerance; then a summary over all files, the
// figures design.md's 'Figures to beat' compares. --pose compares pose keys at equal key counts.
//
//   keyfit_quality [DIR] [--mocap DIR] [--files a.bvh,b.bvh] [--tolerances 0.5,1.0]
//                  [--methods default,paper,rdp,greedy,uniform,blender] [--blender-results DIR]
//                  [--min-frames 60] [--markdown] [--pose [--pose-shares 5,10,15]]
//
// Every clip is read with bvh::read_file and unwrapped (unwrap_rotations). A tolerance T is a
// bound in degrees on rotation channels and T file units on translation channels. Errors are
// keyfit::keyed_error (metrics.h): the curves sampled at every frame against the unwrapped
// input, rotations modulo 360. "joint max" is the world-space error of every joint and end site
// by forward kinematics (baselines::max_joint_error), in length units: it does not depend on
// how a method parametrises rotations, which matters for Blender (below).
//
// Methods:
//   default  reduce with rotation_tolerance = translation_tolerance = T. Printed
//            against the input; the note gives the error against the fit's `target` clip
//            (what the curves were fitted to).
//   paper    reduce_paper with default options; it has no tolerance (column '-'), so it runs
//            once per file.
//   rdp      RDP key frames, Catmull-Rom tangents, insertion until within T (baselines.h).
//   greedy   greedy insertion at the worst frame, Catmull-Rom tangents, within T.
//   uniform  the largest uniform key spacing whose Catmull-Rom curve is within T.
//   blender  read from --blender-results DIR, the JSON files bench/run_blender.sh writes (one
//            per file and tolerance, matched by the "file" and "error" fields in them); the
//            curves Blender decimated, mapped back into the file's channels by the script,
//            are measured by the same code as every other method. Blender decimates its own
//            channels (each rotation re-expressed in the bone's rest frame), where it keeps
//            the margin, as the note shows; in the file's channels the error can be far larger
//            near gimbal lock of the file's Euler order, while the joint error stays small.
//            Skipped with a note when no result exists. Its seconds are the decimate step only.
//
// --pose: for K = 5%, 10% and 15% of the frames, Salient Poses (baselines.h, exactly K keys,
// minimax chord error of the joint positions) against reduce with keys = pose.
// keyfit's pose mode takes a world-space joint tolerance, not a key count, so the tolerance is
// found by bisection: the smallest joint tolerance (to 1%, at most 14 fits) whose key count is
// at most K, and of the fits tried with at most K keys the one of lowest error is reported.
// Both are then measured the same way: max world-space joint error (every joint and
// end site, every frame) of the sampled curves against the data (max_joint_error). Salient
// Poses' keys are measured twice: channels through Catmull-Rom curves, as every baseline here,
// and channels interpolated linearly between the keys.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "baselines.h"
#include "keyfit/fit/paper.h"
#include "keyfit/io/bvh.h"
#include "keyfit/metrics.h"
#include "keyfit/reduce.h"
#include "keyfit/rotation.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// Tables, as aligned text or as Markdown.

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  bool empty() const { return rows_.empty(); }

  void print(bool markdown) const {
    if (markdown) {
      print_markdown_row(header_);
      std::string rule = "|";
      for (std::size_t c = 0; c < header_.size(); ++c) rule += c < 2 ? "---|" : "--:|";
      std::puts(rule.c_str());
      for (const auto& row : rows_) print_markdown_row(row);
    } else {
      std::vector<std::size_t> width(header_.size(), 0);
      for (std::size_t c = 0; c < header_.size(); ++c) width[c] = header_[c].size();
      for (const auto& row : rows_) {
        for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
          width[c] = std::max(width[c], row[c].size());
        }
      }
      print_text_row(header_, width);
      for (const auto& row : rows_) print_text_row(row, width);
    }
    std::puts("");
    std::fflush(stdout);
  }

 private:
  static void print_markdown_row(const std::vector<std::string>& row) {
    std::string line = "|";
    for (const std::string& cell : row) line += " " + cell + " |";
    std::puts(line.c_str());
  }
  static void print_text_row(const std::vector<std::string>& row,
                             const std::vector<std::size_t>& width) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      // Names left-aligned, numbers right-aligned; the last column (notes) is not padded.
      const bool left = c < 2 || c + 1 == row.size();
      if (c + 1 == row.size() && left) {
        line += row[c];
      } else {
        line += left ? fmt::format("{:<{}}  ", row[c], width[c])
                     : fmt::format("{:>{}}  ", row[c], width[c]);
      }
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::puts(line.c_str());
  }

  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

std::string percent(long long part, long long whole) {
  return whole > 0 ? fmt::format("{:.1f}%",
                                 100.0 * static_cast<double>(part) / static_cast<double>(whole))
                   : "-";
}
std::string number(double value, int digits = 3) {
  if (std::isnan(value)) return "-";
  return fmt::format("{:.{}f}", value, digits);
}

// ---------------------------------------------------------------------------------------------
// One method on one file at one tolerance.

struct Measurement {
  bool ran = false;
  long long keys = 0;
  long long rotation_keys = 0;
  long long samples = 0;
  long long rotation_samples = 0;
  KindError rotation;
  KindError translation;
  double joint_max = 0.0;  // world-space, every joint and end site, length units
  double seconds = 0.0;
  std::string note;
};

void count_keys(const Clip& clip, const KeyedClip& keyed, Measurement& m) {
  for (int c = 0; c < clip.channel_count(); ++c) {
    const auto keys =
        static_cast<long long>(keyed.channels[static_cast<std::size_t>(c)].keys.size());
    m.keys += keys;
    if (clip.channel_kind(c) == ChannelKind::rotation) m.rotation_keys += keys;
  }
}

void count_samples(const Clip& clip, Measurement& m) {
  for (int c = 0; c < clip.channel_count(); ++c) {
    m.samples += clip.frame_count;
    if (clip.channel_kind(c) == ChannelKind::rotation) m.rotation_samples += clip.frame_count;
  }
}

Measurement measure_keyed(const Clip& clip, const KeyedClip& keyed, double seconds) {
  Measurement m;
  m.ran = true;
  m.seconds = seconds;
  count_samples(clip, m);
  count_keys(clip, keyed, m);
  const Clip sampled = sample_keyed_clip(keyed);
  const ClipError error = clip_error(clip, sampled);
  m.rotation = error.rotation;
  m.translation = error.translation;
  m.joint_max = baselines::max_joint_error(clip, sampled);
  if (const Status valid = validate_keyed_clip(keyed); !valid) {
    m.note = "invalid keys: " + valid.error().message;
  }
  return m;
}

Measurement run_default(const Clip& raw, const Clip& clip, double tolerance, int threads) {
  ReduceSettings options;
  options.bounds.rotation = tolerance;
  options.bounds.translation = tolerance;
  options.threads = threads;
  const auto start = Clock::now();
  Result<Reduction> fit = reduce(raw, options);
  const double seconds = seconds_since(start);
  if (!fit) {
    Measurement m;
    m.note = "failed: " + fit.error().message;
    return m;
  }
  Measurement m = measure_keyed(clip, fit->keyed, seconds);
  const ClipError target = keyed_error(fit->target, fit->keyed);
  m.note += fmt::format("{}vs target: rot max {:.3f}, trans max {:.3f}", m.note.empty() ? "" : "; ",
                        target.rotation.max, target.translation.max);
  return m;
}

Measurement run_paper(const Clip& clip, int threads) {
  PaperOptions options;
  options.threads = threads;
  const auto start = Clock::now();
  PaperClipFit fit = reduce_paper(clip, options);
  return measure_keyed(clip, fit.keyed, seconds_since(start));
}

Measurement run_baseline(const Clip& clip, baselines::Method method, double tolerance,
                         int threads) {
  const auto start = Clock::now();
  const KeyedClip keyed = baselines::reduce_baseline(clip, method, tolerance, tolerance, threads);
  return measure_keyed(clip, keyed, seconds_since(start));
}

// Blender results: file name and tolerance -> JSON file.
struct BlenderIndex {
  std::map<std::pair<std::string, double>, fs::path> files;
  std::string problem;  // why there is nothing to read, if so
};

BlenderIndex index_blender_results(const std::optional<fs::path>& folder) {
  BlenderIndex index;
  if (!folder) {
    index.problem = "no --blender-results folder given (see bench/run_blender.sh)";
    return index;
  }
  std::error_code error;
  if (!fs::is_directory(*folder, error)) {
    index.problem = fmt::format("{} is not a folder", folder->string());
    return index;
  }
  for (const auto& entry : fs::directory_iterator(*folder, error)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    try {
      const nlohmann::json json = nlohmann::json::parse(in);
      index.files[{json.at("file").get<std::string>(), json.at("error").get<double>()}] =
          entry.path();
    } catch (const std::exception&) {
      continue;  // not one of ours
    }
  }
  return index;
}

Measurement run_blender(const BlenderIndex& index, const std::string& file, const Clip& clip,
                        double tolerance) {
  Measurement m;
  if (!index.problem.empty()) {
    m.note = "skipped: " + index.problem;
    return m;
  }
  const auto found = index.files.find({file, tolerance});
  if (found == index.files.end()) {
    m.note = "skipped: no Blender result for this file and tolerance";
    return m;
  }
  nlohmann::json json;
  try {
    std::ifstream in(found->second);
    json = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    m.note = fmt::format("skipped: {}: {}", found->second.string(), e.what());
    return m;
  }
  if (json.at("frames").get<int>() != clip.frame_count) {
    m.note = fmt::format("skipped: Blender saw {} frames, keyfit {}", json.at("frames").get<int>(),
                         clip.frame_count);
    return m;
  }
  // The decimated curves in the file's channels; channels Blender does not animate (there are
  // none in a valid BVH) would keep the data and be reported.
  Clip fitted = clip;
  std::map<std::string, int> by_label;
  for (int c = 0; c < clip.channel_count(); ++c) by_label[clip.channel_label(c)] = c;
  std::set<int> seen;
  for (const auto& channel : json.at("channels")) {
    const std::string label = fmt::format("{}.{}", channel.at("joint").get<std::string>(),
                                          channel.at("channel").get<std::string>());
    const auto c = by_label.find(label);
    const auto& values = channel.at("values");
    if (c == by_label.end() || values.size() != static_cast<std::size_t>(clip.frame_count))
      continue;
    auto out = fitted.channel(c->second);
    for (std::size_t f = 0; f < out.size(); ++f) out[f] = values[f].get<double>();
    seen.insert(c->second);
  }
  m.ran = true;
  count_samples(clip, m);
  for (const auto& curve : json.at("fcurves")) {
    const auto keys = curve.at("keyframes").get<long long>();
    m.keys += keys;
    if (curve.at("kind").get<std::string>() == "rotation") m.rotation_keys += keys;
  }
  const ClipError error = clip_error(clip, fitted);
  m.rotation = error.rotation;
  m.translation = error.translation;
  m.joint_max = baselines::max_joint_error(clip, fitted);
  m.seconds = json.at("seconds").at("decimate").get<double>();
  double own_rotation = 0.0;
  double own_translation = 0.0;
  for (const auto& curve : json.at("fcurves")) {
    double& worst =
        curve.at("kind").get<std::string>() == "rotation" ? own_rotation : own_translation;
    worst = std::max(worst, curve.at("max_error").get<double>());
  }
  m.note = fmt::format("in Blender's channels: rot max {:.3f}, trans max {:.3f}", own_rotation,
                       own_translation);
  if (static_cast<int>(seen.size()) != clip.channel_count()) {
    m.note += fmt::format("; {} of {} channels matched", seen.size(), clip.channel_count());
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// Pose keys at equal key counts.

int distinct_key_frames(const KeyedClip& keyed) {
  std::set<double> frames;
  for (const KeyedChannel& channel : keyed.channels) {
    for (const Key& key : channel.keys) frames.insert(key.frame);
  }
  return static_cast<int>(frames.size());
}

struct PoseFit {
  bool ok = false;
  int keys = 0;
  double tolerance = 0.0;
  double error = 0.0;
  int fits = 0;
  std::string note;
};

// Bisection for the smallest joint tolerance (to 1%, at most 14 fits) for which keyfit's pose
// mode uses at most `keys` key frames; returns the fit of lowest error among those tried.
PoseFit keyfit_pose_at_most(const Clip& raw, const Clip& clip, int keys, double start_tolerance,
                            int threads) {
  PoseFit best;
  const auto fit_at = [&](double tolerance) -> std::optional<std::pair<int, KeyedClip>> {
    ReduceSettings options;
    options.keys = KeySharing::pose;
    options.bounds.joint = tolerance;
    options.threads = threads;
    Result<Reduction> fit = reduce(raw, options);
    ++best.fits;
    if (!fit) {
      best.note = fit.error().message;
      return std::nullopt;
    }
    return std::pair{distinct_key_frames(fit->keyed), std::move(fit->keyed)};
  };
  // Key counts are not monotonic in the tolerance: of all fits with few enough keys, keep the
  // one of lowest measured error.
  const auto accept = [&](double tolerance, int count, const KeyedClip& keyed) {
    const double error = baselines::max_joint_error(clip, sample_keyed_clip(keyed));
    if (best.ok && error >= best.error) return;
    best.ok = true;
    best.keys = count;
    best.tolerance = tolerance;
    best.error = error;
  };
  // Bracket: lo uses more than `keys` keys, hi at most `keys`.
  double lo = 0.0;
  double hi = std::max(start_tolerance, 1e-6);
  for (;;) {
    auto fit = fit_at(hi);
    if (!fit) return best;
    if (fit->first <= keys) {
      accept(hi, fit->first, fit->second);
      break;
    }
    lo = hi;
    hi *= 2;
    if (best.fits >= 14) {
      best.note = "no tolerance found with few enough keys";
      return best;
    }
  }
  while (best.fits < 14 && hi - lo > 0.01 * hi) {
    const double mid = lo > 0 ? std::sqrt(lo * hi) : 0.5 * hi;
    auto fit = fit_at(mid);
    if (!fit) break;
    if (fit->first <= keys) {
      hi = mid;
      accept(mid, fit->first, fit->second);
    } else {
      lo = mid;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------

struct Options {
  std::string mocap = KEYFIT_MOCAP_DIR;
  std::vector<std::string> files;
  std::vector<double> tolerances{0.5, 1.0};
  std::vector<std::string> methods{"default", "paper", "rdp", "greedy", "uniform", "blender"};
  std::optional<std::string> blender_results;
  int min_frames = 60;
  bool markdown = false;
  bool pose = false;
  std::vector<double> pose_shares{5, 10, 15};
  int max_span = 300;
  int threads = 0;
};

// DIR/bvh when it exists (the layout of ../shared/mocap), else DIR itself.
std::vector<fs::path> list_files(const Options& options, std::string& problem) {
  fs::path folder = options.mocap;
  if (fs::is_directory(folder / "bvh")) folder /= "bvh";
  std::vector<fs::path> files;
  std::error_code error;
  if (!options.files.empty()) {
    for (const std::string& name : options.files) {
      fs::path path = name;
      if (!fs::exists(path)) path = folder / name;
      files.push_back(path);
    }
    return files;
  }
  if (!fs::is_directory(folder, error)) {
    problem = fmt::format("{} is not a folder", folder.string());
    return files;
  }
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (entry.is_regular_file() && extension == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) problem = fmt::format("no .bvh files in {}", folder.string());
  return files;
}

struct Loaded {
  std::string name;
  Clip raw;   // as read
  Clip clip;  // unwrapped
};

std::optional<Loaded> load(const fs::path& path, const Options& options) {
  Result<Clip> clip = bvh::read_file(path);
  if (!clip) {
    std::fprintf(stderr, "keyfit_quality: %s\n", clip.error().message.c_str());
    return std::nullopt;
  }
  if (clip->frame_count < options.min_frames) {
    std::fprintf(stderr, "keyfit_quality: skipping %s: %d frames, fewer than --min-frames %d\n",
                 path.filename().string().c_str(), clip->frame_count, options.min_frames);
    return std::nullopt;
  }
  Loaded loaded{path.filename().string(), *clip, std::move(*clip)};
  unwrap_rotations(loaded.clip);
  return loaded;
}

constexpr double kNoTolerance = -1.0;

struct Total {
  int files = 0;
  long long keys = 0, rotation_keys = 0, samples = 0, rotation_samples = 0;
  double rotation_max = 0.0, translation_max = 0.0, joint_max = 0.0;
  double seconds_min = 1e300, seconds_max = 0.0, seconds = 0.0;
};

int run_reduction(const Options& options, const std::vector<fs::path>& files) {
  const BlenderIndex blender = index_blender_results(
      options.blender_results ? std::optional<fs::path>(*options.blender_results) : std::nullopt);
  // Keyed by (method order, tolerance); the paper runs without a tolerance, kNoTolerance.
  std::map<std::pair<std::size_t, double>, Total> totals;
  std::set<std::string> skipped_notes;
  for (const fs::path& path : files) {
    std::optional<Loaded> loaded = load(path, options);
    if (!loaded) continue;
    const Clip& clip = loaded->clip;
    Table table({"file", "method", "tol", "keys", "keys %", "rot keys %", "rot max", "rot rms",
                 "trans max", "trans rms", "joint max", "s", "note"});
    for (std::size_t order = 0; order < options.methods.size(); ++order) {
      const std::string& method = options.methods[order];
      const bool once = method == "paper";
      const std::vector<double> tolerances =
          once ? std::vector<double>{kNoTolerance} : options.tolerances;
      for (double tolerance : tolerances) {
        Measurement m;
        if (method == "default") {
          m = run_default(loaded->raw, clip, tolerance, options.threads);
        } else if (method == "paper") {
          m = run_paper(clip, options.threads);
        } else if (method == "rdp") {
          m = run_baseline(clip, baselines::Method::rdp, tolerance, options.threads);
        } else if (method == "greedy") {
          m = run_baseline(clip, baselines::Method::greedy, tolerance, options.threads);
        } else if (method == "uniform") {
          m = run_baseline(clip, baselines::Method::uniform, tolerance, options.threads);
        } else {
          m = run_blender(blender, loaded->name, clip, tolerance);
        }
        const std::string tol = tolerance == kNoTolerance ? "-" : number(tolerance, 2);
        if (!m.ran) {
          if (method == "blender" && !blender.problem.empty()) {
            skipped_notes.insert("blender: " + m.note);
            continue;
          }
          table.add(
              {loaded->name, method, tol, "-", "-", "-", "-", "-", "-", "-", "-", "-", m.note});
          continue;
        }
        table.add({loaded->name, method, tol, std::to_string(m.keys), percent(m.keys, m.samples),
                   percent(m.rotation_keys, m.rotation_samples), number(m.rotation.max),
                   number(m.rotation.rms), number(m.translation.max), number(m.translation.rms),
                   number(m.joint_max), number(m.seconds, 2), m.note});
        Total& total = totals[{order, tolerance}];
        ++total.files;
        total.keys += m.keys;
        total.rotation_keys += m.rotation_keys;
        total.samples += m.samples;
        total.rotation_samples += m.rotation_samples;
        total.rotation_max = std::max(total.rotation_max, m.rotation.max);
        total.translation_max = std::max(total.translation_max, m.translation.max);
        total.joint_max = std::max(total.joint_max, m.joint_max);
        total.seconds += m.seconds;
        total.seconds_min = std::min(total.seconds_min, m.seconds);
        total.seconds_max = std::max(total.seconds_max, m.seconds);
      }
    }
    table.print(options.markdown);
  }
  for (const std::string& note : skipped_notes) std::printf("%s\n\n", note.c_str());

  std::printf("Summary: keys as a share of samples, over every file measured\n\n");
  Table summary({"method", "tol", "files", "rot keys %", "all keys %", "worst rot max",
                 "worst trans max", "worst joint max", "s a file", "s total"});
  for (const auto& [key, total] : totals) {
    const std::string tol = key.second == kNoTolerance ? "-" : number(key.second, 2);
    summary.add({options.methods[key.first], tol, std::to_string(total.files),
                 percent(total.rotation_keys, total.rotation_samples),
                 percent(total.keys, total.samples), number(total.rotation_max),
                 number(total.translation_max), number(total.joint_max),
                 fmt::format("{:.2f}-{:.2f}", total.seconds_min, total.seconds_max),
                 number(total.seconds, 1)});
  }
  summary.print(options.markdown);
  return 0;
}

int run_pose(const Options& options, const std::vector<fs::path>& files) {
  Table table({"file", "method", "K", "keys", "keys % of frames", "max joint error", "tolerance",
               "s", "note"});
  struct PoseTotal {
    int files = 0;
    double worst_salient = 0, worst_linear = 0, worst_keyfit = 0;
    int keyfit_better = 0;
  };
  std::map<double, PoseTotal> totals;
  for (const fs::path& path : files) {
    std::optional<Loaded> loaded = load(path, options);
    if (!loaded) continue;
    const Clip& clip = loaded->clip;
    std::vector<int> counts;
    for (double share : options.pose_shares) {
      counts.push_back(
          std::max(2, static_cast<int>(std::lround(share / 100.0 * clip.frame_count))));
    }
    auto start = Clock::now();
    const baselines::SalientTable salient =
        baselines::salient_table(clip, options.max_span, options.threads);
    const double table_seconds = seconds_since(start);
    start = Clock::now();
    const std::vector<baselines::SalientSelection> selections =
        baselines::salient_poses(salient, counts);
    const double dp_seconds = seconds_since(start);
    for (std::size_t n = 0; n < counts.size(); ++n) {
      const baselines::SalientSelection& s = selections[n];
      const std::string share = fmt::format("{:g}%", options.pose_shares[n]);
      if (s.frames.empty()) {
        table.add({loaded->name, "salient", share, "-", "-", "-", "-", "-",
                   fmt::format("infeasible with --max-span {}", options.max_span)});
        continue;
      }
      const double salient_error = baselines::max_joint_error(
          clip, sample_keyed_clip(baselines::pose_keys_catmull_rom(clip, s.frames)));
      const double linear_error = baselines::max_joint_error(
          clip, sample_keyed_clip(baselines::pose_keys_linear(clip, s.frames)));
      const std::string salient_keys = std::to_string(s.frames.size());
      const std::string salient_share =
          percent(static_cast<long long>(s.frames.size()), clip.frame_count);
      table.add({loaded->name, "salient", share, salient_keys, salient_share, number(salient_error),
                 "-", number(table_seconds + dp_seconds, 2),
                 fmt::format("Catmull-Rom; chord error {:.3f}; table {:.2f} s, DP {:.2f} s",
                             s.error, table_seconds, dp_seconds)});
      table.add({loaded->name, "salient linear", share, salient_keys, salient_share,
                 number(linear_error), "-", "-", "the same keys, channels linear"});
      start = Clock::now();
      // Salient Poses' chord error is a fair first guess of the joint tolerance.
      const PoseFit fit =
          keyfit_pose_at_most(loaded->raw, clip, s.keys, std::max(s.error, 0.01), options.threads);
      const double seconds = seconds_since(start);
      if (!fit.ok) {
        table.add({loaded->name, "keyfit pose", share, "-", "-", "-", "-", number(seconds, 2),
                   "failed: " + fit.note});
        continue;
      }
      table.add({loaded->name, "keyfit pose", share, std::to_string(fit.keys),
                 percent(fit.keys, clip.frame_count), number(fit.error), number(fit.tolerance),
                 number(seconds, 2), fmt::format("{} fits in the bisection", fit.fits)});
      PoseTotal& total = totals[options.pose_shares[n]];
      ++total.files;
      total.worst_salient = std::max(total.worst_salient, salient_error);
      total.worst_linear = std::max(total.worst_linear, linear_error);
      total.worst_keyfit = std::max(total.worst_keyfit, fit.error);
      if (fit.error < std::min(salient_error, linear_error)) ++total.keyfit_better;
    }
  }
  table.print(options.markdown);
  std::printf("Summary: pose keys at equal key counts (keyfit's at most Salient Poses')\n\n");
  Table summary({"K", "files", "worst salient", "worst salient linear", "worst keyfit pose",
                 "files keyfit lower than both"});
  for (const auto& [share, total] : totals) {
    summary.add({fmt::format("{:g}%", share), std::to_string(total.files),
                 number(total.worst_salient), number(total.worst_linear),
                 number(total.worst_keyfit), std::to_string(total.keyfit_better)});
  }
  summary.print(options.markdown);
  return 0;
}

int run(int argc, char** argv) {
  Options options;
  CLI::App app{"keyfit's quality benchmark: keys kept and error per file, method and tolerance"};
  std::string folder;
  app.add_option("folder", folder, "Folder of BVH files (or of a bvh/ subfolder)");
  app.add_option("--mocap", options.mocap, "Folder of BVH files, or one with a bvh/ subfolder")
      ->capture_default_str();
  app.add_option("--files", options.files, "Only these files (names in the folder, or paths)")
      ->delimiter(',');
  app.add_option("--tolerances", options.tolerances,
                 "Tolerances: degrees on rotations, file units on translations")
      ->delimiter(',')
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--methods", options.methods, "Methods to run")
      ->delimiter(',')
      ->check(CLI::IsMember({"default", "paper", "rdp", "greedy", "uniform", "blender"}))
      ->capture_default_str();
  app.add_option("--blender-results", options.blender_results,
                 "Folder of JSON results of bench/run_blender.sh");
  app.add_option("--min-frames", options.min_frames, "Skip files with fewer frames")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--markdown", options.markdown, "Print Markdown tables");
  app.add_flag("--pose", options.pose,
               "Compare pose keys: Salient Poses against keyfit's pose mode at equal key counts");
  app.add_option("--pose-shares", options.pose_shares, "Key counts for --pose, in % of frames")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--max-span", options.max_span,
                 "Longest Salient Poses segment, in frames (0 = the whole clip)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--threads", options.threads, "Threads (0 = one per hardware thread)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!folder.empty()) options.mocap = folder;
  std::string problem;
  const std::vector<fs::path> files = list_files(options, problem);
  if (!problem.empty()) {
    std::fprintf(stderr, "keyfit_quality: %s\n", problem.c_str());
    return 1;
  }
  return options.pose ? run_pose(options, files) : run_reduction(options, files);
}

}  // namespace
}  // namespace keyfit

int main(int argc, char** argv) {
  return keyfit::run(argc, argv);
}
