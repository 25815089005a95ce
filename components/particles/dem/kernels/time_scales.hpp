#pragma once
// Time scales that bound the DEM step.
#include <cmath>
#include <numbers>

namespace vb::dem {

// Rayleigh wave time for a sphere of radius r (Ning & Thornton; e.g. Li, Xu & Thornton 2005,
// Powder Technol. 160:219): T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766).
inline double rayleigh_time(double radius, double density, double shear_modulus, double nu) {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * nu + 0.8766);
}

// Duration of an elastic Hertz impact at approach speed v (Johnson 1985, eq. 11.24):
// t_c = 2.87 (m*^2 / (R* E*^2 v))^{1/5}.
inline double hertz_contact_duration(double m_eff, double r_eff, double e_eff, double speed) {
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * speed), 0.2);
}

}  // namespace vb::dem
