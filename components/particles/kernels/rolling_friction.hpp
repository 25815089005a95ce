#pragma once
// Rolling resistance, constant directional torque model (Zhou et al. 1999, Physica A 269:536;
// "model A" in Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269):
//   M_r = -mu_r R* |F_n| omega_rel / |omega_rel|,  omega_rel = omega_i - omega_j.
// Off unless a material pair sets mu_r > 0 (the reference case uses 0).
#include <Eigen/Core>
#include <cmath>

namespace vb::dem {

// Torque on particle i (particle j receives the opposite).
inline Eigen::Vector3d rolling_resistance_torque(const Eigen::Vector3d& omega_rel, double r_eff,
                                                 double normal_force, double mu_r) {
  const double w2 = omega_rel.squaredNorm();
  if (w2 <= 0.0 || mu_r <= 0.0) return Eigen::Vector3d::Zero();
  return (-mu_r * r_eff * normal_force / std::sqrt(w2)) * omega_rel;
}

}  // namespace vb::dem
