#pragma once
// Ergun (1952) pressure gradient through a fixed bed of spheres, Chem. Eng. Prog. 48:89:
//   -dp/dz = 150 (1-eps)^2 mu U / (eps^3 d^2) + 1.75 (1-eps) rho U |U| / (eps^3 d),
// U the superficial velocity. This is the frictional part only; the hydrostatic rho g adds on
// top in a vertical bed.
namespace vb::gas {

inline double ergun_pressure_gradient(double superficial_velocity, double eps, double density,
                                      double diameter, double viscosity) {
  const double u = superficial_velocity;
  const double s = 1.0 - eps;
  const double e3 = eps * eps * eps;
  return 150.0 * s * s * viscosity * u / (e3 * diameter * diameter) +
         1.75 * s * density * u * (u < 0 ? -u : u) / (e3 * diameter);
}

}  // namespace vb::gas
