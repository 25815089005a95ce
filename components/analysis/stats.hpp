#pragma once
#include <cstddef>
#include <limits>
#include <span>

namespace vb::analysis {

// Mean and spread of a sample. Both standard deviations are given because the paper does not
// say which it used:
// - std_sample divides by n − 1 (Bessel). It is the one the analysis reports as "± std": the
//   three CC segment means, or the bubbles of a run, are a sample of the bed's behaviour, not
//   the whole population, and n − 1 is the usual estimator for that (it is also MATLAB's std
//   default, the likely tool of the experiment's image analysis). NaN when n < 2.
// - std_population divides by n (numpy's default). With 3 segments it is sqrt(2/3) ≈ 0.82 of
//   std_sample, so compare with the paper's error bars knowing the factor.
struct Stats {
  std::size_t count = 0;
  // NaN when count == 0 (and by default, so a Stats never filled in reads as unknown).
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std_sample = std::numeric_limits<double>::quiet_NaN();
  double std_population = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

// Two-pass (mean first, then squared deviations); a constant sample has std exactly 0.
Stats describe(std::span<const double> values);

}  // namespace vb::analysis
