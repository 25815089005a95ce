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
//
// Written without branches (selects instead), so that T may be a SIMD pack (simd.hpp).
#include "components/particles/dem/kernels/simd.hpp"
#include "components/particles/dem/kernels/vec3.hpp"

namespace vb::dem {

// Per material pair; the geometric factors (R*, m*, delta) enter at each contact.
template <class T>
struct PairCoefficientsT {
  T normal_stiffness{};      // 4/3 E*:  F_n,el = normal_stiffness sqrt(R* delta) delta
  T tangential_stiffness{};  // 8 G*:    k_t = tangential_stiffness sqrt(R* delta)
  T normal_damping{};        // gamma_n = normal_damping sqrt(m* sqrt(R* delta))
  T tangential_damping{};    // gamma_t = tangential_damping sqrt(m* sqrt(R* delta))
  T friction{};              // Coulomb mu
  T rolling_friction{};      // mu_r (rolling_friction.hpp), 0 = off
};
using PairCoefficients = PairCoefficientsT<double>;

template <class T>
struct ContactForceT {
  Vec3T<T> force;       // total force on i (j receives -force)
  Vec3T<T> tangential;  // the tangential part of `force`, for the torques
  T normal{};           // |F_n| >= 0, for rolling resistance
};
struct ContactForce {
  Vec3 force, tangential;
  double normal = 0.0;
  ContactForce(const ContactForceT<double>& c) : force(c.force), tangential(c.tangential), normal(c.normal) {}  // NOLINT
};

// Removes the normal component of the stored tangential displacement and restores its length,
// i.e. turns it with the contact plane (the normal moves by a tiny angle per step). A history
// along n (no tangential part left) becomes zero.
template <class T>
VB_DEM_INLINE Vec3T<T> rotate_onto_tangent_plane(const Vec3T<T>& xi, const Vec3T<T>& n) {
  const T xn = dot(xi, n);
  const T len2 = norm2(xi);
  const T plen2 = len2 - xn * xn;
  const T scale = select(plen2 > T(0.0), sqrt_of(len2 / plen2), T(0.0));
  return scale * (xi - xn * n);
}
VB_DEM_INLINE Vec3 rotate_onto_tangent_plane(const Vec3& xi, const Vec3& n) {
  return rotate_onto_tangent_plane<double>(xi, n);
}

// `history` is xi for this pair, updated in place. `dt` is the step (0 evaluates the force at the
// stored xi without advancing it).
template <class T>
VB_DEM_INLINE ContactForceT<T> hertz_mindlin(const Vec3T<T>& n, const T& overlap, const T& r_eff, const T& m_eff,
                                             const Vec3T<T>& v_rel, Vec3T<T>& history,
                                             const PairCoefficientsT<T>& c, double dt) {
  const T a = sqrt_of(r_eff * overlap);  // contact radius
  const T damp = sqrt_of(m_eff * a);
  const T vn = dot(v_rel, n);  // < 0 while approaching
  const T fn = max_of(c.normal_stiffness * a * overlap - c.normal_damping * damp * vn, T(0.0));

  const Vec3T<T> vt = v_rel - vn * n;
  Vec3T<T> xi = rotate_onto_tangent_plane(history, n) + T(dt) * vt;
  const T kt = c.tangential_stiffness * a;
  Vec3T<T> ft = (-kt) * xi - (c.tangential_damping * damp) * vt;
  const T ft2 = norm2(ft);
  const T limit = c.friction * fn;
  const auto slip = ft2 > limit * limit;
  if (any_lane(slip)) {  // most contacts stick: skip the square root and divisions then
    ft = select(slip, limit / sqrt_of(ft2), T(1.0)) * ft;
    xi = select(slip, (T(-1.0) / kt) * ft, xi);
  }
  history = xi;
  return {fn * n + ft, ft, fn};
}
VB_DEM_INLINE ContactForce hertz_mindlin(const Vec3& n, double overlap, double r_eff, double m_eff, const Vec3& v_rel,
                                         Vec3& history, const PairCoefficients& c, double dt) {
  return hertz_mindlin<double>(n, overlap, r_eff, m_eff, v_rel, history, c, dt);
}

}  // namespace vb::dem
