// Baseline key-reduction methods that keyfit's default method is measured against, in the
// quality benchmark (bench/quality.cpp) and in design.md's 'Figures to beat'. They are simple
// on purpose: each is the textbook form of a method animators and tools use, so that a
// comparison shows what the default method gains over them and not over a weakened version.
//
// Every per-channel baseline puts keys on data samples (key values are the data's values) and
// gives them Catmull-Rom tangents with uniform time handles (catmull_rom_keys). Every baseline
// returns a KeyedClip, so all methods are measured by the same code (keyfit/metrics.h
// keyed_error, and max_joint_error below for world space).
//
// Inputs are unwrapped clips (keyfit::unwrap_rotations): rotation channels are then plain
// numbers in degrees, and the distance between curve and data is a plain absolute difference
// (it is never below the modulo-360 difference keyed_error reports).
#pragma once

#include <span>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/curve.h"
#include "keyfit/keyed_clip.h"

namespace keyfit::baselines {

// ---------------------------------------------------------------------------------------------
// Per-channel curves through data samples with Catmull-Rom tangents.

// Keys at `frames` (strictly increasing indices into `values`) with the data's values and
// Catmull-Rom tangents. The slope at key k is (v[k+1] - v[k-1]) / (f[k+1] - f[k-1]), one-sided
// at the first and last key, 0 for a single key. With D_k = f[k+1] - f[k], the tangents are
// out_k = (D_k, slope_k * D_k) and in_k = (D_(k-1), slope_k * D_(k-1)) (curve.h: tangents are
// per unit of segment parameter), so every segment's frame part is linear in the parameter and
// the curve is the ordinary cubic Hermite spline in time. The first key's `in` and the last
// key's `out` copy the time handle of their only segment.
std::vector<Key> catmull_rom_keys(std::span<const double> values, std::span<const int> frames);

// Keys at `frames` with the data's values and linear interpolation between them: each key's
// in and out tangents follow the chords of its two segments (one-sided at the ends).
std::vector<Key> linear_keys(std::span<const double> values, std::span<const int> frames);

// The largest |curve - data| over all frames of `values`, for the Catmull-Rom curve through the
// samples at `frames` (which must include 0 and values.size() - 1), and a frame where it occurs.
struct CurveError {
  double max = 0.0;
  int frame = 0;
};
CurveError catmull_rom_error(std::span<const double> values, std::span<const int> frames);

// Classic Ramer-Douglas-Peucker on the points (f, values[f]), with the vertical distance: a
// span [i, j] is split at the frame of largest |v_f - lerp(v_i, v_j, (f - i) / (j - i))| while
// that exceeds `tolerance`. Returns sorted frames, always including 0 and the last frame.
std::vector<int> rdp_frames(std::span<const double> values, double tolerance);

// Adds keys at the frame of largest error of the current Catmull-Rom curve (catmull_rom_error)
// until every frame is within `tolerance`. `frames` must include 0 and the last frame; the
// result is sorted. Terminates: in the worst case every frame becomes a key (error 0).
std::vector<int> insert_until_within(std::span<const double> values, std::vector<int> frames,
                                     double tolerance);

// RDP key frames, then Catmull-Rom tangents, then insertion at the worst frame until the
// Hermite curve is within `tolerance` everywhere, so that every method is compared at equal
// maximum error. A straight line gives 2 keys.
std::vector<Key> rdp_catmull_rom(std::span<const double> values, double tolerance);

// Greedy insertion at the worst frame, Catmull-Rom tangents: starts from the first and the last
// frame and inserts (insert_until_within). The row of design.md's 'Figures to beat'.
std::vector<Key> greedy_catmull_rom(std::span<const double> values, double tolerance);

// Uniform key spacing: keys at 0, s, 2s, ... and the last frame, for the largest spacing s whose
// Catmull-Rom curve is within `tolerance` at every frame (s = 1, every frame a key, always is).
// Every s from the longest down is tried, since the error is not monotonic in s. When
// `spacing` is not null it receives s.
std::vector<Key> uniform_catmull_rom(std::span<const double> values, double tolerance,
                                     int* spacing = nullptr);

// ---------------------------------------------------------------------------------------------
// Whole clips, channel by channel.

enum class Method {
  rdp,      // rdp_catmull_rom
  greedy,   // greedy_catmull_rom
  uniform,  // uniform_catmull_rom
};

// Fits every channel of an unwrapped clip with `method`: rotation channels to
// rotation_tolerance (degrees), translation channels to translation_tolerance (length units).
// Channels are fitted on `threads` threads (0 = one per hardware thread); the result does not
// depend on it.
KeyedClip reduce_baseline(const Clip& clip, Method method, double rotation_tolerance,
                          double translation_tolerance, int threads = 0);

// ---------------------------------------------------------------------------------------------
// Salient Poses: Roberts, Mallett, Christie et al., "Optimal and interactive keyframe selection
// for motion capture", Computational Visual Media 2019. Pose keys: all channels share the frames.

// E(i, j) for 0 <= i < j < frames, j - i <= max_span: the largest distance, over the frames
// i < f < j and over every joint and end site, from the joint's world position at f to the
// chord between its positions at i and j, max_j |p_f - lerp(p_i, p_j, (f - i) / (j - i))|.
// E(i, i + 1) = 0. Building it costs O(frames * max_span^2 * joints), so long clips need the
// cap on the span: segments longer than max_span frames are not allowed (a key set with such
// a segment is never chosen). max_span = 0 means no cap (the whole clip).
class SalientTable {
 public:
  SalientTable() = default;
  // Positions: frames x joints, frame-major (positions[f * joints + j]).
  SalientTable(std::span<const double> positions_xyz, int frames, int joints, int max_span,
               int threads = 0);

  int frames() const { return frames_; }
  int max_span() const { return max_span_; }
  // Infinity when j - i > max_span.
  double at(int i, int j) const;

 private:
  int frames_ = 0;
  int max_span_ = 0;
  std::vector<double> error_;  // error_[i * max_span_ + (j - i - 1)]
};

// The table from forward kinematics of an (unwrapped) clip (keyfit/kinematics.h).
SalientTable salient_table(const Clip& clip, int max_span = 300, int threads = 0);

struct SalientSelection {
  int keys = 0;             // K, as requested (clamped to [min(2, frames), frames])
  std::vector<int> frames;  // K sorted key frames, first 0 and last frames - 1; empty if none
  double error = 0.0;       // max over the segments of E(i, j); infinity if K is infeasible
};

// Dynamic programming for the key set of exactly K keys, the first and the last frame included,
// that minimises the largest segment error E (minimax): best[k][j] = min over i of
// max(best[k-1][i], E(i, j)). One pass serves every requested K (O(max K * frames * max_span));
// results are in the order of key_counts. K is infeasible when (K - 1) * max_span is shorter
// than the clip.
std::vector<SalientSelection> salient_poses(const SalientTable& table,
                                            std::span<const int> key_counts);

// The evaluation used in the comparison: keys at `frames` on every channel, values from the
// data and Catmull-Rom tangents per channel (catmull_rom_keys). `frames` must include 0 and the
// last frame.
KeyedClip pose_keys_catmull_rom(const Clip& clip, std::span<const int> frames);
// The same keys with linear interpolation of every channel (linear_keys): the curves Salient
// Poses' own error assumes, were channels positions rather than angles.
KeyedClip pose_keys_linear(const Clip& clip, std::span<const int> frames);

// World-space error: the largest distance, over all frames, joints and end sites, between the
// joint positions by forward kinematics of `data` and of `fitted` (same skeleton and frame
// count), in length units.
double max_joint_error(const Clip& data, const Clip& fitted);

}  // namespace keyfit::baselines
