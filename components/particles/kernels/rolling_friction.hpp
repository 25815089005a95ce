#pragma once
// Rolling resistance, constant directional torque model (Zhou et al. 1999, Physica A 269:536;
// "model A" in Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269):
//   M_r = -mu_r R* |F_n| omega_rel / |omega_rel|,  omega_rel = omega_i - omega_j.
// Off unless a material pair sets mu_r > 0 (the reference case uses 0).
#include <cmath>

#include "components/particles/kernels/vec3.hpp"

namespace vb::dem {

// Torque on particle i (particle j receives the opposite).
VB_DEM_INLINE Vec3 rolling_resistance_torque(Vec3 omega_rel, double r_eff, double normal_force, double mu_r) {
  const double w2 = norm2(omega_rel);
  if (w2 <= 0.0 || mu_r <= 0.0) return {};
  return (-mu_r * r_eff * normal_force / std::sqrt(w2)) * omega_rel;
}

}  // namespace vb::dem
