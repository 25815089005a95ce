#pragma once
// Effective (reduced) properties of a contacting pair, Hertz theory (Johnson 1985, "Contact
// Mechanics", §4.2 and §7.1 for the tangential modulus; Mindlin 1949).
namespace vb::dem {

// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
inline double effective_young(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}

// Shear modulus of one material, G = E / (2 (1 + nu)).
inline double shear_modulus(double young, double nu) { return young / (2.0 * (1.0 + nu)); }

// 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 = 2 (2 - nu1)(1 + nu1)/E1 + 2 (2 - nu2)(1 + nu2)/E2.
inline double effective_shear(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((2.0 - nu1) / shear_modulus(e1, nu1) + (2.0 - nu2) / shear_modulus(e2, nu2));
}

// R* = R1 R2 / (R1 + R2); a plane wall is R2 -> infinity, i.e. R* = R1.
inline double effective_radius(double r1, double r2) { return r1 * r2 / (r1 + r2); }

// m* = m1 m2 / (m1 + m2); a wall (infinite mass) gives m* = m1.
inline double effective_mass(double m1, double m2) { return m1 * m2 / (m1 + m2); }

}  // namespace vb::dem
