// The method of Önder, Erdem, Erdem, Güdükbay and Özgüç, "Combined filtering and key-frame
// reduction of motion capture data with application to 3DTV" (WSCG 2006), implemented as
// the paper gives it:
//
//  1. initial keys where the data's first and second derivatives are zero (initial_keys.h),
//     positions and tangents from the data;
//  2. a search space of three values (current, + step, - step) for each of the 8 scalar
//     components (p_i, p_i+1, r_i, r_i+1) of a segment: 3^8 = 6561 candidates;
//  3. segment error: squared error between data and curve at the data's frames, the curve
//     evaluated through its Bezier form by recursive subdivision (curve.h);
//  4. dynamic programming over the segments: for each state (p_i+1, r_i+1) the best
//     (p_i, r_i) and its accumulated error; at the last key the minimum, traced back;
//  5. the result becomes the new estimate, and the search repeats with a finer step until
//     the step is below the accuracy.
//
// Choices keyfit makes where the paper is silent, each documented in the README:
//  - The first and last keys keep their frames (0 and frame_count - 1) so the curve spans
//    the clip; their other components are searched.
//  - A key's single tangent serves both segments that meet at it (in == out), as in the paper.
//  - Candidates whose frame part is not monotonic (is_monotonic_segment) are not allowed.
//  - Steps are halved after an iteration that lowered the total error by less than
//    `refine_below` of it (or not at all); the total error never increases.
//  - For a fixed choice of the four frame components the curve's value is linear in the four
//    value components, so the squared error of all 81 value choices follows from one pass
//    over the frames (a 4x4 quadratic form); `fast = false` evaluates every candidate
//    directly and gives the same optimum.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/curve.h"
#include "keyfit/fit/initial_keys.h"
#include "keyfit/keyed_clip.h"

namespace keyfit {

struct PaperOptions {
  InitialKeyOptions initial;  // how the initial keys are found
  // Initial step of the key frames, in frames. 0 = automatic: a quarter of the median initial
  // key spacing, at most 1 frame. Default 0.
  double frame_step = 0.0;
  // Initial step of the key values, in the channel's unit. 0 = automatic, per channel: twice
  // the estimated jitter, at least 1e-4 of the channel's range. Default 0.
  double value_step = 0.0;
  // Initial step of the frame part of the tangents, in frames per unit of segment parameter.
  // 0 = automatic: a quarter of the median initial key spacing. Default 0.
  double tangent_frame_step = 0.0;
  // Initial step of the value part of the tangents, in the channel's unit per unit of segment
  // parameter. 0 = automatic: 3 times the value step (one value step of a Bezier handle).
  // Default 0.
  double tangent_value_step = 0.0;
  // Stop once the frame step is below this, in frames. Default 0.05.
  double accuracy = 0.05;
  // Stop after this many iterations at the latest. Default 40.
  int max_iterations = 40;
  // Halve the steps after an iteration that lowered the total error by less than this
  // fraction. Default 0.05.
  double refine_below = 0.05;
  // The subdivision stops when a piece's frame part is linear to within this, in frames.
  // Newton steps then polish each frame's parameter, so this sets speed more than accuracy.
  // Default 0.05.
  double subdivision_tolerance = 0.05;
  // Use the quadratic-form evaluation of the 81 value choices (same optimum). Default true.
  bool fast = true;
  // Channels fitted at once; 0 = one per hardware thread. The result does not depend on it.
  int threads = 0;
  // Called by reduce_paper after each channel with the share of channels fitted (0 to 1), from
  // the fitting threads, possibly at once: it must be thread safe. Empty (default): not called.
  std::function<void(double done)> progress;
};

// Steps of the four component kinds.
struct PaperSteps {
  double frame = 1.0;
  double value = 1.0;
  double tangent_frame = 1.0;
  double tangent_value = 1.0;
};

// The search space of one key: choice c in [0, 81) moves (frame, tangent frame, value,
// tangent value) by (-1, 0, +1) steps as c = ((df * 3 + dtf) * 3 + dv) * 3 + dtv, digits
// 0, 1, 2 meaning -1, 0, +1. Choice 40 keeps the key as it is.
inline constexpr int kPaperChoices = 81;
inline constexpr int kPaperKeepChoice = 40;
// The candidate key for a choice; nullopt-like: returns false when the key's frame is fixed
// and the choice would move it.
bool paper_candidate(const Key& key, int choice, const PaperSteps& steps, bool frame_fixed,
                     Key& candidate);

// Squared error of segment `segment` (between keys[segment] and keys[segment + 1]) for every
// pair of choices: out[a * 81 + b] for choice a of the first key and b of the second;
// infinity where a candidate is not allowed. The segment covers the frames f with
// frame_a <= f < frame_b, the last segment also frame_b.
void paper_segment_costs(std::span<const double> values, std::span<const Key> keys, int segment,
                         const PaperSteps& steps, double subdivision_tolerance, bool fast,
                         std::span<double> out);

// Total squared error of the keys against the values, evaluated by subdivision.
double paper_total_error(std::span<const double> values, std::span<const Key> keys,
                         double subdivision_tolerance);

// One search (steps 2 to 5): the keys of minimum total error within one step of `keys`.
struct PaperSearch {
  std::vector<Key> keys;
  double total_error = 0.0;
};
// Segment cost tables of the last search, reused for segments whose keys and steps did not
// change: later iterations at one step size mostly move a few keys.
struct PaperCostCache {
  struct Entry {
    Key a, b;
    PaperSteps steps;
    std::vector<double> costs;
  };
  std::vector<Entry> segments;
};
PaperSearch paper_search(std::span<const double> values, std::span<const Key> keys,
                         const PaperSteps& steps, const PaperOptions& options,
                         PaperCostCache* cache = nullptr);

// The initial estimate (step 1) for one channel, and the steps derived from it.
struct PaperStart {
  std::vector<Key> keys;
  PaperSteps steps;
  InitialKeys initial;
};
PaperStart paper_start(std::span<const double> values, const PaperOptions& options);

struct PaperChannelFit {
  std::vector<Key> keys;
  int initial_keys = 0;
  int iterations = 0;
  std::vector<double> total_error;  // [0] the initial estimate, then after each iteration
  double jitter = 0.0;              // estimated noise deviation
  double smoothing_frames = 0.0;    // scale of the derivative estimates
};

PaperChannelFit fit_channel_paper(std::span<const double> values, const PaperOptions& options);

// Fits every channel of an (unwrapped) clip, channels in parallel.
struct PaperClipFit {
  KeyedClip keyed;
  std::vector<PaperChannelFit> channels;  // per channel, keys moved into `keyed`
};
PaperClipFit reduce_paper(const Clip& clip, const PaperOptions& options);

}  // namespace keyfit
