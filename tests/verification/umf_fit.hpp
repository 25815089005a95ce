#pragma once
// Minimum fluidization velocity from a measured bed pressure-drop curve, by the usual
// construction (Kunii & Levenspiel, Fluidization Engineering, 2nd ed., ch. 3): the fixed-bed
// branch (the points, in order of increasing U, below 90 % of the bed's weight per area) fitted by
// least squares with Ergun's form dp = a U + b U^2 (viscous plus inertial, through the origin),
// intersected with the plateau (the mean of the points at U >= 0.30 m/s, 1.4 Umf and beyond):
// a Umf + b Umf^2 = plateau. Shared by the hand-loop and the pipeline Umf tests.
#include <cmath>
#include <vector>

namespace vb::testing {

struct UmfFit {
  double plateau = 0, a = 0, b = 0, umf = 0;
  int plateau_points = 0, fixed_points = 0;
};

inline UmfFit fit_umf(const std::vector<double>& U, const std::vector<double>& dp, double weight) {
  UmfFit f;
  for (std::size_t i = 0; i < U.size(); ++i)
    if (U[i] >= 0.30 - 1e-12) f.plateau += dp[i], ++f.plateau_points;
  if (f.plateau_points > 0) f.plateau /= f.plateau_points;
  double s22 = 0, s23 = 0, s33 = 0, s2p = 0, s3p = 0;
  for (std::size_t i = 0; i < U.size(); ++i) {
    if (dp[i] > 0.90 * weight) break;
    const double u = U[i];
    s22 += u * u, s23 += u * u * u, s33 += u * u * u * u, s2p += u * dp[i], s3p += u * u * dp[i];
    ++f.fixed_points;
  }
  if (f.fixed_points < 2) return f;
  const double det = s22 * s33 - s23 * s23;
  f.a = (s2p * s33 - s3p * s23) / det;
  f.b = (s22 * s3p - s23 * s2p) / det;
  f.umf = f.b != 0.0 ? (-f.a + std::sqrt(f.a * f.a + 4 * f.b * f.plateau)) / (2 * f.b) : f.plateau / f.a;
  return f;
}

}  // namespace vb::testing
