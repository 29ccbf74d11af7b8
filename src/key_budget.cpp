#include "key_budget.h"

#include <fmt/format.h>

#include <cmath>

namespace keyfit {
namespace {

// The bracket grows by this factor a fit, at most kGrowths times either way from 1: from
// 1/4096 (every sample nearly a key) to 32768 (every channel at its fewest keys).
constexpr double kGrowth = 8.0;
constexpr int kGrowthsUp = 5;
constexpr int kGrowthsDown = 4;
// Bisection stops when the bracket is this narrow (a ratio of scales).
constexpr double kScaleResolution = 1.001;

struct Trial {
  double scale = 1.0;
  Reduction reduction;
  long long keys = 0;
};

class Search {
 public:
  Search(const ReduceSettings& settings, int frames, const BudgetFit& fit)
      : settings_(settings), frames_(frames), fit_(fit) {}

  // The reduction at `scale`, with the progress of the whole search.
  Result<Trial> run(double scale) {
    ReduceSettings scaled = scaled_settings(settings_, scale, frames_);
    if (settings_.progress) {
      const int done = fits_;
      scaled.progress = [this, done](double share) {
        settings_.progress((done + share) / kBudgetFits);
      };
    }
    ++fits_;
    Result<Reduction> reduction = fit_(scaled);
    if (!reduction) return reduction.error();
    seconds_ += reduction->seconds;
    const long long keys = budget_keys(*reduction);
    return Trial{scale, std::move(*reduction), keys};
  }

  int fits() const { return fits_; }
  double seconds() const { return seconds_; }

 private:
  const ReduceSettings& settings_;
  int frames_;
  const BudgetFit& fit_;
  int fits_ = 0;
  double seconds_ = 0;
};

}  // namespace

long long budget_keys(const Reduction& reduction) {
  if (reduction.settings.forms.euler) return reduction.total.keys;
  return reduction.marker.keys + (reduction.quaternion ? reduction.quaternion->total.keys : 0);
}

long long budget_samples(const Reduction& reduction) {
  if (reduction.settings.forms.euler) return reduction.total.samples;
  return reduction.marker.samples +
         (reduction.quaternion ? reduction.quaternion->total.samples : 0);
}

ReduceSettings scaled_settings(const ReduceSettings& settings, double scale, int frames) {
  ReduceSettings scaled = settings;
  scaled.budget = {};
  // The command's bounds and every per-joint rule's, but not contact tolerances.
  const auto scale_bounds = [scale](Bounds& bounds) {
    for (std::optional<double>* bound :
         {&bounds.rotation, &bounds.translation, &bounds.joint, &bounds.marker}) {
      if (*bound) **bound *= scale;
    }
  };
  scale_bounds(scaled.bounds);
  for (JointBoundsRule& rule : scaled.joint_bounds) scale_bounds(rule.bounds);
  // An automatic tolerance is max(floor, factor x jitter): scaling both scales it.
  AutomaticTolerance& automatic = scaled.automatic;
  automatic.jitter_factor = scale * settings.automatic.jitter_factor_at(frames);
  automatic.rotation_floor *= scale;
  if (automatic.translation_floor) *automatic.translation_floor *= scale;
  automatic.translation_floor_share *= scale;  // not validated again: may pass 0.1
  automatic.noise_scale *= scale;
  return scaled;
}

Result<Reduction> reduce_within_budget(const ReduceSettings& settings, int frames,
                                       const BudgetFit& fit) {
  Search search(settings, frames, fit);
  Result<Trial> first = search.run(1.0);
  if (!first) return first.error();
  Trial within = std::move(*first);
  const long long budget = settings.budget.keys_for(budget_samples(within.reduction));
  Trial over;  // the largest scale tried above the budget; unset while none is
  bool bracketed = false;
  if (within.keys > budget) {
    over = std::move(within);
    within = {};
    for (int growth = 0; growth < kGrowthsUp && !bracketed; ++growth) {
      Result<Trial> trial = search.run(over.scale * kGrowth);
      if (!trial) return trial.error();
      bracketed = trial->keys <= budget;
      (bracketed ? within : over) = std::move(*trial);
    }
    if (!bracketed) {
      return Error{fmt::format(
          "a budget of {} keys is below the fewest keys this clip can have: {} with every "
          "tolerance scaled by {:g}",
          budget, over.keys, over.scale)};
    }
  } else {
    for (int growth = 0; growth < kGrowthsDown && !bracketed; ++growth) {
      Result<Trial> trial = search.run(within.scale / kGrowth);
      if (!trial) return trial.error();
      bracketed = trial->keys > budget;
      (bracketed ? over : within) = std::move(*trial);
    }
  }
  while (bracketed && within.keys < budget && search.fits() < kBudgetFits &&
         within.scale / over.scale > kScaleResolution) {
    Result<Trial> trial = search.run(std::sqrt(within.scale * over.scale));
    if (!trial) return trial.error();
    (trial->keys <= budget ? within : over) = std::move(*trial);
  }
  Reduction& best = within.reduction;
  best.settings = settings;
  best.seconds = search.seconds();
  best.budget = BudgetFigures{budget, within.scale, search.fits()};
  return std::move(best);
}

}  // namespace keyfit
