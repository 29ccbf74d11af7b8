#include "fit/estimate_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fit/key_edits.h"
#include "keyfit/fit/smoothing.h"

namespace keyfit::fit {

namespace {

// Channel c's target in the refinement: its estimate (smooth_by_cp, broken at its jumps and
// corners, flat on holds, clamped to `reach` of the data) into `estimate`, followed within the
// band (keys per channel) or with the bound on the data (shared key times).
ChannelTarget estimate_target(const ChannelTarget& channel, const KeyTrack& fit, std::size_t c,
                              const SelectionOptions& options, bool shared,
                              std::vector<double>& estimate) {
  const KeyLayout& layout = fit.layout();
  const int frames = layout.frames.back() + 1;
  SmoothingBreaks breaks;
  breaks.jumps = fit.jumps(c);
  for (int k = 0; k < layout.key_count(); ++k) {
    if (fit.values(c).is_corner(k)) breaks.corners.push_back(layout.frames[k]);
  }
  Smoothed smoothed = smooth_by_cp(channel.data, channel.jitter, breaks);
  const double band =
      std::min(std::max(options.estimate_band * channel.jitter * std::sqrt(smoothed.dof / frames),
                        channel.band_floor),
               kTuning.max_band_share * channel.tolerance);
  // 1e-9 below the tolerance: the band and the clamp then add up to it despite rounding.
  const double reach = shared ? kTuning.shared_estimate_clamp * channel.tolerance
                              : (channel.tolerance - band) * (1 - 1e-9);
  estimate = std::move(smoothed.values);
  for (int k = 0; k + 1 < layout.key_count(); ++k) {  // a hold is flat at its keys' value
    if (!fit.still(k)) continue;
    std::fill(estimate.begin() + layout.frames[k], estimate.begin() + layout.frames[k + 1] + 1,
              fit.values(c).value[k]);
  }
  // Tighter bounds over some frames (ChannelTarget::scale) tighten the band and the clamp alike.
  for (int f = 0; f < frames; ++f) {
    const double share = channel.scale.empty() ? 1.0 : channel.scale[f];
    estimate[f] =
        std::clamp(estimate[f], channel.data[f] - share * reach, channel.data[f] + share * reach);
  }
  ChannelTarget target = channel;
  target.data = estimate;
  if (shared) {
    target.bound_data = channel.data;
  } else {
    target.tolerance = band;
  }
  return target;
}

}  // namespace

void refine_to_estimate(std::span<const ChannelTarget> channels, KeyTrack& fit,
                        const SelectionOptions& options) {
  std::vector<std::vector<double>> estimates(channels.size());
  std::vector<ChannelTarget> targets(channels.begin(), channels.end());
  const bool shared = channels.size() > 1;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const ChannelTarget& channel = channels[c];
    if (!channel.noisy || !(channel.jitter > 0)) continue;
    targets[c] = estimate_target(channel, fit, c, options, shared, estimates[c]);
  }
  // The data decide where the curve may pass a hold.
  insert_and_remove(targets, fit, options, shared ? 0 : kTuning.refinement_removal_passes, 0.0,
                    channels);
}

}  // namespace keyfit::fit
