#pragma once
// Viscous damping of the Hertz-Mindlin contact from a coefficient of restitution.
//
// Form used (Tsuji, Tanaka & Ishida 1992, Powder Technol. 71:239, written as in the
// LIGGGHTS/EDEM "hertz" model; see also Antypov & Elliott 2011, EPL 94:50004):
//   beta    = ln e / sqrt(ln^2 e + pi^2)                       (beta <= 0)
//   gamma_n = -2 sqrt(5/6) beta_n sqrt(S_n m*),  S_n = 2 E* sqrt(R* delta)
//   gamma_t = -2 sqrt(5/6) beta_t sqrt(S_t m*),  S_t = 8 G* sqrt(R* delta)
// so gamma = prefactor * sqrt(m* sqrt(R* delta)) with prefactor = -2 sqrt(5/6) beta sqrt(2E*)
// (normal) or -2 sqrt(5/6) beta sqrt(8G*) (tangential).
//
// This beta is exact for a linear spring-dashpot, not for Hertz: with the force clamped at zero
// (no attraction) the realised normal restitution for e = 0.9 is 0.90203 (0.23 % high; 0.25 for
// e = 0.1). By default the normal beta is therefore calibrated at set-up
// (damping_calibration.hpp): in non-dimensional form the impact obeys
// x'' = -max(0, x^{3/2} + sqrt(5)|beta| x^{1/4} x'), whose rebound speed depends on beta only,
// and a root-find picks the beta that realises the requested e (0.9 -> beta = -0.0342652
// instead of -0.0335185). The tangential beta keeps the formula: a tangential "restitution" has
// no single impact to calibrate against.
#include <cmath>
#include <numbers>

namespace vb::dem {

// beta(e) = ln e / sqrt(ln^2 e + pi^2); beta(1) = 0 (no damping), beta(0) = -1.
inline double damping_ratio_from_restitution(double e) {
  if (e >= 1.0) return 0.0;
  if (e <= 0.0) return -1.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

// The constant in gamma = prefactor * sqrt(m* sqrt(R* delta)); `stiffness_modulus` is 2E*
// (normal) or 8G* (tangential).
inline double damping_prefactor(double beta, double stiffness_modulus) {
  return -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(stiffness_modulus);
}

// Two published forms of the tangential dashpot, with k_t = 8 G* sqrt(R* delta):
//  - effective_mass (Tsuji et al. 1992 as written in LIGGGHTS/EDEM, the default):
//      gamma_t = 2 sqrt(5/6) |beta_t| sqrt(k_t m*)
//  - two_sevenths_mass (MFiX's Hertzian DEM, used by the reference case files, Guo et al. 2024,
//    repository guoq52ce/VibrationModeling; docs/CASE.md): the mass of a sphere rolling without
//    slip, (2/7) m*, in
//      eta_t = sqrt(5) |beta_t| sqrt(k_t (2/7) m*),
//    which is sqrt(3/7) = 0.655 of the default (the default is sqrt(7/3) = 1.53 times MFiX's).
enum class TangentialDamping { effective_mass, two_sevenths_mass };
inline double tangential_damping_prefactor(double beta_t, double tangential_modulus, TangentialDamping form) {
  if (form == TangentialDamping::two_sevenths_mass)
    return -std::sqrt(5.0) * beta_t * std::sqrt(tangential_modulus * 2.0 / 7.0);
  return damping_prefactor(beta_t, tangential_modulus);
}

}  // namespace vb::dem
