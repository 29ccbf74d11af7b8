#include "numerics/robust_stats.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace keyfit::numerics {

double upper_median(std::span<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

double median(std::span<double> values) {
  const double upper = upper_median(values);
  if (values.size() % 2 == 1 || values.empty()) return upper;
  // nth_element leaves the lower half before the middle: its largest is the lower middle.
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  return (upper + *std::max_element(values.begin(), middle)) / 2;
}

double robust_deviation(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  const double centre = median(v);
  for (double& e : v) e = std::abs(e - centre);
  return kMadToDeviation * median(v);
}

}  // namespace keyfit::numerics
