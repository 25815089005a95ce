#pragma once
// Rolling resistance, constant directional torque model (Zhou et al. 1999, Physica A 269:536;
// "model A" in Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269):
//   M_r = -mu_r R* |F_n| omega_rel / |omega_rel|,  omega_rel = omega_i - omega_j.
// Off unless a material pair sets mu_r > 0 (the reference case uses 0).
#include "components/particles/dem/kernels/simd.hpp"
#include "components/particles/dem/kernels/vec3.hpp"

namespace vb::dem {

// Torque on particle i (particle j receives the opposite).
template <class T>
VB_DEM_INLINE Vec3T<T> rolling_resistance_torque(const Vec3T<T>& omega_rel, const T& r_eff, const T& normal_force,
                                                 const T& mu_r) {
  const T w2 = norm2(omega_rel);
  const T s = select(w2 > T(0.0), -mu_r * r_eff * normal_force / sqrt_of(w2), T(0.0));
  return s * omega_rel;
}
VB_DEM_INLINE Vec3 rolling_resistance_torque(const Vec3& omega_rel, double r_eff, double normal_force, double mu_r) {
  return rolling_resistance_torque<double>(omega_rel, r_eff, normal_force, mu_r);
}

}  // namespace vb::dem
