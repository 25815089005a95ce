#pragma once
// Isothermal ideal gas, paper eq. 3: rho_g = p_g M_g / (R T_g).
namespace vb::gas {

inline constexpr double gas_constant = 8.314462618;  // J/(mol K), CODATA 2018 (exact SI value)

struct GasProperties {
  double molar_mass = 0.029;    // kg/mol, air (paper Sec. 2.2)
  double temperature = 293.15;  // K, isothermal (paper Sec. 2.1)
  double viscosity = 1.8e-5;    // Pa s (paper Sec. 2.2)

  // d rho / d p = M/(R T), s^2/m^2: the isothermal compressibility, 1/c^2.
  double compressibility() const { return molar_mass / (gas_constant * temperature); }
};

inline double ideal_gas_density(double pressure, double molar_mass, double temperature) {
  return pressure * molar_mass / (gas_constant * temperature);
}

inline double ideal_gas_density(double pressure, const GasProperties& g) {
  return pressure * g.compressibility();
}

}  // namespace vb::gas
