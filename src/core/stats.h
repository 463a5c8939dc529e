// Owns the statistics results are summarised with: quantiles with linear interpolation between
// closest ranks, and the median, mean and extremes of a list.
#pragma once

#include <vector>

namespace nr {

// The q-quantile (0..1); NaN when empty.
double quantile(std::vector<double> values, double q);

struct Spread {
  double median, mean, min, max;  // NaN when empty
};
Spread spreadOf(const std::vector<double>& values);

}  // namespace nr
