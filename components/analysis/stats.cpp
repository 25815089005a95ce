#include "components/analysis/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vb::analysis {

Stats describe(std::span<const double> v) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Stats s;
  s.count = v.size();
  if (v.empty()) {
    s.mean = s.std_sample = s.std_population = s.min = s.max = nan;
    return s;
  }
  // Deviations from the first value are summed, so a constant sample has a mean equal to it
  // and a spread of exactly 0 (a plain sum / n would leave rounding residue).
  const double shift = v[0];
  double sum = 0.0;
  for (double x : v) sum += x - shift;
  s.mean = shift + sum / double(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std_population = std::sqrt(ss / double(v.size()));
  s.std_sample = v.size() > 1 ? std::sqrt(ss / double(v.size() - 1)) : nan;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

}  // namespace vb::analysis
