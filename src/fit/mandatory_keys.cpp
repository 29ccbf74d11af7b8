#include "fit/mandatory_keys.h"

#include <algorithm>

#include "keyfit/fit/signal.h"

namespace keyfit::fit {

MandatoryKeys mandatory_keys(std::span<const ChannelTarget> channels, int frame_count,
                             const std::vector<std::array<int, 2>>& spans,
                             const SelectionOptions& options) {
  MandatoryKeys keys;
  std::vector<int>& mandatory = keys.frames;
  mandatory = {0, frame_count - 1};
  keys.jumps.resize(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const ChannelTarget& channel = channels[c];
    keys.jumps[c] = find_jumps(channel.data, kTuning.jump_ratio, channel.jitter,
                               kTuning.jump_tolerances * channel.tolerance);
    for (int jump : keys.jumps[c]) {
      mandatory.push_back(jump);
      mandatory.push_back(jump + 1);
    }
  }
  for (const auto& span : spans) {
    mandatory.push_back(span[0]);
    mandatory.push_back(span[1]);
  }
  // Corners of each channel (outside holds, whose keys are flat anyway): a key there, with
  // separate in and out slopes for that channel only.
  keys.corners.resize(channels.size());
  if (options.corner_window > 0) {
    for (std::size_t c = 0; c < channels.size(); ++c) {
      for (int frame : find_corners(channels[c].data, channels[c].jitter, channels[c].tolerance,
                                    options.corner_window)) {
        const bool in_hold = std::any_of(spans.begin(), spans.end(), [&](const auto& span) {
          return span[0] <= frame && frame <= span[1];
        });
        if (in_hold) continue;
        keys.corners[c].push_back(frame);
        mandatory.push_back(frame);
      }
    }
  }
  std::sort(mandatory.begin(), mandatory.end());
  mandatory.erase(std::unique(mandatory.begin(), mandatory.end()), mandatory.end());
  return keys;
}

}  // namespace keyfit::fit
