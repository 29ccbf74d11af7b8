// Exact least squares for a channel's curve once its key frames and time handles are fixed.
//
// With key frames F_k, a slope s_k per key (value per frame; a key with a corner has separate
// in and out slopes) and time handles (a_k, b_k) of segment k, the curve is linear in the
// values and slopes: at a frame f of segment k with parameter u,
//   y(f) = h00(u) v_k + h10(u) a_k s_k + h01(u) v_k+1 + h11(u) b_k s_k+1,
// where u solves frame(u) = f (u = (f - F_k) / (F_k+1 - F_k) for handles at a third). The
// normal equations are banded, so a channel of any length solves in linear time.
#pragma once

#include <span>
#include <vector>

#include "keyfit/curve.h"

namespace keyfit::fit {

// The fixed part of the problem: where keys are and how long the time handles are.
struct KeyLayout {
  std::vector<int> frames;         // strictly increasing key frames
  std::vector<double> out_handle;  // per segment: frame part of the tangent leaving key k
  std::vector<double> in_handle;   // per segment: frame part of the tangent entering key k+1
  // Per segment, the parameter u of each of its frames when its handles are not at a third
  // (empty otherwise: then u is linear in the frame). Kept by refresh_parameters.
  std::vector<std::vector<double>> parameters;

  int key_count() const { return static_cast<int>(frames.size()); }
  // Handles at a third of each interval (tangent frame part = interval): glTF's model.
  void set_uniform_handles();
  // Recomputes the cached parameters of segment k after its handles changed.
  void refresh_parameters(int k);
};

// The values and slopes of the keys.
struct KeyValues {
  std::vector<double> value;
  std::vector<double> slope_in;   // value per frame, arriving
  std::vector<double> slope_out;  // value per frame, leaving (== slope_in unless a corner)
  // Per key: separate in and out slopes, where the channel's data have a corner. Empty: none.
  std::vector<unsigned char> corner;

  bool is_corner(int k) const { return !corner.empty() && corner[k]; }
};

// Keys whose value and slopes must not change (holds, and the borders of a local refit).
struct FixedKeys {
  std::vector<unsigned char> fixed;  // per key
};

// The parameter u of frame f in segment k (frames[k] <= f <= frames[k+1]).
double segment_parameter(const KeyLayout& layout, int k, int f);

// Least-squares values and slopes over the frames frames[first_key] .. frames[last_key].
// Keys marked fixed keep `values`; the others are overwritten. `slope_prior` (per frame of the
// data, value per frame) regularises slopes that the data leave undetermined, with a weight
// too small to matter elsewhere.
void solve_values(std::span<const double> data, const KeyLayout& layout,
                  std::span<const double> slope_prior, const FixedKeys& fixed, int first_key,
                  int last_key, KeyValues& values);

// The curve at frames frames[first_key] .. frames[last_key], into out[f - frames[first_key]].
void evaluate_layout(const KeyLayout& layout, const KeyValues& values, int first_key, int last_key,
                     std::span<double> out);

// The keys in keyfit's curve model (curve.h).
std::vector<Key> to_keys(const KeyLayout& layout, const KeyValues& values);

}  // namespace keyfit::fit
