#pragma once
// Hertz-Mindlin contact force between a sphere i and a sphere or wall j.
//
// Normal: Hertz, F_n = 4/3 E* sqrt(R*) delta^{3/2} = k_n delta with k_n = 4/3 E* sqrt(R* delta)
//   (Johnson 1985, "Contact Mechanics", eq. 4.23), plus viscous damping -gamma_n v_n
//   (viscous_damping.hpp). The total normal force is clamped at zero: a contact never pulls.
// Tangential: Mindlin (1949) no-slip stiffness k_t = 8 G* sqrt(R* delta) acting on the
//   accumulated tangential displacement xi (incremental history: each step the stored xi is
//   rotated onto the current tangent plane, keeping its length, then xi += v_t dt), plus damping
//   -gamma_t v_t. Coulomb limit |F_t| <= mu |F_n|: on slip the force is set to the limit along
//   the trial direction and the spring is truncated to match, xi = -F_t / k_t (the "no-slip
//   Mindlin with Coulomb cut-off" of Di Renzo & Di Maio 2004, Chem. Eng. Sci. 59:525).
//
// Conventions: n is the unit normal pointing from j to i; v_rel is the velocity of i's surface
// relative to j's surface at the contact point,
//   v_rel = v_i - v_j - (R_i omega_i + R_j omega_j) x n   (a wall: R_j omega_j = 0, v_j = v_wall),
// and the torques are T_i = -R_i n x F_t, T_j = -R_j n x F_t for the tangential force F_t on i.
#include <cmath>

#include "components/particles/kernels/vec3.hpp"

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
  Vec3 force;         // total force on i (j receives -force)
  Vec3 tangential;    // the tangential part of `force`, for the torques
  double normal = 0;  // |F_n| >= 0, for rolling resistance
};

// Removes the normal component of the stored tangential displacement and restores its length,
// i.e. turns it with the contact plane (the normal moves by a tiny angle per step).
VB_DEM_INLINE Vec3 rotate_onto_tangent_plane(Vec3 xi, Vec3 n) {
  const double xn = dot(xi, n);
  if (xn == 0.0) return xi;
  const double len2 = norm2(xi);
  const double plen2 = len2 - xn * xn;
  if (!(plen2 > 0.0)) return {};
  const double q = xn * xn / plen2;
  // sqrt(len2 / plen2) = sqrt(1 + q); the series is exact to round-off for q < 1e-4 (q is of
  // order (omega dt)^2 in practice).
  const double scale = q < 1e-4 ? 1.0 + q * (0.5 - 0.125 * q) : std::sqrt(1.0 + q);
  return scale * (xi - xn * n);
}

// `history` is xi for this pair, updated in place. `dt` is the step (0 evaluates the force at the
// stored xi without advancing it).
VB_DEM_INLINE ContactForce hertz_mindlin(Vec3 n, double overlap, double r_eff, double m_eff,
                                         Vec3 v_rel, Vec3& history, const PairCoefficients& c,
                                         double dt) {
  const double a = std::sqrt(r_eff * overlap);  // contact radius
  const double damp = std::sqrt(m_eff * a);
  const double vn = dot(v_rel, n);  // < 0 while approaching
  double fn = c.normal_stiffness * a * overlap - c.normal_damping * damp * vn;
  if (fn < 0.0) fn = 0.0;

  const Vec3 vt = v_rel - vn * n;
  Vec3 xi = rotate_onto_tangent_plane(history, n) + dt * vt;
  const double kt = c.tangential_stiffness * a;
  Vec3 ft = -kt * xi - (c.tangential_damping * damp) * vt;
  const double ft2 = norm2(ft);
  const double limit = c.friction * fn;
  if (ft2 > limit * limit) {
    ft = (limit / std::sqrt(ft2)) * ft;
    xi = (-1.0 / kt) * ft;
  }
  history = xi;
  return {fn * n + ft, ft, fn};
}

}  // namespace vb::dem
