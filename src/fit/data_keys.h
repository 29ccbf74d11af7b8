// The last resort of the vector fits (marker trajectories, glTF rotations), whose bound is on a
// norm the least-squares fit of the components does not see: keys on the data where the curve
// is still over the bound, until it is nowhere. It ends: with a key at every frame the curve is
// the data.
#pragma once

#include <algorithm>
#include <vector>

#include "keyfit/vector_key.h"

namespace keyfit::fit {

// Puts `key` into `keys` (sorted by frame), replacing a key at the same frame.
template <int N>
void put_key(std::vector<VectorKey<N>>& keys, const VectorKey<N>& key) {
  const auto at =
      std::lower_bound(keys.begin(), keys.end(), key.frame,
                       [](const VectorKey<N>& k, double frame) { return k.frame < frame; });
  if (at != keys.end() && at->frame == key.frame) {
    *at = key;
  } else {
    keys.insert(at, key);
  }
}

// Keys on the data at the frames `frames_over(keys)` lists, until it lists none. `data(i, f)`
// is component i at frame f, defined on [first, last]; a key's slopes are the data's one-sided
// differences (0 at the ends).
template <int N, class FramesOver, class Data>
void key_frames_over(std::vector<VectorKey<N>>& keys, int first, int last,
                     const FramesOver& frames_over, const Data& data) {
  for (std::vector<int> over = frames_over(keys); !over.empty(); over = frames_over(keys)) {
    for (int f : over) {
      VectorKey<N> key;
      key.frame = f;
      for (int i = 0; i < N; ++i) {
        key.value[i] = data(i, f);
        key.in_slope[i] = f > first ? data(i, f) - data(i, f - 1) : 0.0;
        key.out_slope[i] = f < last ? data(i, f + 1) - data(i, f) : 0.0;
      }
      put_key(keys, key);
    }
  }
}

}  // namespace keyfit::fit
