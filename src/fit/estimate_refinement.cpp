#include "fit/estimate_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fit/key_edits.h"
#include "keyfit/fit/signal.h"
#include "keyfit/fit/smoothing.h"

namespace keyfit::fit {

void refine_to_estimate(std::span<const ChannelTarget> channels, GroupFit& fit,
                        const SelectionOptions& options) {
  const KeyLayout& layout = fit.layout;
  const int frames = layout.frames.back() + 1;
  std::vector<std::vector<double>> estimates(channels.size());
  std::vector<ChannelTarget> targets(channels.begin(), channels.end());
  const bool shared = channels.size() > 1;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const ChannelTarget& channel = channels[c];
    if (!channel.noisy || !(channel.jitter > 0)) continue;
    SmoothingBreaks breaks;
    breaks.jumps = find_jumps(channel.data, 4.0, channel.jitter, 2 * channel.tolerance);
    for (int k = 0; k < layout.key_count(); ++k) {
      if (fit.values[c].is_corner(k)) breaks.corners.push_back(layout.frames[k]);
    }
    Smoothed smoothed = smooth_by_cp(channel.data, channel.jitter, breaks);
    const double band =
        std::min(std::max(options.estimate_band * channel.jitter * std::sqrt(smoothed.dof / frames),
                          channel.band_floor),
                 0.5 * channel.tolerance);
    // 1e-9 below the tolerance: the band and the clamp then add up to it despite rounding.
    const double reach = shared ? 0.9 * channel.tolerance : (channel.tolerance - band) * (1 - 1e-9);
    std::vector<double>& estimate = estimates[c];
    estimate = std::move(smoothed.values);
    for (int k = 0; k + 1 < layout.key_count(); ++k) {  // a hold is flat at its keys' value
      if (!fit.still[k]) continue;
      std::fill(estimate.begin() + layout.frames[k], estimate.begin() + layout.frames[k + 1] + 1,
                fit.values[c].value[k]);
    }
    for (int f = 0; f < frames; ++f) {
      estimate[f] = std::clamp(estimate[f], channel.data[f] - reach, channel.data[f] + reach);
    }
    targets[c].data = estimate;
    if (shared) {
      targets[c].bound_data = channel.data;
    } else {
      targets[c].tolerance = band;
    }
  }
  std::vector<int> mandatory = std::move(fit.mandatory);
  refit(targets, fit, 0, layout.key_count() - 1, false);
  insert_until_within(targets, fit);
  for (int pass = 0; pass < 2 && !shared; ++pass) {  // 4 end the same on cmu_131
    if (!removal_pass(targets, fit, mandatory, options, 0.0)) break;
  }
  GroupFit global = fit;
  refit(targets, global, 0, layout.key_count() - 1, false);
  if (worst_ratio(targets, global, 0, layout.key_count() - 1) <= 1.0) fit = std::move(global);
  limit_overshoot(targets, fit, channels);  // the data decide where the curve may pass a hold
  fit.mandatory = std::move(mandatory);
}

}  // namespace keyfit::fit
