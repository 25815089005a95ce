#pragma once
// The finite-volume coefficients of the gas step (gas_solver.hpp): staggered grid, implicit
// Euler, upwind convection with deferred correction, SIMPLEC pressure correction with the
// density correction of the equation of state. Pure functions of the local values; the loops
// that call them are in gas_solver.cpp.
//
// Notation: a face between cells L and R carries the face means eps_f = (eps_L + eps_R) / 2 and
// rho_f = (rho_L + rho_R) / 2; "outward" is out of the control volume of the row.
#include <algorithm>
#include <cmath>

#include "components/gas/kernels/tvd.hpp"

#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

namespace vb::gas::fv {

inline double face_mean(double left, double right) { return 0.5 * (left + right); }

// Mass flow through a face of area A (kg/s): eps_f rho_f u A, both face values the cell means.
inline double mass_flux(double eps_l, double eps_r, double rho_l, double rho_r, double u,
                        double area) {
  return 0.25 * (eps_l + eps_r) * (rho_l + rho_r) * u * area;
}

// Mass imbalance of a cell (kg/s): the storage term (eps rho - eps0 rho0) V / dt plus the net
// outflow along x, y and z (high-face flux minus low-face flux), added in that order. Zero for
// a converged step (paper eq. 1).
inline double mass_imbalance(double eps, double rho, double eps0, double rho0, double volume,
                             double inv_dt, double out_x, double out_y, double out_z) {
  double s = (eps * rho - eps0 * rho0) * volume * inv_dt;
  s += out_x;
  s += out_y;
  s += out_z;
  return s;
}

// Momentum control volumes (centred on a face of lattice c). The mass flow out through one of
// the control volume's faces is the mean of the two staggered fluxes that straddle it, signed
// by the side (+1 the high face, -1 the low face) so that it is positive when it leaves.
inline double outward_flux(int side, double flux_a, double flux_b) {
  return side * 0.5 * (flux_a + flux_b);
}

// Time coefficient of a momentum row, a0 = (eps rho)_f^old V / dt, with the old face value
// the mean of the two cells' eps0 rho0.
inline double momentum_time_coefficient(double erho0_l, double erho0_r, double volume,
                                        double inv_dt) {
  return 0.5 * (erho0_l + erho0_r) * volume * inv_dt;
}

// Neighbour coefficient of a momentum row: diffusion D = mu A / h plus first-order upwind
// convection (Patankar 1980, the upwind scheme: a_nb = D + max(-F_out, 0)).
inline double momentum_link(double diffusion, double outward_mass_flux) {
  return diffusion + std::max(-outward_mass_flux, 0.0);
}

// Deferred-correction source of one face: the difference between the limited higher-order face
// value and the upwind value, times the outward flow, moved to the right-hand side (Khosla &
// Rubin 1974). u_up, u_c, u_down: upstream-upstream, upwind and downwind nodes along the flow.
inline double deferred_correction(ConvectionScheme s, double outward_mass_flux, double u_up,
                                  double u_c, double u_down) {
  return -outward_mass_flux * (limited_face_value(s, u_up, u_c, u_down) - u_c);
}

// The deferred-correction source of the high face (along one axis) of a momentum control volume
// centred on node 0, from the outward flow F through that face and the velocities at nodes -1,
// 0, +1, +2 along the axis: the upwind side is chosen by the sign of F (by selects, not a
// branch: the flow's direction changes from face to face). The control volume on the other side
// of the face (node +1, for which it is the low face) sees the outward flow -F and the same
// upwind, upwind-upwind and downwind nodes, so its source is exactly the negation: one
// evaluation serves both rows. Zero flow gives no source.
inline double high_face_correction(ConvectionScheme s, double outward_mass_flux, double u_m1, double u_0,
                                   double u_p1, double u_p2) {
  if (outward_mass_flux == 0.0) return 0.0;
  const bool inflow = outward_mass_flux < 0.0;
  const double c = inflow ? u_p1 : u_0;
  const double d = inflow ? u_0 : u_p1;
  const double up = inflow ? u_p2 : u_m1;
  return deferred_correction(s, outward_mass_flux, up, c, d);
}

#if defined(__SSE2__) && defined(__x86_64__)
// high_face_correction() with SMART for two faces at once, one per SSE2 lane, each lane bitwise
// the scalar function: the same operations on the path it takes, the other path computed and
// dropped by masks (a flat difference gives r = inf or NaN, unused). GCC does not vectorise the
// scalar loop (the selects become branches), and the limiter is most of the face pass's time.
inline __m128d smart_high_face_correction2(__m128d F, __m128d u_m1, __m128d u_0, __m128d u_p1, __m128d u_p2) {
  const __m128d zero = _mm_setzero_pd();
  auto select = [](__m128d m, __m128d a, __m128d b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); };
  const __m128d inflow = _mm_cmplt_pd(F, zero);
  const __m128d c = select(inflow, u_p1, u_0), d = select(inflow, u_0, u_p1), up = select(inflow, u_p2, u_m1);
  const __m128d dd = _mm_sub_pd(d, c);
  const __m128d r = _mm_div_pd(_mm_sub_pd(c, up), dd);
  // limiter(smart, r) = max(0, min(min(4 r, 3/4 + r/4), 2)) in std::min's and std::max's
  // operand order: std::min(a, b) is "b < a ? b : a", _mm_min_pd(b, a); std::max(0, m) is
  // "0 < m ? m : 0", _mm_max_pd(m, 0).
  const __m128d four_r = _mm_mul_pd(_mm_set1_pd(4.0), r);
  const __m128d quick = _mm_add_pd(_mm_set1_pd(0.75), _mm_mul_pd(_mm_set1_pd(0.25), r));
  const __m128d psi = _mm_max_pd(_mm_min_pd(_mm_set1_pd(2.0), _mm_min_pd(quick, four_r)), zero);
  const __m128d higher = _mm_add_pd(c, _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(0.5), psi), dd));
  const __m128d face = select(_mm_cmpeq_pd(dd, zero), c, higher);
  const __m128d dc = _mm_mul_pd(_mm_xor_pd(F, _mm_set1_pd(-0.0)), _mm_sub_pd(face, c));
  return _mm_andnot_pd(_mm_cmpeq_pd(F, zero), dc);  // no flow: +0, as the scalar function
}
#endif

// The explicit momentum sources of a face row (N): pressure gradient -eps_f A (p_R - p_L),
// gravity eps_f rho_f g V and the non-Laplacian part of the viscous stress, mu/3 A (div_R -
// div_L) (constant mu), added in this order.
inline double momentum_explicit_source(double rhs, double eps_f, double rho_f, double area,
                                       double volume, double p_l, double p_r, double g,
                                       double mu, double div_l, double div_r) {
  rhs -= eps_f * area * (p_r - p_l);
  rhs += eps_f * rho_f * g * volume;
  rhs += mu / 3.0 * area * (div_r - div_l);
  return rhs;
}

// Velocity-correction coefficient of a face, u' = -d (p'_R - p'_L): d = eps_f A / denominator,
// with denominator a_P / alpha - sum of the neighbour coefficients (SIMPLEC; the row sum of the
// momentum matrix) or a_P / alpha (SIMPLE).
inline double velocity_correction_coefficient(double eps_f, double area, double denominator) {
  return eps_f * area / std::max(denominator, 1e-300);
}

// Time coefficient of the pressure-correction row of a cell: d(eps rho)/dp' V / dt =
// eps psi V / dt (rho = psi p).
inline double pressure_time_coefficient(double eps, double psi, double volume, double inv_dt) {
  return eps * psi * volume * inv_dt;
}

// One interior face of a pressure-correction row: the velocity correction gives
// cf = eps_f rho_f d A on both the row and its neighbour, and the density correction of the
// convective flux, gc = eps_f psi |u_out| A, goes to the upwind cell (the row itself when the
// flow leaves it). `self` adds to the diagonal, `neighbour` is the (negative) link.
struct PressureFaceCoefficients {
  double self = 0.0;
  double neighbour = 0.0;
};
inline PressureFaceCoefficients pressure_face(double eps_f, double rho_f, double d, double area,
                                              double psi, double u_out) {
  const double cf = eps_f * rho_f * d * area;
  const double gc = eps_f * psi * std::fabs(u_out) * area;
  if (u_out > 0.0) return {cf + gc, -cf};
  return {cf, -cf - gc};
}

// The outlet face (p' = 0 on the face, half a cell away): 2 eps_f rho_f d A on the diagonal.
inline double pressure_outlet(double eps_f, double rho_f, double d, double area) {
  return 2.0 * (eps_f * rho_f * d * area);
}

}  // namespace vb::gas::fv
