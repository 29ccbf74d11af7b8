// The mandatory keys stage of a group's fit: the frames the data ask to be keys whatever the
// tolerance allows (the ends, both sides of every jump, the ends of holds, corners).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "fit/channel_target.h"

namespace keyfit::fit {

struct MandatoryKeys {
  std::vector<int> frames;                // sorted, unique
  std::vector<std::vector<int>> jumps;    // per channel: j, the data jump between j and j + 1
  std::vector<std::vector<int>> corners;  // per channel: frames with separate in and out slopes
};

// Takes the group's channels, the clip's length and the holds (`spans`, [first, last] each);
// gives the frames that must be keys. Corners inside holds are left out (hold keys are flat).
MandatoryKeys mandatory_keys(std::span<const ChannelTarget> channels, int frame_count,
                             const std::vector<std::array<int, 2>>& spans,
                             const SelectionOptions& options);

}  // namespace keyfit::fit
