#pragma once
// Hertz-Mindlin contact force between a sphere i and a sphere or wall j.
//
// Normal: Hertz, F_n = 4/3 E* sqrt(R*) delta^{3/2} = k_n delta with k_n = 4/3 E* sqrt(R* delta)
//   (Johnson 1985, eq. 4.23), plus viscous damping -gamma_n v_n (viscous_damping.hpp). The total
//   normal force is clamped at zero: a contact never pulls.
// Tangential: Mindlin (1949) no-slip stiffness k_t = 8 G* sqrt(R* delta) acting on the
//   accumulated tangential displacement xi (incremental history: xi += v_t dt each step, after
//   rotating the stored xi onto the current tangent plane with its length kept), plus damping
//   -gamma_t v_t. Coulomb limit |F_t| <= mu |F_n|: on slip the force is set to the limit along
//   the trial direction and the spring is truncated to match, xi = -F_t / k_t (as in
//   Di Renzo & Di Maio 2004, Chem. Eng. Sci. 59:525, "no-slip" Mindlin with Coulomb cut-off).
//
// Conventions: n is the unit normal pointing from j to i; v_rel is the velocity of i's surface
// relative to j's surface at the contact point,
//   v_rel = v_i - v_j - (R_i omega_i + R_j omega_j) x n   (a wall: R_j omega_j = 0, v_j = v_wall),
// so the torques are T_i = -R_i n x F_t and T_j = -R_j n x F_t for the tangential force F_t on i.
#include <Eigen/Core>
#include <cmath>

namespace vb::dem {

// Per material pair; the geometric factors (R*, m*, delta) enter at each contact.
struct PairCoefficients {
  double normal_stiffness = 0.0;      // 4/3 E*:  F_n,el = normal_stiffness sqrt(R* delta) delta
  double tangential_stiffness = 0.0;  // 8 G*:    k_t = tangential_stiffness sqrt(R* delta)
  double normal_damping = 0.0;        // gamma_n = normal_damping sqrt(m* sqrt(R* delta))
  double tangential_damping = 0.0;    // gamma_t = tangential_damping sqrt(m* sqrt(R* delta))
  double friction = 0.0;              // Coulomb mu
  double rolling_friction = 0.0;      // mu_r (rolling_friction.hpp), 0 = off
};

struct ContactForce {
  Eigen::Vector3d force;       // total force on i (j receives -force)
  Eigen::Vector3d tangential;  // the tangential part of `force`, for the torques
  double normal = 0.0;         // |F_n| >= 0, for Coulomb and rolling resistance
};

// Keeps the length of the stored tangential displacement while removing its normal component,
// i.e. rotates it onto the current tangent plane (the normal turns by a tiny angle per step).
inline Eigen::Vector3d rotate_onto_tangent_plane(const Eigen::Vector3d& xi, const Eigen::Vector3d& n) {
  const double xn = xi.dot(n);
  if (xn == 0.0) return xi;
  const double len2 = xi.squaredNorm();
  Eigen::Vector3d p = xi - xn * n;
  const double plen2 = p.squaredNorm();
  return plen2 > 0.0 ? Eigen::Vector3d(p * std::sqrt(len2 / plen2)) : Eigen::Vector3d::Zero();
}

// `history` is xi for this pair; it is updated in place. `dt` is the step (0 evaluates the force
// at the stored xi without advancing it).
inline ContactForce hertz_mindlin(const Eigen::Vector3d& n, double overlap, double r_eff,
                                  double m_eff, const Eigen::Vector3d& v_rel,
                                  Eigen::Vector3d& history, const PairCoefficients& c, double dt) {
  const double a = std::sqrt(r_eff * overlap);  // contact radius
  const double damp = std::sqrt(m_eff * a);
  const double vn = v_rel.dot(n);  // < 0 while approaching
  double fn = c.normal_stiffness * a * overlap - c.normal_damping * damp * vn;
  if (fn < 0.0) fn = 0.0;

  const Eigen::Vector3d vt = v_rel - vn * n;
  Eigen::Vector3d xi = rotate_onto_tangent_plane(history, n) + vt * dt;
  const double kt = c.tangential_stiffness * a;
  Eigen::Vector3d ft = -kt * xi - (c.tangential_damping * damp) * vt;
  const double ft2 = ft.squaredNorm();
  const double limit = c.friction * fn;
  if (ft2 > limit * limit) {
    ft *= limit / std::sqrt(ft2);
    xi = -ft / kt;
  }
  history = xi;
  return {fn * n + ft, ft, fn};
}

}  // namespace vb::dem
