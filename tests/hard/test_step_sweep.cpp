// Hard case 1 (issue 6): the DEM step swept from small up to and past the stability limit, for
// head-on impacts particle-particle and particle-wall at 0.1 m/s with the paper's glass beads.
//
// Reference: the configured coefficient of restitution e_n = 0.9 (docs/CASE.md). The damping is
// calibrated so that the continuous damped Hertz impact realises exactly this e (the impact ODE
// of damping_calibration.hpp solved to |de| < 1e-9, Tsuji-form damping), so every deviation of
// the measured rebound is the time integration's error. t_c is the elastic Hertz duration at the
// impact speed (Johnson 1985, eq. 11.24); T_R the Rayleigh time (time_scales.hpp) the set-up
// check compares dt with.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "components/particles/dem/kernels/effective_properties.hpp"
#include "components/particles/dem/kernels/time_scales.hpp"
#include "framework/core/errors.hpp"
#include "tests/hard/hard_scene.hpp"

using namespace vb;
using namespace vb::dem;

namespace {

constexpr double kR = 0.25e-3, kV = 0.1, kE = 0.9;

double e_star() { return 1e6 / (2.0 * (1.0 - 0.22 * 0.22)); }

// The three ways to run one step size.
enum class Check { by_default, allow_large_dt, none };

struct Outcome {
  std::string refused;           // by the default set-up check (empty: accepted)
  std::string refused_allowed;   // by the set-up check with allow_large_dt
  double restitution = NAN;      // of the bare integration (set-up check skipped)
  std::string stopped;           // the bare run's RunError, if it stopped
  double accepted_restitution = NAN;  // with the default check or with allow_large_dt, if accepted
};

// One head-on impact at dt; `wall` picks particle-wall over particle-particle. Returns the
// restitution, or throws the set-up's or the run's RunError.
double impact(double dt, bool wall, Check check) {
  DemSettings s;
  s.dt = dt;
  s.domain_lo = {-0.01, -0.01, -0.01};
  s.domain_hi = {0.01, 0.01, 0.01};
  s.threads = 1;
  s.allow_large_dt = check == Check::allow_large_dt;
  s.check_time_step = check != Check::none;
  s.characteristic_speed = kV;
  DemSolver dem(s, hard::paper_glass());
  dem.set_gravity(constant_gravity({0, 0, 0}));
  ParticleSet ps;
  if (wall) {
    dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor"));
    add_sphere(ps, {0, 0, kR + 1e-6}, kR, hard::kRho, {0, 0, -kV});
  } else {
    add_sphere(ps, {-kR - 1e-6, 0, 0}, kR, hard::kRho, {0.5 * kV, 0, 0});
    add_sphere(ps, {kR + 1e-6, 0, 0}, kR, hard::kRho, {-0.5 * kV, 0, 0});
  }
  dem.initialise(ps, 0.0);
  bool started = false;
  for (int k = 0; k < 200000; ++k) {
    dem.step();
    const DemStats st = dem.stats();
    const bool c = (wall ? st.wall_contacts : st.pair_contacts) > 0;
    started = started || c;
    if (started && !c) break;
  }
  dem.copy_to(ps);
  return wall ? ps.velocity[0].z() / kV : (ps.velocity[1].x() - ps.velocity[0].x()) / kV;
}

Outcome outcome(double dt, bool wall) {
  Outcome o;
  try {
    o.accepted_restitution = impact(dt, wall, Check::by_default);
  } catch (const RunError& e) {
    o.refused = e.what();
    try {
      o.accepted_restitution = impact(dt, wall, Check::allow_large_dt);
    } catch (const RunError& e2) {
      o.refused_allowed = e2.what();
    }
  }
  try {
    o.restitution = impact(dt, wall, Check::none);
  } catch (const RunError& e) {
    o.stopped = e.what();
  }
  return o;
}

struct Sweep {
  std::vector<double> ratio;  // dt / t_c
  std::vector<Outcome> out;
  double t_c = 0.0, t_r = 0.0, t_c_check = 0.0;  // t_c_check: the set-up check's (smallest) t_c
  // The smallest dt/t_c whose bare |e - e_n| / e_n exceeds tol (NaN if none).
  double above(double tol) const {
    for (std::size_t k = 0; k < ratio.size(); ++k)
      if (!(std::abs(out[k].restitution - kE) <= tol * kE)) return ratio[k];
    return NAN;
  }
};

Sweep sweep(bool wall) {
  Sweep s;
  const double m = sphere_mass(kR, hard::kRho);
  s.t_c = wall ? hertz_contact_duration(m, kR, e_star(), kV) : hertz_contact_duration(0.5 * m, 0.5 * kR, e_star(), kV);
  s.t_c_check = hertz_contact_duration(0.5 * m, 0.5 * kR, e_star(), kV);  // pairs are the shorter contacts
  s.t_r = rayleigh_time(kR, hard::kRho, shear_modulus(1e6, 0.22), 0.22);
  spdlog::set_level(spdlog::level::err);  // the dt > 0.2 T_R warnings are expected here
  for (double r : {0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0}) {
    s.ratio.push_back(r);
    s.out.push_back(outcome(r * s.t_c, wall));
  }
  spdlog::set_level(spdlog::level::info);
  std::printf("[ figures  ] %s, v = %.2f m/s: t_c = %.4g s, T_R = %.4g s (T_R / t_c = %.3f)\n",
              wall ? "particle-wall" : "particle-particle", kV, s.t_c, s.t_r, s.t_r / s.t_c);
  for (std::size_t k = 0; k < s.ratio.size(); ++k) {
    const Outcome& o = s.out[k];
    const char* verdict = o.refused.empty() ? "accepted" : o.refused_allowed.empty() ? "needs allow_large_dt" : "refused";
    std::printf("[ figures  ]   dt/t_c = %5.3f (dt/T_R = %5.3f): %-20s bare e = %9.5f (error %+9.2f %%)%s%s\n",
                s.ratio[k], s.ratio[k] * s.t_c / s.t_r, verdict, o.restitution, 100.0 * (o.restitution - kE) / kE,
                o.stopped.empty() ? "" : "; stopped: ", o.stopped.substr(0, 90).c_str());
  }
  std::printf("[ figures  ]   bare error > 1 %% from dt/t_c = %.3g, > 5 %% from %.3g, > 20 %% from %.3g\n", s.above(0.01),
              s.above(0.05), s.above(0.2));
  return s;
}

// The assertions common to both contacts; [lo, hi] bracket each threshold by the sweep's
// neighbouring points around the measured one.
void check(const Sweep& s, double lo1, double hi1, double lo5, double hi5, double lo20, double hi20) {
  for (std::size_t k = 0; k < s.ratio.size(); ++k) {
    const Outcome& o = s.out[k];
    const double dt = s.ratio[k] * s.t_c;
    // The default set-up refuses exactly the steps beyond the Rayleigh time, saying what to do.
    EXPECT_EQ(!o.refused.empty(), dt > s.t_r) << s.ratio[k];
    if (!o.refused.empty()) {
      EXPECT_NE(o.refused.find("dt exceeds the Rayleigh time"), std::string::npos) << o.refused;
      EXPECT_NE(o.refused.find("allow_large_dt"), std::string::npos) << o.refused;
    }
    // allow_large_dt never lifts the limit of 2.5 steps per (shortest) contact.
    EXPECT_EQ(!o.refused_allowed.empty(), dt > 0.4 * s.t_c_check) << s.ratio[k];
    if (!o.refused_allowed.empty()) {
      EXPECT_NE(o.refused_allowed.find("steps per contact"), std::string::npos) << o.refused_allowed;
    }
    // Whatever is accepted keeps the restitution within 5 %.
    if (o.refused_allowed.empty()) {
      EXPECT_NEAR(o.accepted_restitution, kE, 0.05 * kE) << s.ratio[k];
    }
    // Never NaN: the bare integration either ends its impact with a finite rebound or stops with
    // a report (here: the particle launched out of the domain).
    EXPECT_TRUE(!o.stopped.empty() || std::isfinite(o.restitution)) << s.ratio[k];
    if (!o.stopped.empty()) {
      EXPECT_NE(o.stopped.find("left the domain"), std::string::npos) << o.stopped;
    }
  }
  EXPECT_GE(s.above(0.01), lo1);
  EXPECT_LE(s.above(0.01), hi1);
  EXPECT_GE(s.above(0.05), lo5);
  EXPECT_LE(s.above(0.05), hi5);
  EXPECT_GE(s.above(0.2), lo20);
  EXPECT_LE(s.above(0.2), hi20);
}

}  // namespace

// Measured: bare error > 1 % from dt/t_c = 0.15, > 5 % and > 20 % from 0.5 (+68 %).
TEST(HardStepSweep, ParticleParticle) {
  const Sweep s = sweep(false);
  check(s, 0.1, 0.2, 0.35, 0.7, 0.35, 0.7);
}

// Measured: bare error > 1 % from dt/t_c = 0.3, > 5 % and > 20 % from 0.5 (+124 %).
TEST(HardStepSweep, ParticleWall) {
  const Sweep s = sweep(true);
  check(s, 0.25, 0.35, 0.35, 0.7, 0.35, 0.7);
}
