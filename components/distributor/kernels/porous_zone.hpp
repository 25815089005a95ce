#pragma once
// The physics of distributor/porous (components/distributor/porous.cpp): a layer that the gas sees
// as a fixed (or rigidly moving) bed of spheres of voidage eps_d and diameter d_p, with no
// particles. Pure functions, tested alone (tests/unit/test_porous_zone.cpp).
//
// Void fraction of a gas cell whose z-range is covered by the zone over a fraction c:
//   eps = max(eps_min, eps_particles - c (1 - eps_d)),                                  (P1)
// the zone's solid added to the solid the coupling deposited from the particles.
//
// Momentum exchange on a velocity face, per unit volume, covered over the fraction c of its
// control volume; the gas receives S - K u with u the interstitial velocity on the face (the
// convention of coupling/drag_coupling.hpp):
//   K = c r^2 (1 - eps_d) beta(eps_d, r |u - v|),  S = K v_a,  r = eps_f / eps_d,       (P2)
// beta the drag law per unit particle volume (coupling/kernels/drag.hpp, as the coupling uses
// it), v the zone's velocity and eps_f the void fraction the gas solver gives the face (the
// mean of its two cells). Inside the zone eps_f = eps_d, r = 1, and (P2) is the exchange of a bed
// of particles at rest relative to v; with Gidaspow's dense branch (eps_d <= 0.8) the momentum
// balance of a steady 1-D flow, -eps_d dp/dz = K (u - v), then gives Ergun's equation (Ergun
// 1952, Chem. Eng. Prog. 48:89) at the superficial slip U_r = eps_d (u - v):
//   -dp/dz = 150 (1 - eps_d)^2 mu U_r / (eps_d^3 d_p^2) + 1.75 (1 - eps_d) rho U_r |U_r| / (eps_d^3 d_p).  (E)
// On the faces at the zone's edges the gas solver's face void fraction eps_f mixes the zone's with
// its neighbour's, and the interstitial velocity there is U / eps_f, not U / eps_d. The factor r
// writes (P2) in the superficial slip eps_f |u - v|, which is continuous across the edge, so that
// K (u - v) = c eps_f (-dp/dz of (E)) on every face: the face's pressure difference is c h times
// Ergun's gradient, and the drop over the zone is Ergun's gradient times the zone's height, however
// the zone's edges cut the cells. (Without r, a 30 mm zone whose edges cut cells in half on a 2 mm
// grid, eps_d = 0.4, loses 6 % of its pressure drop.)
#include <algorithm>

#include "components/coupling/kernels/drag.hpp"

namespace vb::distributor {

// Fraction of [a, b] (a < b) inside [lo, hi]: 0 ... 1.
inline double covered_fraction(double a, double b, double lo, double hi) {
  const double overlap = std::min(b, hi) - std::max(a, lo);
  return overlap > 0.0 ? std::min(1.0, overlap / (b - a)) : 0.0;
}

// (P1).
inline double zone_void_fraction(double eps_particles, double covered, double voidage, double minimum) {
  return std::max(minimum, eps_particles - covered * (1.0 - voidage));
}

// K of (P2) for a face covered over the fraction `covered`, kg/(m^3 s). `slip` = |u - v| at the
// face (interstitial, m/s), `face_void_fraction` = eps_f.
inline double zone_exchange_coefficient(gas::DragLaw law, double covered, double voidage, double diameter,
                                        double face_void_fraction, double density, double viscosity,
                                        double slip) {
  if (covered <= 0.0) return 0.0;
  const double r = face_void_fraction / voidage;
  return covered * r * r * (1.0 - voidage) * gas::drag_beta(law, voidage, density, diameter, r * slip, viscosity);
}

// The zone of a packing: voidage = 1 - (solid volume) / (zone volume) and the Sauter mean
// diameter d_32 = sum d^3 / sum d^2, the diameter of the spheres with the packing's specific
// surface (the d of Ergun's equation for a mixture of sizes).
struct PackingZone {
  double voidage = 1.0;
  double sauter_diameter = 0.0;  // m
};

template <class Diameters>
PackingZone packing_zone(const Diameters& d, double zone_volume) {
  double s2 = 0.0, s3 = 0.0;
  for (double x : d) {
    s2 += x * x;
    s3 += x * x * x;
  }
  // pi/6 sum d^3 is the solid volume.
  constexpr double kPiOver6 = 0.52359877559829887;
  return {1.0 - kPiOver6 * s3 / zone_volume, s2 > 0.0 ? s3 / s2 : 0.0};
}

}  // namespace vb::distributor
