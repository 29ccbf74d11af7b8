// The one median, and the deviation estimates built on it, for noise scales that a minority
// of outliers (spikes, corners, keys) does not move.
#pragma once

#include <span>

namespace keyfit::numerics {

// The ratio of the standard deviation to the median absolute deviation of Gaussian values.
inline constexpr double kMadToDeviation = 1.4826;

// The value of rank size / 2: the median for an odd count, the upper of the middle two for an
// even one. The values are reordered; 0 when there are none.
double upper_median(std::span<double> values);

// The median, the mean of the middle two for an even count. The values are reordered; 0 when
// there are none.
double median(std::span<double> values);

// kMadToDeviation times the median absolute deviation from the median: the standard
// deviation for Gaussian values.
double robust_deviation(std::span<const double> values);

}  // namespace keyfit::numerics
