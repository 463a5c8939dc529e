#include "core/stats.h"

#include <algorithm>
#include <cmath>

namespace nr {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Spread spreadOf(const std::vector<double>& v) {
  if (v.empty()) return {NAN, NAN, NAN, NAN};
  double mean = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  return {quantile(v, 0.5), mean, *std::min_element(v.begin(), v.end()),
          *std::max_element(v.begin(), v.end())};
}

}  // namespace nr
