#pragma once
// Interphase momentum exchange coefficients, all PER UNIT PARTICLE VOLUME (units 1/s * kg/m^3),
// so the drag on one particle is F = V_p beta (u_g - u_p) and the gas receives -F (paper eq. 8;
// eq. 2 sums beta V_p / V_c over the particles of a cell). The slip |u_g - u_p| is the
// interstitial slip and eps is the gas void fraction at the particle. With these definitions a
// packed bed of stationary particles at superficial velocity U = eps u_g gives exactly Ergun's
// pressure gradient (see ergun.hpp).
//
// Every law is written in a form that stays finite when the slip tends to zero (C_D Re and not
// C_D alone), so a particle at rest in a gas at rest gives the Stokes-like limit, not 0/0.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace vb::gas {

enum class DragLaw {
  gidaspow,   // Ding & Gidaspow (1990), paper eqs. 9-11 (Ergun below eps = 0.8, Wen-Yu above)
  wen_yu,     // Wen & Yu (1966): the dilute branch of Gidaspow for every eps
  di_felice,  // Di Felice (1994), Int. J. Multiphase Flow 20:153
  beetstra,   // Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53:489 (lattice-Boltzmann fit)
};

// x^y for x > 0 as exp(y ln x): about a quarter cheaper than std::pow here (glibc's pow carries extra
// precision through its logarithm), and within a few ulp of it where the drag laws use it: the
// relative error is about |y ln x| * 2^-52 + 1 ulp: at most 1e-14 for the powers the laws take
// over eps in [0.3, 1] and Re in [0, 1e3] (GasKernels.PositivePowerMatchesStdPow).
// x = 0 gives 0 for y > 0 and +inf for y < 0, as std::pow.
inline double positive_power(double x, double y) { return std::exp(y * std::log(x)); }

// Particle Reynolds number, paper eq. 11: Re = rho eps d |u_g - u_p| / mu.
inline double particle_reynolds(double eps, double density, double diameter, double slip,
                                double viscosity) {
  return density * eps * diameter * slip / viscosity;
}

// Schiller-Naumann with Newton's 0.44 above Re = 1000, paper eq. 10, returned as C_D * Re so
// that it stays finite at Re = 0 (C_D Re -> 24).
inline double schiller_naumann_cd_re(double re) {
  if (re > 1000.0) return 0.44 * re;
  return 24.0 * (1.0 + 0.15 * (re > 0.0 ? positive_power(re, 0.687) : 0.0));
}

// Dilute branch of paper eq. 9: beta = 3/4 C_D rho |slip| eps^-1.65 / d, with C_D from eq. 10 at
// Re from eq. 11. Rewritten with C_D |slip| rho = C_D Re mu / (eps d).
inline double beta_wen_yu(double eps, double density, double diameter, double slip,
                          double viscosity) {
  const double re = particle_reynolds(eps, density, diameter, slip, viscosity);
  return 0.75 * schiller_naumann_cd_re(re) * viscosity * positive_power(eps, -2.65) /
         (diameter * diameter);
}

// Dense branch of paper eq. 9 (Ergun divided by the solids fraction):
// beta = 150 (1 - eps) mu / (eps d^2) + 1.75 rho |slip| / d.
inline double beta_ergun(double eps, double density, double diameter, double slip,
                         double viscosity) {
  return 150.0 * (1.0 - eps) * viscosity / (eps * diameter * diameter) +
         1.75 * density * slip / diameter;
}

// Paper eq. 9: Ergun for eps <= 0.8, Wen-Yu above (the original, unblended switch).
inline double beta_gidaspow(double eps, double density, double diameter, double slip,
                            double viscosity) {
  return eps <= 0.8 ? beta_ergun(eps, density, diameter, slip, viscosity)
                    : beta_wen_yu(eps, density, diameter, slip, viscosity);
}

// Di Felice (1994): F = 1/2 C_D0 rho (pi d^2/4) eps^2 |slip| slip eps^-chi on one particle, with
// C_D0 = (0.63 + 4.8/sqrt(Re))^2 and chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2), Re from
// eq. 11. Per unit particle volume beta = 3/4 C_D0 rho eps^(2-chi) |slip| / d, and with
// C_D0 Re = (0.63 sqrt(Re) + 4.8)^2: beta = 3/4 (C_D0 Re) mu eps^(1-chi) / d^2.
inline double beta_di_felice(double eps, double density, double diameter, double slip,
                             double viscosity) {
  const double re = particle_reynolds(eps, density, diameter, slip, viscosity);
  const double sre = std::sqrt(re);
  const double cd_re = (0.63 * sre + 4.8) * (0.63 * sre + 4.8);
  const double lg = re > 0.0 ? std::log10(re) : -300.0;
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * (1.5 - lg) * (1.5 - lg));
  return 0.75 * cd_re * viscosity * positive_power(eps, 1.0 - chi) / (diameter * diameter);
}

// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53:489, eq. 12 (monodisperse arrays, fitted
// to lattice-Boltzmann simulations for 0.1 <= phi <= 0.6 and Re <= 1000). With phi = 1 - eps the
// solids fraction and Re = rho eps d |slip| / mu (their Re is based on the superficial slip
// eps |slip|, i.e. eq. 11), the normalised drag F = F_d / (3 pi mu d eps |slip|) is
//   F = 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//     + 0.413 Re / (24 eps^2) * (1/eps + 3 phi eps + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1+4 phi)/2).
// F_d is the drag without the mean-pressure-gradient part (van der Hoef et al. 2005, JFM
// 528:233: total force = F_d / eps), which is exactly V_p beta slip here, so per unit particle
// volume beta = 3 pi mu d eps F / (pi d^3 / 6) = 18 mu eps F / d^2. At Re = 0 the inertial term
// vanishes (its denominator grows without bound), written as Re^a / (Re^a + 10^(3 phi)) to stay
// finite; phi = 0 gives Stokes' 18 mu / d^2.
inline double beta_beetstra(double eps, double density, double diameter, double slip,
                            double viscosity) {
  const double phi = 1.0 - eps;
  const double re = particle_reynolds(eps, density, diameter, slip, viscosity);
  double f = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
  if (re > 0.0) {
    const double a = 0.5 * (1.0 + 4.0 * phi);
    const double ln_re = std::log(re);  // shared by Re^a and Re^-0.343
    const double ra = std::exp(a * ln_re);
    f += 0.413 * re / (24.0 * eps * eps) *
         (1.0 / eps + 3.0 * phi * eps + 8.4 * std::exp(-0.343 * ln_re)) * ra /
         (ra + std::exp(3.0 * std::numbers::ln10 * phi));
  }
  return 18.0 * viscosity * eps * f / (diameter * diameter);
}

inline double drag_beta(DragLaw law, double eps, double density, double diameter, double slip,
                        double viscosity) {
  switch (law) {
    case DragLaw::gidaspow:
      return beta_gidaspow(eps, density, diameter, slip, viscosity);
    case DragLaw::wen_yu:
      return beta_wen_yu(eps, density, diameter, slip, viscosity);
    case DragLaw::di_felice:
      return beta_di_felice(eps, density, diameter, slip, viscosity);
    case DragLaw::beetstra:
      return beta_beetstra(eps, density, diameter, slip, viscosity);
  }
  return 0.0;
}

}  // namespace vb::gas
