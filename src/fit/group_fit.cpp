#include "fit/group_fit.h"

#include <algorithm>

#include "fit/estimate_refinement.h"
#include "fit/key_edits.h"
#include "fit/key_selection.h"
#include "fit/mandatory_keys.h"
#include "fit/still_spans.h"

namespace keyfit::fit {
namespace {

using Spans = std::vector<std::array<int, 2>>;

// Noise-driven keys: with a key penalty and channels whose tolerance comes from their noise.
bool noise_driven(std::span<const ChannelTarget> channels, const SelectionOptions& options) {
  return options.key_penalty > 0 && noisy_channels(channels) > 0;
}

// Mandatory keys, initial layout, insertion and removal, with `spans` as holds.
KeyTrack fit_with_holds(std::span<const ChannelTarget> channels, int frame_count,
                        const SelectionOptions& options, const Spans& spans) {
  if (frame_count == 1) {
    KeyTrack fit({0}, channels.size());
    fit.refit(channels, 0, 0, false);
    return fit;
  }
  const bool statistical = noise_driven(channels, options);
  KeyTrack fit = initial_layout(channels, mandatory_keys(channels, frame_count, spans, options),
                                spans, options, statistical);
  const double penalty = statistical ? options.key_penalty * noisy_channels(channels) : 0.0;
  // Fewer passes when the estimate refinement, which removes keys itself, follows.
  const int passes = statistical && options.estimate_band > 0
                         ? kTuning.removal_passes_before_refinement
                         : kTuning.removal_passes;
  insert_and_remove(channels, fit, options, passes, penalty);
  return fit;
}

// The group's still spans, limited to `still_regions` when given: only the parts where the
// wider set of channels is still too.
Spans candidate_holds(std::span<const ChannelTarget> channels, int frame_count,
                      const SelectionOptions& options, const Spans* still_regions) {
  Spans spans = still_spans(channels, frame_count, options.min_hold_frames, options.mean_window);
  std::erase_if(spans, [&](const auto& span) { return !hold_fits(channels, span); });
  if (!still_regions) return spans;
  Spans within;
  for (const auto& span : spans) {
    for (const auto& region : *still_regions) {
      const int first = std::max(span[0], region[0]);
      const int last = std::min(span[1], region[1]);
      if (last - first + 1 >= options.min_hold_frames) within.push_back({first, last});
    }
  }
  return within;
}

// With noise-driven keys a hold is model selection too: it is kept when the curve fitted
// without holds (`free`) explains its span better than the hold's mean by no more than the
// penalty of the keys that curve spends inside it, plus one for the freedom of its segment's
// shape (in noise variances, per noisy channel). Slow motion hiding in the noise then stays
// motion where the free curve needs it. Measured with known noise: a still span under 0.5 deg
// noise stays exactly flat over 93% of its frames (at 4 plus 2 per key: 56%, with cmu_131's
// slow motion flattened less).
Spans holds_worth_keeping(std::span<const ChannelTarget> channels, const Spans& spans,
                          const KeyTrack& free, const SelectionOptions& options) {
  const KeyLayout& layout = free.layout();
  std::vector<double> curve(layout.frames.back() + 1);
  std::vector<double> scaled_gain(spans.size(), 0.0);  // hold's residual minus the free curve's
  for (std::size_t c = 0; c < channels.size(); ++c) {
    evaluate_layout(layout, free.values(c), 0, layout.key_count() - 1, curve);
    for (std::size_t i = 0; i < spans.size(); ++i) {
      const auto data = channels[c].data.subspan(spans[i][0], spans[i][1] - spans[i][0] + 1);
      double mean = 0;
      for (double x : data) mean += x;
      mean /= static_cast<double>(data.size());
      double gain = 0;
      for (int f = spans[i][0]; f <= spans[i][1]; ++f) {
        const double x = channels[c].data[f];
        gain += (x - mean) * (x - mean) - (x - curve[f]) * (x - curve[f]);
      }
      scaled_gain[i] += gain * noise_weight(channels[c]);
    }
  }
  Spans kept;
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const auto first = std::upper_bound(layout.frames.begin(), layout.frames.end(), spans[i][0]);
    const auto last = std::lower_bound(layout.frames.begin(), layout.frames.end(), spans[i][1]);
    const double inner_keys = static_cast<double>(std::max<std::ptrdiff_t>(0, last - first));
    const double allowed = options.key_penalty * noisy_channels(channels) * (1.0 + inner_keys);
    if (scaled_gain[i] <= allowed) kept.push_back(spans[i]);
  }
  return kept;
}

// Keys chosen against the data: the holds stage, then the stages after it.
KeyTrack select_keys(std::span<const ChannelTarget> channels, int frame_count,
                     const SelectionOptions& options, const Spans* still_regions) {
  const Spans spans = candidate_holds(channels, frame_count, options, still_regions);
  if (options.key_penalty <= 0 || spans.empty()) {
    return fit_with_holds(channels, frame_count, options, spans);
  }
  KeyTrack free = fit_with_holds(channels, frame_count, options, {});
  const Spans kept = holds_worth_keeping(channels, spans, free, options);
  if (kept.empty()) return free;
  return fit_with_holds(channels, frame_count, options, kept);
}

}  // namespace

KeyTrack fit_group(std::span<const ChannelTarget> channels, int frame_count,
                   const SelectionOptions& options, const Spans* still_regions) {
  KeyTrack fit = select_keys(channels, frame_count, options, still_regions);
  if (options.estimate_band > 0 && noise_driven(channels, options) && frame_count > 1) {
    refine_to_estimate(channels, fit, options);
  }
  return fit;
}

}  // namespace keyfit::fit
