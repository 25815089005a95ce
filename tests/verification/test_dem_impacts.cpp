// Verification of single DEM impacts against closed-form contact mechanics:
//  a. head-on restitution and Hertz contact duration (Johnson 1985, "Contact Mechanics", §11.4),
//  b. oblique impacts: the Coulomb sliding limit and the sticking regime (Maw, Barber & Fawcett
//     1976, Wear 38:101; rigid-body limits as in Brach 1991, "Mechanical Impact Dynamics"),
//  c. a sphere sliding on a plate ends rolling at 5/7 of its initial speed (rigid-body mechanics:
//     angular momentum about the contact point is conserved, e.g. Goldstein §5 exercises).
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <numbers>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/damping_calibration.hpp"
#include "components/particles/dem/kernels/time_scales.hpp"
#include "components/particles/dem/kernels/viscous_damping.hpp"
#include "components/particles/dem/scene.hpp"

using namespace vb;
using namespace vb::dem;

namespace {

constexpr double kR = 0.25e-3, kRho = 2500.0, kE = 1e6, kNu = 0.22, kMu = 0.35;

MaterialTable paper_materials(double mu = kMu) {
  Material m;  // docs/CASE.md: E = 1e6, nu = 0.22, e_n = e_t = 0.9, mu = 0.35, rho = 2500
  m.friction = mu;
  MaterialTable t;
  t.add(m);
  return t;
}

DemSettings box_settings(double half = 0.01) {
  DemSettings s;
  s.dt = 1e-6;
  s.domain_lo = {-half, -half, -half};
  s.domain_hi = {half, half, half};
  s.threads = 1;
  return s;
}

double e_star() { return kE / (2.0 * (1.0 - kNu * kNu)); }

struct ImpactResult {
  double duration = 0.0;  // s, steps in contact x dt
  ParticleSet after;
};

// Steps until a contact has started and ended; `pairs` selects particle or wall contacts.
ImpactResult run_impact(DemSolver& dem, ParticleSet ps, bool pairs) {
  dem.initialise(ps, 0.0);
  long in_contact = 0;
  bool started = false;
  for (int s = 0; s < 100000; ++s) {
    dem.step();
    const DemStats st = dem.stats();
    const bool c = (pairs ? st.pair_contacts : st.wall_contacts) > 0;
    if (c) started = true, ++in_contact;
    if (started && !c) break;
  }
  dem.copy_to(ps);
  return {double(in_contact) * dem.settings().dt, ps};
}

}  // namespace

// a. Head-on, particle-particle, 0.1 m/s relative, paper parameters, dt = 1e-6.
TEST(DemVerification, HeadOnRestitutionParticleParticle) {
  DemSolver dem(box_settings(), paper_materials());
  dem.set_gravity(constant_gravity({0, 0, 0}));
  ParticleSet ps;
  add_sphere(ps, {-kR - 1e-6, 0, 0}, kR, kRho, {0.05, 0, 0});
  add_sphere(ps, {kR + 1e-6, 0, 0}, kR, kRho, {-0.05, 0, 0});
  const ImpactResult r = run_impact(dem, ps, true);
  const double e = (r.after.velocity[1].x() - r.after.velocity[0].x()) / 0.1;
  const double m = sphere_mass(kR, kRho);
  const double tc = hertz_contact_duration(m / 2, kR / 2, e_star(), 0.1);
  RecordProperty("restitution", std::to_string(e));
  RecordProperty("duration_over_hertz", std::to_string(r.duration / tc));
  EXPECT_NEAR(e, 0.9, 0.009);
  EXPECT_NEAR(r.duration / tc, 1.0, 0.03);
  // Head-on: no tangential motion or spin appears.
  EXPECT_EQ(r.after.velocity[0].y(), 0.0);
  EXPECT_EQ(r.after.angular_velocity[0].norm(), 0.0);
  std::printf("[ figures  ] particle-particle: e = %.5f, t_contact / t_Hertz = %.4f\n", e, r.duration / tc);
}

// a. Head-on, particle-wall, 0.1 m/s.
TEST(DemVerification, HeadOnRestitutionParticleWall) {
  DemSolver dem(box_settings(), paper_materials());
  dem.set_gravity(constant_gravity({0, 0, 0}));
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor"));
  ParticleSet ps;
  add_sphere(ps, {0, 0, kR + 1e-6}, kR, kRho, {0, 0, -0.1});
  const ImpactResult r = run_impact(dem, ps, false);
  const double e = r.after.velocity[0].z() / 0.1;
  const double tc = hertz_contact_duration(sphere_mass(kR, kRho), kR, e_star(), 0.1);
  EXPECT_NEAR(e, 0.9, 0.009);
  EXPECT_NEAR(r.duration / tc, 1.0, 0.03);
  std::printf("[ figures  ] particle-wall: e = %.5f, t_contact / t_Hertz = %.4f\n", e, r.duration / tc);
}

// b. Oblique impacts on a wall at v_n = 0.1 m/s and incidence angles from 5 to 85 degrees.
// Limits (rigid-body impulse balance for a solid sphere): the contact point's tangential velocity
// u = v_t - R w_y changes by 7/2 of the centre's change, so friction can stop it only if
// u0 <= 7/2 mu (1 + e) v_n (tan(theta) = 2.33, theta = 66.8 deg); beyond that the sphere slides
// throughout and the tangential impulse is exactly mu times the normal one: dv_t = mu dv_n, and
// R dw = 5/2 dv_t always. Below it the contact sticks and the rebound is set by the tangential
// oscillation of the Mindlin spring against the impact duration (Maw, Barber & Fawcett 1976:
// "the sign of the angle of reflexion" depends on that ratio; for a solid sphere with
// k_t/k_n = 2(1-nu)/(2-nu) the spring turns about 1.75 half-periods at small angles, so u'/u is
// near cos(1.75 pi) = +0.7 there, and the contact point reverses only at intermediate angles,
// about 45-60 deg). The whole curve is compared with an independent fine-step integration of
// the same contact law for one sphere on a half-space.
namespace {
struct Rebound {
  double dvt_over_mu_dvn, u_ratio;
};
// The impact as two coupled one-degree-of-freedom problems: normal Hertz with damping (force
// clamped >= 0) and the contact point's tangential motion m/3.5 du/dt = F_t with the Mindlin
// spring, its damping and the Coulomb cut-off, integrated by semi-implicit Euler at 1 ns.
Rebound reference_oblique(double vn0, double vt0) {
  const double m = sphere_mass(kR, kRho), es = e_star();
  const double g = kE / (2.0 * (1.0 + kNu)), gs = g / (2.0 * (2.0 - kNu));
  const double bn = calibrated_damping_ratio(0.9), bt = damping_ratio_from_restitution(0.9);
  const double h = 1e-9;
  double delta = 0.0, ddelta = vn0, xi = 0.0, u = vt0, vt = vt0;
  double t = 0.0;
  do {
    const double a = std::sqrt(kR * std::max(delta, 0.0));
    const double gn = -2.0 * std::sqrt(5.0 / 6.0) * bn * std::sqrt(2.0 * es * a * m);
    const double gt = -2.0 * std::sqrt(5.0 / 6.0) * bt * std::sqrt(8.0 * gs * a * m);
    const double fn = std::max(0.0, 4.0 / 3.0 * es * a * delta + gn * ddelta);
    xi += u * h;
    double ft = -8.0 * gs * a * xi - gt * u;
    if (std::abs(ft) > kMu * fn) {
      ft = std::copysign(kMu * fn, ft);
      xi = -ft / (8.0 * gs * a);
    }
    ddelta -= fn / m * h;
    delta += ddelta * h;
    u += 3.5 * ft / m * h;
    vt += ft / m * h;
    t += h;
  } while (delta > 0.0 || t < 1e-6);
  const double dvn = vn0 - ddelta;  // ddelta < 0 at exit
  return {(vt0 - vt) / (kMu * dvn), u / vt0};
}
}  // namespace

TEST(DemVerification, ObliqueImpactsSlidingLimitAndSticking) {
  const double vn = 0.1;
  for (double deg : {5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 80.0, 85.0}) {
    DemSolver dem(box_settings(), paper_materials());
    dem.set_gravity(constant_gravity({0, 0, 0}));
    dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor"));
    const double vt = vn * std::tan(deg * std::numbers::pi / 180.0);
    ParticleSet ps;
    add_sphere(ps, {0, 0, kR + 1e-7}, kR, kRho, {vt, 0, -vn});
    const ImpactResult r = run_impact(dem, ps, false);
    const Eigen::Vector3d& v = r.after.velocity[0];
    const Eigen::Vector3d& w = r.after.angular_velocity[0];
    const double dvn = v.z() + vn;              // (1 + e) v_n
    const double dvt = vt - v.x();              // loss of the centre's tangential velocity
    const double u_ratio = (v.x() - kR * w.y()) / vt;  // contact point: v + w x (-R z)
    const Rebound ref = reference_oblique(vn, vt);
    std::printf("[ figures  ] %4.0f deg: dv_t/(mu dv_n) = %.4f (ref %.4f), u'/u = %+.4f (ref %+.4f)\n", deg,
                dvt / (kMu * dvn), ref.dvt_over_mu_dvn, u_ratio, ref.u_ratio);
    EXPECT_NEAR(kR * w.y(), 2.5 * dvt, 1e-9 * vn) << deg;  // torque = R x F_t, always
    EXPECT_NEAR(dvt / (kMu * dvn), ref.dvt_over_mu_dvn, 0.01) << deg;
    EXPECT_NEAR(u_ratio, ref.u_ratio, 0.01) << deg;
    if (deg >= 75.0) {
      EXPECT_NEAR(dvt / (kMu * dvn), 1.0, 0.01) << deg;  // gross sliding
    }
    if (deg <= 10.0) {
      EXPECT_LT(dvt, 0.5 * kMu * dvn) << deg;  // sticking
    }
  }
}

// c. A sphere launched sliding (v0 = 0.1 m/s, no spin) on a flat plate under gravity ends
// rolling at 5/7 v0 (no rolling friction).
TEST(DemVerification, SlidingSphereEndsRollingAtFiveSevenths) {
  const double v0 = 0.1, g = 9.81;
  DemSolver dem(box_settings(), paper_materials());
  dem.set_gravity(constant_gravity({0, 0, -g}));
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "plate"));
  // Start at the static overlap, m g = 4/3 E* sqrt(R) delta^{3/2}, to avoid a normal bounce.
  const double m = sphere_mass(kR, kRho);
  const double delta = std::pow(m * g / (4.0 / 3.0 * e_star() * std::sqrt(kR)), 2.0 / 3.0);
  ParticleSet ps;
  add_sphere(ps, {-0.005, 0, kR - delta}, kR, kRho, {v0, 0, 0});
  dem.initialise(ps, 0.0);
  // Sliding lasts 2 v0 / (7 mu g) = 8.3 ms; run 20 ms and average the last 5 ms (the Mindlin
  // spring leaves a small, damped tangential oscillation after sticking).
  double sum = 0.0;
  int n = 0;
  for (int s = 0; s < 20000; ++s) {
    dem.step();
    if (s >= 15000) {
      dem.copy_to(ps);
      sum += ps.velocity[0].x();
      ++n;
    }
  }
  dem.copy_to(ps);
  const double v_end = sum / n;
  std::printf("[ figures  ] rolling: v_end / v0 = %.5f (5/7 = %.5f), omega R / v = %.5f\n", v_end / v0, 5.0 / 7.0,
              ps.angular_velocity[0].y() * kR / ps.velocity[0].x());
  EXPECT_NEAR(v_end / v0, 5.0 / 7.0, 0.01 * 5.0 / 7.0);
  EXPECT_NEAR(ps.angular_velocity[0].y() * kR / ps.velocity[0].x(), 1.0, 0.01);  // rolling
}

// Rolling resistance (constant directional torque, rolling_friction.hpp) through the solver: a
// sphere rolling on a plate feels M = mu_r R m g; with the rolling constraint v = R w,
// m dv/dt = F_t and I dw/dt = -R F_t - M give dv/dt = -M / (I/R + m R) = -mu_r g / 1.4.
TEST(DemVerification, RollingFrictionDeceleratesARollingSphere) {
  const double v0 = 0.1, g = 9.81, mu_r = 0.05;
  Material m;
  m.rolling_friction = mu_r;
  MaterialTable mats;
  mats.add(m);
  DemSolver dem(box_settings(), std::move(mats));
  dem.set_gravity(constant_gravity({0, 0, -g}));
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "plate"));
  const double mass = sphere_mass(kR, kRho);
  const double delta = std::pow(mass * g / (4.0 / 3.0 * e_star() * std::sqrt(kR)), 2.0 / 3.0);
  ParticleSet ps;
  add_sphere(ps, {-0.005, 0, kR - delta}, kR, kRho, {v0, 0, 0}, {0, v0 / kR, 0});
  dem.initialise(ps, 0.0);
  // Least-squares slope of v(t) over 2-12 ms.
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  for (int s = 0; s < 12000; ++s) {
    dem.step();
    if (s >= 2000 && s % 10 == 0) {
      dem.copy_to(ps);
      const double t = dem.time(), v = ps.velocity[0].x();
      st += t, sv += v, stt += t * t, stv += t * v, ++n;
    }
  }
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  std::printf("[ figures  ] rolling friction: dv/dt = %.4f m/s^2 (theory %.4f)\n", slope, -mu_r * g / 1.4);
  EXPECT_NEAR(slope / (-mu_r * g / 1.4), 1.0, 0.02);
}

// Two materials: the pair's E* mixes both moduli (Johnson 1985, eq. 4.22), the restitution a
// pair override sets; this goes through the contact kernel's per-pair coefficient path. The
// duration is compared with the damped Hertz impact (damping lengthens it: by 1.1 % at e = 0.9,
// 3.8 % at e = 0.7), t_Hertz x tau(beta) / tau(0) from the non-dimensional impact ODE.
TEST(DemVerification, MixedMaterialsFollowTheirPairCoefficients) {
  for (double e_pair : {0.9, 0.7}) {
    MaterialTable mats;
    Material soft, stiff;
    stiff.young = 5e6;
    mats.add(soft);
    mats.add(stiff);
    if (e_pair != 0.9) mats.set_pair(0, 1, {e_pair, 0.9, kMu, 0.0});
    DemSolver dem(box_settings(), std::move(mats));
    dem.set_gravity(constant_gravity({0, 0, 0}));
    ParticleSet ps;
    add_sphere(ps, {-kR - 1e-6, 0, 0}, kR, kRho, {0.05, 0, 0}, Eigen::Vector3d::Zero(), ParticleKind::free, 0);
    add_sphere(ps, {kR + 1e-6, 0, 0}, kR, kRho, {-0.05, 0, 0}, Eigen::Vector3d::Zero(), ParticleKind::free, 1);
    const ImpactResult r = run_impact(dem, ps, true);
    const double e = (r.after.velocity[1].x() - r.after.velocity[0].x()) / 0.1;
    const double es = 1.0 / ((1.0 - kNu * kNu) / kE + (1.0 - kNu * kNu) / 5e6);
    const double m = sphere_mass(kR, kRho);
    const double tc = hertz_contact_duration(m / 2, kR / 2, es, 0.1) *
                      hertz_impact_for_beta(calibrated_damping_ratio(e_pair)).duration / hertz_impact_for_beta(0.0).duration;
    std::printf("[ figures  ] E = 1e6 against 5e6, e_pair %.1f: e = %.5f, t_contact / t_damped Hertz = %.4f\n", e_pair,
                e, r.duration / tc);
    EXPECT_NEAR(e, e_pair, 0.01 * e_pair);
    EXPECT_NEAR(r.duration / tc, 1.0, 0.01);
  }
}
