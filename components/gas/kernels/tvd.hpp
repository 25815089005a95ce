#pragma once
// Limited face values for convection by deferred correction. With C the upwind cell, U the
// one further upstream and D the downstream cell,
//   r = (phi_C - phi_U) / (phi_D - phi_C),   phi_f = phi_C + psi(r) (phi_D - phi_C) / 2
// (Sweby 1984, SIAM J. Numer. Anal. 21:995; Waterson & Deconinck 2007, J. Comput. Phys.
// 224:182). psi = 0 is first-order upwind; psi(1) = 1 for every higher-order limiter, which
// makes the face value exact for linear data on a uniform grid.
#include <algorithm>
#include <cmath>

namespace vb::gas {

enum class ConvectionScheme { upwind, van_leer, smart, minmod };

// SMART (Gaskell & Lau 1988, Int. J. Numer. Meth. Fluids 8:617) is defined in normalised
// variables: phi~_f = 3 phi~_C (0 < phi~_C < 1/6), 3/8 + 3/4 phi~_C (< 5/6), 1 (< 1), phi~_C
// otherwise. With phi~_C = r/(1+r) that is psi = max(0, min(4r, 3/4 + r/4, 2)); the middle
// branch is QUICK. It satisfies the convection boundedness criterion (phi~_C <= phi~_f <= 1).
inline double limiter(ConvectionScheme s, double r) {
  switch (s) {
    case ConvectionScheme::upwind:
      return 0.0;
    case ConvectionScheme::van_leer:
      return (r + std::fabs(r)) / (1.0 + std::fabs(r));
    case ConvectionScheme::smart:
      return std::max(0.0, std::min({4.0 * r, 0.75 + 0.25 * r, 2.0}));
    case ConvectionScheme::minmod:
      return std::max(0.0, std::min(r, 1.0));
  }
  return 0.0;
}

// The limited face value. A flat downstream difference gives the upwind value (psi is finite
// for every limiter here, so psi * 0 = 0 whatever r is).
inline double limited_face_value(ConvectionScheme s, double phi_u, double phi_c, double phi_d) {
  const double dd = phi_d - phi_c;
  if (s == ConvectionScheme::upwind || dd == 0.0) return phi_c;
  const double r = (phi_c - phi_u) / dd;
  return phi_c + 0.5 * limiter(s, r) * dd;
}

}  // namespace vb::gas
