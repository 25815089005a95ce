// Unit tests of the DEM physics kernels (components/particles/kernels) and the damping
// calibration, each against a closed form or an independent computation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "components/particles/dem/damping_calibration.hpp"
#include "components/particles/dem/kernels/effective_properties.hpp"
#include "components/particles/dem/kernels/hertz_mindlin.hpp"
#include "components/particles/dem/kernels/rolling_friction.hpp"
#include "components/particles/dem/kernels/time_scales.hpp"
#include "components/particles/dem/kernels/viscous_damping.hpp"
#include "components/particles/dem/material.hpp"

using namespace vb::dem;

namespace {
constexpr double kE = 1e6, kNu = 0.22, kRho = 2500.0, kR = 0.25e-3;

PairCoefficients paper_pair(double mu = 0.35) {
  MaterialTable t;
  Material m;
  m.friction = mu;
  t.add(m);
  t.finalise();
  return t.pair(0, 0);
}
}  // namespace

TEST(DemKernels, EffectiveProperties) {
  // Same material on both sides: E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)).
  EXPECT_DOUBLE_EQ(effective_young(kE, kNu, kE, kNu), kE / (2.0 * (1.0 - kNu * kNu)));
  const double g = kE / (2.0 * (1.0 + kNu));
  EXPECT_DOUBLE_EQ(effective_shear(kE, kNu, kE, kNu), g / (2.0 * (2.0 - kNu)));
  EXPECT_DOUBLE_EQ(effective_radius(kR, kR), kR / 2.0);
  EXPECT_DOUBLE_EQ(effective_mass(2.0, 2.0), 1.0);
}

TEST(DemKernels, DampingRatioFormula) {
  // beta = ln e / sqrt(ln^2 e + pi^2): a linear spring-dashpot with this damping ratio rebounds
  // with exactly e: e = exp(-zeta pi / sqrt(1 - zeta^2)) with zeta = -beta.
  for (double e : {0.1, 0.5, 0.9, 0.99}) {
    const double zeta = -damping_ratio_from_restitution(e);
    EXPECT_NEAR(std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta)), e, 1e-12);
  }
  EXPECT_EQ(damping_ratio_from_restitution(1.0), 0.0);
}

TEST(DemKernels, HertzImpactOdeMatchesElasticTheory) {
  // Undamped: e = 1 and the non-dimensional duration is 2.9432 (5/4)^{2/5} = 3.2180
  // (Johnson 1985, eq. 11.24 with delta_max = (5/4)^{2/5} delta*).
  const HertzImpact h = hertz_impact_for_beta(0.0);
  EXPECT_NEAR(h.restitution, 1.0, 1e-9);
  EXPECT_NEAR(h.duration, 2.9432 * std::pow(1.25, 0.4), 2e-4);
  // Step-size convergence of the calibration integrator at beta(0.9).
  const double b = damping_ratio_from_restitution(0.9);
  EXPECT_NEAR(hertz_impact_for_beta(b, 1e-4).restitution, hertz_impact_for_beta(b, 2e-5).restitution, 1e-7);
}

TEST(DemKernels, TsujiFormulaRealisedRestitutionAndCalibration) {
  // The formula's beta realises 0.90203 for e = 0.9 (0.23 % high: within the 1 % the brief
  // allows, calibrated anyway); the calibrated beta realises 0.9 to 1e-8.
  const double formula = hertz_impact_for_beta(damping_ratio_from_restitution(0.9)).restitution;
  EXPECT_NEAR(formula, 0.90203, 1e-5);
  for (double e : {0.3, 0.7, 0.9, 0.95}) {
    const double beta = calibrated_damping_ratio(e);
    EXPECT_NEAR(hertz_impact_for_beta(beta).restitution, e, 1e-8) << "e = " << e;
  }
}

TEST(DemKernels, HertzNormalForceElastic) {
  // F = 4/3 E* sqrt(R*) delta^{3/2} for a static overlap (no velocity, no history).
  const PairCoefficients c = paper_pair();
  const double es = kE / (2.0 * (1.0 - kNu * kNu));
  const double rs = kR / 2.0, ms = 1e-7, delta = 2e-6;
  Vec3 hist{};
  const ContactForce f = hertz_mindlin({0, 0, 1}, delta, rs, ms, {0, 0, 0}, hist, c, 1e-6);
  EXPECT_NEAR(f.force.z, 4.0 / 3.0 * es * std::sqrt(rs) * std::pow(delta, 1.5), 1e-15);
  EXPECT_EQ(f.force.x, 0.0);
  EXPECT_TRUE(is_zero(hist));
}

TEST(DemKernels, HertzDampingAndNoAttraction) {
  const PairCoefficients c = paper_pair();
  const double es = kE / (2.0 * (1.0 - kNu * kNu));
  const double rs = kR, ms = 1e-7, delta = 1e-6;
  const double beta = calibrated_damping_ratio(0.9);
  const double gamma = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * es * std::sqrt(rs * delta) * ms);
  Vec3 hist{};
  // Approaching at 0.1 m/s (v_rel . n = -0.1): elastic + gamma * 0.1.
  ContactForce f = hertz_mindlin({0, 0, 1}, delta, rs, ms, {0, 0, -0.1}, hist, c, 1e-6);
  EXPECT_NEAR(f.force.z, 4.0 / 3.0 * es * std::sqrt(rs * delta) * delta + gamma * 0.1, 1e-14);
  // Separating fast at a tiny overlap: the damping would pull; the force is clamped at zero.
  f = hertz_mindlin({0, 0, 1}, 1e-12, rs, ms, {0, 0, 10.0}, hist, c, 1e-6);
  EXPECT_EQ(f.force.z, 0.0);
  EXPECT_EQ(f.normal, 0.0);
}

TEST(DemKernels, MindlinSpringIncrementAndCoulombCap) {
  const PairCoefficients c = paper_pair();
  const double gs = kE / (2.0 * (1.0 + kNu)) / (2.0 * (2.0 - kNu));
  const double rs = kR, ms = 1e-7, delta = 4e-6, dt = 1e-6;
  const Vec3 n{0, 0, 1};
  // Pure tangential displacement, no tangential velocity: F_t = -8 G* sqrt(R* delta) xi.
  Vec3 hist{1e-8, 0, 0};
  ContactForce f = hertz_mindlin(n, delta, rs, ms, {0, 0, 0}, hist, c, dt);
  EXPECT_NEAR(f.tangential.x, -8.0 * gs * std::sqrt(rs * delta) * 1e-8, 1e-16);
  EXPECT_DOUBLE_EQ(hist.x, 1e-8);
  // A sliding velocity adds v_t dt to the history.
  hist = {0, 0, 0};
  hertz_mindlin(n, delta, rs, ms, {1e-3, 0, 0}, hist, c, dt);
  EXPECT_DOUBLE_EQ(hist.x, 1e-3 * dt);
  // A large history is capped at mu |F_n| and the spring truncated to match.
  hist = {1e-5, 0, 0};
  f = hertz_mindlin(n, delta, rs, ms, {0, 0, 0}, hist, c, dt);
  EXPECT_NEAR(std::abs(f.tangential.x), 0.35 * f.normal, 1e-15);
  EXPECT_NEAR(-8.0 * gs * std::sqrt(rs * delta) * hist.x, f.tangential.x, 1e-15);
}

TEST(DemKernels, HistoryRotatedOntoTangentPlaneKeepsLength) {
  const double th = 1e-3;  // the normal tilted by 1 mrad
  const Vec3 n{std::sin(th), 0, std::cos(th)};
  const Vec3 xi{2e-7, 1e-7, 0};
  const Vec3 r = rotate_onto_tangent_plane(xi, n);
  EXPECT_NEAR(dot(r, n), 0.0, 1e-22);
  EXPECT_NEAR(std::sqrt(norm2(r)), std::sqrt(norm2(xi)), 1e-21);
  // A large tilt takes the exact branch.
  const Vec3 n2{std::sin(0.5), 0, std::cos(0.5)};
  const Vec3 r2 = rotate_onto_tangent_plane(xi, n2);
  EXPECT_NEAR(dot(r2, n2), 0.0, 1e-22);
  EXPECT_NEAR(std::sqrt(norm2(r2)), std::sqrt(norm2(xi)), 1e-20);
}

TEST(DemKernels, RollingResistanceOpposesRelativeSpin) {
  const Vec3 m = rolling_resistance_torque({0, 3.0, 0}, 1e-4, 2.0, 0.1);
  EXPECT_DOUBLE_EQ(m.y, -0.1 * 1e-4 * 2.0);
  EXPECT_TRUE(is_zero(rolling_resistance_torque({0, 0, 0}, 1e-4, 2.0, 0.1)));
  EXPECT_TRUE(is_zero(rolling_resistance_torque({0, 1, 0}, 1e-4, 2.0, 0.0)));
}

TEST(DemKernels, TimeScales) {
  // T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
  const double g = kE / (2.0 * (1.0 + kNu));
  const double tr = rayleigh_time(kR, kRho, g, kNu);
  EXPECT_NEAR(tr, std::numbers::pi * kR * std::sqrt(kRho / g) / (0.1631 * kNu + 0.8766), 1e-18);
  EXPECT_NEAR(tr, 6.72e-5, 0.01e-5);
  // Two paper spheres at 0.1 m/s: about 207 microseconds.
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3);
  const double tc = hertz_contact_duration(m / 2, kR / 2, kE / (2.0 * (1.0 - kNu * kNu)), 0.1);
  EXPECT_NEAR(tc, 2.07e-4, 0.01e-4);
}

namespace vb::dem {
namespace {

// The two tangential dashpots against their published formulas, written out by hand here:
// MFiX (the reference case files, Guo et al. 2024): eta_t = sqrt(5) |ln e| / sqrt(pi^2 + ln^2 e)
// * sqrt(k_t (2/7) m*); Tsuji et al. (1992) as in LIGGGHTS: gamma_t = 2 sqrt(5/6) |beta| sqrt(k_t m*).
TEST(DemKernels, TangentialDampingFormsFollowTheirPublishedFormulas) {
  const double e_t = 0.3, g_star = 2.1e5, r_star = 1.25e-4, delta = 2.0e-6, m_star = 8.2e-8;
  const double k_t = 8.0 * g_star * std::sqrt(r_star * delta);
  const double beta_abs = std::abs(std::log(e_t)) / std::sqrt(std::numbers::pi * std::numbers::pi + std::log(e_t) * std::log(e_t));
  const double mfix = std::sqrt(5.0) * beta_abs * std::sqrt(k_t * 2.0 / 7.0 * m_star);
  const double tsuji = 2.0 * std::sqrt(5.0 / 6.0) * beta_abs * std::sqrt(k_t * m_star);
  const double beta = damping_ratio_from_restitution(e_t);
  auto gamma = [&](TangentialDamping form) {
    return tangential_damping_prefactor(beta, 8.0 * g_star, form) * std::sqrt(m_star * std::sqrt(r_star * delta));
  };
  EXPECT_NEAR(gamma(TangentialDamping::two_sevenths_mass), mfix, 1e-13 * mfix);
  EXPECT_NEAR(gamma(TangentialDamping::effective_mass), tsuji, 1e-13 * tsuji);
  EXPECT_NEAR(gamma(TangentialDamping::effective_mass) / gamma(TangentialDamping::two_sevenths_mass), std::sqrt(7.0 / 3.0), 1e-13);
}

}  // namespace
}  // namespace vb::dem
