// Key budgets (KeyBudget): the reduction with the least error within a number of keys, found
// by scaling every tolerance of the default method together.
#pragma once

#include <functional>

#include "keyfit/reduction.h"
#include "keyfit/settings.h"

namespace keyfit {

// The most reductions one budget tries: enough to bracket the budget from a scale of 1 and
// narrow the scale to 0.1% (kScaleResolution), for ordinary clips.
inline constexpr int kBudgetFits = 16;

// The keys a budget counts and the samples a share is of: the Euler keys and the markers', or
// the quaternion keys and the markers' when only those were fitted.
long long budget_keys(const Reduction& reduction);
long long budget_samples(const Reduction& reduction);

// `settings` with every tolerance times `scale`: the given bounds (rotation, translation,
// joint, marker) and the automatic ones (their jitter factor for `frames` frames and their
// floors); the contact tolerance unchanged, no budget.
ReduceSettings scaled_settings(const ReduceSettings& settings, double scale, int frames);

// The measured reduction under the settings given (which have no budget).
using BudgetFit = std::function<Result<Reduction>(const ReduceSettings& settings)>;

// Bisection on the scale (in its logarithm) from 1: the reduction at the smallest scale tried
// whose keys are within the budget, so the tightest bounds that fit it, in at most kBudgetFits
// fits. Deterministic. An error when even the largest scale tried needs more keys.
Result<Reduction> reduce_within_budget(const ReduceSettings& settings, int frames,
                                       const BudgetFit& fit);

}  // namespace keyfit
