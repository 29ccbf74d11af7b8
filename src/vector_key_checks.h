// The checks every vector-valued key track shares (glTF tracks, marker spans): frames inside
// the clip and strictly increasing, every number finite.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "keyfit/result.h"
#include "keyfit/vector_key.h"

namespace keyfit {

template <int N>
Status check_vector_keys(const std::vector<VectorKey<N>>& keys, int frame_count,
                         const std::string& what) {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const VectorKey<N>& key = keys[k];
    if (!std::isfinite(key.frame) || key.frame < 0 || key.frame > frame_count - 1) {
      return Error{
          fmt::format("{} key {}: frame {} outside 0 to {}", what, k, key.frame, frame_count - 1)};
    }
    if (k > 0 && !(key.frame > keys[k - 1].frame)) {
      return Error{fmt::format("{} key {}: frames must increase", what, k)};
    }
    for (int i = 0; i < N; ++i) {
      if (!std::isfinite(key.value[i]) || !std::isfinite(key.in_slope[i]) ||
          !std::isfinite(key.out_slope[i])) {
        return Error{fmt::format("{} key {}: a number is not finite", what, k)};
      }
    }
  }
  return {};
}

}  // namespace keyfit
