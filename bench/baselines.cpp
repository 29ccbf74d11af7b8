#include "baselines.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <limits>
#include <thread>

#include "keyfit/kinematics.h"

namespace keyfit::baselines {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Runs body(i) for i in [0, count) on `threads` threads (0 = hardware threads), items handed out
// one at a time so that uneven items balance.
template <typename Body>
void parallel_for(int count, int threads, const Body& body) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, count);
  if (threads <= 1) {
    for (int i = 0; i < count; ++i) body(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (int i = next++; i < count; i = next++) body(i);
    });
  }
  for (std::thread& thread : pool) thread.join();
}

// Catmull-Rom slope at key k of the key frames `frames`.
double slope_at(std::span<const double> values, std::span<const int> frames, std::size_t k) {
  const std::size_t n = frames.size();
  if (n < 2) return 0.0;
  const std::size_t a = k == 0 ? 0 : k - 1;
  const std::size_t b = k + 1 == n ? n - 1 : k + 1;
  const auto fa = static_cast<std::size_t>(frames[a]);
  const auto fb = static_cast<std::size_t>(frames[b]);
  return (values[fb] - values[fa]) / static_cast<double>(frames[b] - frames[a]);
}

// The largest |curve - data| strictly inside the segment from key k to key k + 1 (the curve
// interpolates the data at the keys), with slopes s0, s1 at its ends. The segment's frame part
// is linear (equal time handles D), so u = (f - f0) / D exactly.
CurveError segment_error(std::span<const double> values, int f0, int f1, double s0, double s1,
                         double stop_above = kInfinity) {
  CurveError worst;
  worst.frame = f0;
  const double d = f1 - f0;
  const double v0 = values[static_cast<std::size_t>(f0)];
  const double v1 = values[static_cast<std::size_t>(f1)];
  for (int f = f0 + 1; f < f1; ++f) {
    const auto h = hermite_basis((f - f0) / d);
    const double v = h[0] * v0 + h[1] * v1 + h[2] * s0 * d + h[3] * s1 * d;
    const double e = std::abs(v - values[static_cast<std::size_t>(f)]);
    if (e > worst.max) {
      worst.max = e;
      worst.frame = f;
      if (e > stop_above) break;
    }
  }
  return worst;
}

// catmull_rom_error, stopping at the first frame worse than stop_above.
CurveError curve_error(std::span<const double> values, std::span<const int> frames,
                       double stop_above) {
  CurveError worst;
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) {
    const CurveError e =
        segment_error(values, frames[k], frames[k + 1], slope_at(values, frames, k),
                      slope_at(values, frames, k + 1), stop_above);
    if (e.max > worst.max) worst = e;
    if (worst.max > stop_above) break;
  }
  return worst;
}

std::vector<int> ends_only(std::size_t size) {
  if (size <= 1) return {0};
  return {0, static_cast<int>(size) - 1};
}

}  // namespace

std::vector<Key> catmull_rom_keys(std::span<const double> values, std::span<const int> frames) {
  const std::size_t n = frames.size();
  std::vector<Key> keys(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double slope = slope_at(values, frames, k);
    // The time handles of the segments before and after the key; at the ends the only one.
    double before = k > 0 ? frames[k] - frames[k - 1] : 0.0;
    double after = k + 1 < n ? frames[k + 1] - frames[k] : 0.0;
    if (k == 0) before = after;
    if (k + 1 == n) after = before;
    if (n == 1) before = after = 1.0;
    Key& key = keys[k];
    key.frame = frames[k];
    key.value = values[static_cast<std::size_t>(frames[k])];
    key.in = {before, slope * before};
    key.out = {after, slope * after};
  }
  return keys;
}

std::vector<Key> linear_keys(std::span<const double> values, std::span<const int> frames) {
  std::vector<Key> keys = catmull_rom_keys(values, frames);
  const auto chord = [&](std::size_t k) {  // value change over the segment from key k
    return values[static_cast<std::size_t>(frames[k + 1])] -
           values[static_cast<std::size_t>(frames[k])];
  };
  const std::size_t n = keys.size();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    keys[k].out.value = chord(k);  // out.frame is the segment's length: slope * length
    keys[k + 1].in.value = chord(k);
  }
  if (n >= 2) {
    keys[0].in.value = keys[0].out.value;
    keys[n - 1].out.value = keys[n - 1].in.value;
  }
  return keys;
}

CurveError catmull_rom_error(std::span<const double> values, std::span<const int> frames) {
  return curve_error(values, frames, kInfinity);
}

std::vector<int> rdp_frames(std::span<const double> values, double tolerance) {
  std::vector<int> frames = ends_only(values.size());
  if (frames.size() < 2) return frames;
  std::vector<std::pair<int, int>> spans{{frames[0], frames[1]}};
  while (!spans.empty()) {
    const auto [i, j] = spans.back();
    spans.pop_back();
    const double vi = values[static_cast<std::size_t>(i)];
    const double vj = values[static_cast<std::size_t>(j)];
    double worst = -1.0;
    int split = i;
    for (int f = i + 1; f < j; ++f) {
      const double chord = vi + (vj - vi) * (f - i) / static_cast<double>(j - i);
      const double e = std::abs(values[static_cast<std::size_t>(f)] - chord);
      if (e > worst) {
        worst = e;
        split = f;
      }
    }
    if (worst > tolerance) {
      frames.push_back(split);
      spans.emplace_back(i, split);
      spans.emplace_back(split, j);
    }
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

std::vector<int> insert_until_within(std::span<const double> values, std::vector<int> frames,
                                     double tolerance) {
  assert(!frames.empty() && frames.front() == 0);
  assert(static_cast<std::size_t>(frames.back()) + 1 == values.size());
  // The error of each segment, kept up to date: inserting key p changes the slopes of keys
  // p - 1, p and p + 1, hence the segments from key p - 2 to key p + 2.
  std::vector<CurveError> segments;
  const auto compute = [&](std::size_t k) {
    return segment_error(values, frames[k], frames[k + 1], slope_at(values, frames, k),
                         slope_at(values, frames, k + 1));
  };
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) segments.push_back(compute(k));
  for (;;) {
    std::size_t worst = 0;
    for (std::size_t k = 1; k < segments.size(); ++k) {
      if (segments[k].max > segments[worst].max) worst = k;
    }
    if (segments.empty() || !(segments[worst].max > tolerance)) break;
    const int frame = segments[worst].frame;
    const std::size_t p = worst + 1;  // index of the new key
    frames.insert(frames.begin() + static_cast<std::ptrdiff_t>(p), frame);
    segments.insert(segments.begin() + static_cast<std::ptrdiff_t>(worst), CurveError{});
    const std::size_t first = p >= 2 ? p - 2 : 0;
    const std::size_t last = std::min(p + 1, segments.size() - 1);
    for (std::size_t k = first; k <= last; ++k) segments[k] = compute(k);
  }
  return frames;
}

std::vector<Key> rdp_catmull_rom(std::span<const double> values, double tolerance) {
  if (values.empty()) return {};
  std::vector<int> frames = insert_until_within(values, rdp_frames(values, tolerance), tolerance);
  return catmull_rom_keys(values, frames);
}

std::vector<Key> greedy_catmull_rom(std::span<const double> values, double tolerance) {
  if (values.empty()) return {};
  std::vector<int> frames = insert_until_within(values, ends_only(values.size()), tolerance);
  return catmull_rom_keys(values, frames);
}

std::vector<Key> uniform_catmull_rom(std::span<const double> values, double tolerance,
                                     int* spacing) {
  if (values.empty()) return {};
  const int last = static_cast<int>(values.size()) - 1;
  std::vector<int> frames;
  int s = std::max(last, 1);
  for (; s >= 1; --s) {
    frames.clear();
    for (int f = 0; f < last; f += s) frames.push_back(f);
    frames.push_back(last);
    if (s == 1 || !(curve_error(values, frames, tolerance).max > tolerance)) break;
  }
  if (spacing) *spacing = s;
  return catmull_rom_keys(values, frames);
}

KeyedClip reduce_baseline(const Clip& clip, Method method, double rotation_tolerance,
                          double translation_tolerance, int threads) {
  KeyedClip keyed;
  keyed.skeleton = clip.skeleton;
  keyed.frame_time = clip.frame_time;
  keyed.frame_count = clip.frame_count;
  keyed.channels.resize(static_cast<std::size_t>(clip.channel_count()));
  parallel_for(clip.channel_count(), threads, [&](int c) {
    const double tolerance =
        clip.channel_kind(c) == ChannelKind::rotation ? rotation_tolerance : translation_tolerance;
    const std::span<const double> values = clip.channel(c);
    auto& keys = keyed.channels[static_cast<std::size_t>(c)].keys;
    switch (method) {
      case Method::rdp:
        keys = rdp_catmull_rom(values, tolerance);
        break;
      case Method::greedy:
        keys = greedy_catmull_rom(values, tolerance);
        break;
      case Method::uniform:
        keys = uniform_catmull_rom(values, tolerance);
        break;
    }
  });
  return keyed;
}

SalientTable::SalientTable(std::span<const double> positions_xyz, int frames, int joints,
                           int max_span, int threads)
    : frames_(frames), max_span_(max_span <= 0 ? std::max(frames - 1, 1) : max_span) {
  assert(positions_xyz.size() == static_cast<std::size_t>(frames) * joints * 3);
  error_.assign(static_cast<std::size_t>(frames) * static_cast<std::size_t>(max_span_), kInfinity);
  const std::size_t stride = static_cast<std::size_t>(joints) * 3;
  // Row i holds E(i, j) for j = i + 1 .. i + max_span. Work per row is even except near the end.
  parallel_for(frames, threads, [&](int i) {
    double* row = error_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(max_span_);
    const double* pi = positions_xyz.data() + static_cast<std::size_t>(i) * stride;
    for (int j = i + 1; j < frames && j - i <= max_span_; ++j) {
      const double* pj = positions_xyz.data() + static_cast<std::size_t>(j) * stride;
      double worst = 0.0;  // squared
      for (int f = i + 1; f < j; ++f) {
        const double t = (f - i) / static_cast<double>(j - i);
        const double* pf = positions_xyz.data() + static_cast<std::size_t>(f) * stride;
        for (std::size_t n = 0; n < stride; n += 3) {
          const double dx = pf[n] - (pi[n] + t * (pj[n] - pi[n]));
          const double dy = pf[n + 1] - (pi[n + 1] + t * (pj[n + 1] - pi[n + 1]));
          const double dz = pf[n + 2] - (pi[n + 2] + t * (pj[n + 2] - pi[n + 2]));
          worst = std::max(worst, dx * dx + dy * dy + dz * dz);
        }
      }
      row[j - i - 1] = std::sqrt(worst);
    }
  });
}

double SalientTable::at(int i, int j) const {
  assert(0 <= i && i < j && j < frames_);
  if (j - i > max_span_) return kInfinity;
  return error_[static_cast<std::size_t>(i) * static_cast<std::size_t>(max_span_) +
                static_cast<std::size_t>(j - i - 1)];
}

SalientTable salient_table(const Clip& clip, int max_span, int threads) {
  const int frames = clip.frame_count;
  std::vector<Eigen::Vector3d> world;
  joint_positions(clip, 0, world);
  const std::size_t joints = world.size();
  std::vector<double> positions(static_cast<std::size_t>(frames) * joints * 3);
  parallel_for(frames, threads, [&](int f) {
    std::vector<Eigen::Vector3d> at;
    joint_positions(clip, f, at);
    double* out = positions.data() + static_cast<std::size_t>(f) * joints * 3;
    for (std::size_t j = 0; j < joints; ++j) {
      out[3 * j] = at[j].x();
      out[3 * j + 1] = at[j].y();
      out[3 * j + 2] = at[j].z();
    }
  });
  return SalientTable(positions, frames, static_cast<int>(joints), max_span, threads);
}

std::vector<SalientSelection> salient_poses(const SalientTable& table,
                                            std::span<const int> key_counts) {
  const int n = table.frames();
  std::vector<SalientSelection> results;
  int largest = 0;
  for (int requested : key_counts) {
    SalientSelection selection;
    selection.keys = std::clamp(requested, std::min(2, n), std::max(n, 1));
    largest = std::max(largest, selection.keys);
    results.push_back(selection);
  }
  if (n <= 0) return results;
  if (n == 1) {
    for (SalientSelection& s : results) s.frames = {0};
    return results;
  }
  // best[k][j]: the smallest largest segment error of k + 1 keys from frame 0 to a key at j;
  // from[k][j] the key before j in that set. Rows k < largest.
  const std::size_t width = static_cast<std::size_t>(n);
  std::vector<double> previous(width, kInfinity);
  std::vector<double> current(width, kInfinity);
  std::vector<int> from(static_cast<std::size_t>(largest) * width, -1);
  std::vector<double> at_last(static_cast<std::size_t>(largest), kInfinity);
  previous[0] = 0.0;  // k = 0: the single key at frame 0
  at_last[0] = n == 1 ? 0.0 : kInfinity;
  for (int k = 1; k < largest; ++k) {
    std::fill(current.begin(), current.end(), kInfinity);
    int* row = from.data() + static_cast<std::size_t>(k) * width;
    for (int j = k; j < n; ++j) {
      double best = kInfinity;
      int best_i = -1;
      for (int i = std::max(k - 1, j - table.max_span()); i < j; ++i) {
        const double before = previous[static_cast<std::size_t>(i)];
        if (before >= best) continue;
        const double cost = std::max(before, table.at(i, j));
        if (cost < best) {
          best = cost;
          best_i = i;
        }
      }
      current[static_cast<std::size_t>(j)] = best;
      row[j] = best_i;
    }
    at_last[static_cast<std::size_t>(k)] = current[width - 1];
    std::swap(previous, current);
  }
  for (SalientSelection& s : results) {
    const int k = s.keys - 1;
    s.error = at_last[static_cast<std::size_t>(k)];
    if (!std::isfinite(s.error)) continue;
    s.frames.assign(static_cast<std::size_t>(s.keys), 0);
    int j = n - 1;
    for (int level = k; level >= 0; --level) {
      s.frames[static_cast<std::size_t>(level)] = j;
      if (level > 0)
        j = from[static_cast<std::size_t>(level) * width + static_cast<std::size_t>(j)];
    }
    assert(s.frames.front() == 0);
  }
  return results;
}

KeyedClip pose_keys_catmull_rom(const Clip& clip, std::span<const int> frames) {
  KeyedClip keyed;
  keyed.skeleton = clip.skeleton;
  keyed.frame_time = clip.frame_time;
  keyed.frame_count = clip.frame_count;
  keyed.channels.resize(static_cast<std::size_t>(clip.channel_count()));
  for (int c = 0; c < clip.channel_count(); ++c) {
    keyed.channels[static_cast<std::size_t>(c)].keys = catmull_rom_keys(clip.channel(c), frames);
  }
  return keyed;
}

KeyedClip pose_keys_linear(const Clip& clip, std::span<const int> frames) {
  KeyedClip keyed = pose_keys_catmull_rom(clip, frames);
  for (int c = 0; c < clip.channel_count(); ++c) {
    keyed.channels[static_cast<std::size_t>(c)].keys = linear_keys(clip.channel(c), frames);
  }
  return keyed;
}

double max_joint_error(const Clip& data, const Clip& fitted) {
  assert(data.frame_count == fitted.frame_count);
  assert(data.channel_count() == fitted.channel_count());
  std::vector<double> errors(static_cast<std::size_t>(data.frame_count), 0.0);
  parallel_for(data.frame_count, 0, [&](int f) {
    std::vector<Eigen::Vector3d> a;
    std::vector<Eigen::Vector3d> b;
    joint_positions(data, f, a);
    joint_positions(fitted, f, b);
    double worst = 0.0;
    for (std::size_t j = 0; j < a.size() && j < b.size(); ++j) {
      worst = std::max(worst, (a[j] - b[j]).norm());
    }
    errors[static_cast<std::size_t>(f)] = worst;
  });
  return errors.empty() ? 0.0 : *std::max_element(errors.begin(), errors.end());
}

}  // namespace keyfit::baselines
