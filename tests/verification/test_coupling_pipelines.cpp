// The gas-particle coupling checked through the code path of a user's run: pipeline files in
// tests/verification/pipelines/ run by the real `vibrobed run` binary (VIBROBED_BINARY), one
// thread, with `--set` overrides, and the results read back from probes.h5.
//
//  - OneBeadDragImpulse: one bead at rest in a uniform gas stream, no gravity. The speed it
//    gains must not depend on whether the fluid force is computed once per gas step (explicit
//    coupling, coupling.dt = gas step) or at every DEM step, and both must match the drag law
//    integrated independently here (RK4).
//  - MinimumFluidization: the bed of test_minimum_fluidization.cpp (the hand-written loop, which
//    explains the set-up) as pipelines: plateau pressure drop = weight per area and Umf = 0.22 m/s
//    (Guo et al. 2024, section 2.2).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "framework/io/h5.hpp"
#include "tests/verification/pipeline_runs.hpp"
#include "tests/verification/umf_fit.hpp"

namespace vb {
namespace {

namespace fs = std::filesystem;

const std::string kPipelines = std::string(VIBROBED_SOURCE_DIR) + "/tests/verification/pipelines/";

using testing::log_of;
using testing::Scratch;
using testing::series;
using testing::vibrobed_run;

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// ---------------------------------------------------------------------------------------------
// One bead (tests/verification/pipelines/one_bead.yaml)
// ---------------------------------------------------------------------------------------------

// The reference, from the pipeline's inputs only (none of the coupling's code):
//  - Bead: d = 0.5 mm, rho_p = 2500 kg/m^3, V_p = pi d^3 / 6, m = rho_p V_p, at rest at the centre
//    of the 2 mm cell (0, 0, 1) (V_c = 8e-9 m^3, phi = V_p / V_c = 0.0082).
//  - Void fraction the drag sees: the bead's whole volume in its cell (divided particle volume,
//    0.5 mm square filter, which at a cell centre lies inside the cell; far above the 0.37
//    floor), interpolated at the cell centre where it is that cell's value: eps = 1 - phi.
//  - Gas velocity the bead sees: the interstitial velocity U / eps_f. The gas carries the
//    interstitial velocity on the cell faces; continuity of the superficial flux eps_f u_f = U
//    through the faces, each with the mean void fraction of its two cells, eps_f = 1 - phi/2,
//    and the bead at the cell centre sees the mean of its cell's two z faces. (U / (1 - phi) would
//    be 0.4 % more slip. Held constant here; in the run the bead's reaction diverts some gas
//    around its cell, and the gas at the bead (probe at_bead, printed) falls from 1.0034 to
//    0.9981 m/s over the 1 ms, which lowers the impulse by about 0.4 %.)
//  - Gas: isothermal ideal gas at the outlet pressure (gravity off: no hydrostatic head), rho_g =
//    p M / (R T) with p = 101325 Pa, M = 0.029 kg/mol, T = 293.15 K; mu = 1.8e-5 Pa s (the
//    schema defaults of gas/vans).
//  - Drag: Wen & Yu (1966), the dilute branch of the paper's eq. 9, as the momentum exchange
//    coefficient per unit mixture volume beta_m = 3/4 C_D eps (1 - eps) rho_g |s| eps^-2.65 / d,
//    with s = u_g - v the interstitial slip, C_D = 24/Re (1 + 0.15 Re^0.687) and Re = rho_g eps d
//    |s| / mu (eq. 11). The force on one particle is beta_m V_p / (1 - eps) s (each particle takes
//    its share V_p / (1 - eps) of the mixture volume), so
//      F = 3/4 C_D rho_g eps |s| eps^-2.65 V_p / d s
//        = 18 mu / d^2 (1 + 0.15 Re^0.687) eps^-2.65 V_p s
//        = 3 pi mu d (1 + 0.15 Re^0.687) eps^-2.65 s,
//    which at eps = 1 is Stokes' drag with the Schiller-Naumann correction (a check of the
//    normalisation). At U = 1 m/s: Re = 33, F = 2.3e-7 N, dv/dt = 1.4 m/s^2.
//  - The pressure-gradient force -V_p grad p of the pipeline's default is left in: in a uniform
//    stream grad p is only the reaction of this one bead, about F / (column cross-section x
//    height) per unit volume, i.e. 5e-4 F on the bead.
//  - m dv/dt = F(v) integrated from v = 0 with RK4 (1000 steps per ms: converged to round-off).
//  - Time level of the probe: particles.kinetic_energy comes from the DEM's stored velocities,
//    which between steps are the half-step ones (velocity Verlet, integrator.hpp), so at time t
//    the probe reports v(t - dt/2), dt = 1e-6 s the DEM step: the reference is taken there (0.5 %
//    less than v(t) after one gas step, 0.05 % after ten).
struct BeadReference {
  double d = 0.5e-3, rho_p = 2500.0, U = 1.0, cell = 2e-3, mu = 1.8e-5;
  double vp() const { return std::numbers::pi * d * d * d / 6.0; }
  double mass() const { return rho_p * vp(); }
  double phi() const { return vp() / (cell * cell * cell); }
  double eps() const { return 1.0 - phi(); }
  double gas_velocity() const { return U / (1.0 - 0.5 * phi()); }
  double rho_g() const { return 101325.0 * 0.029 / (8.314462618 * 293.15); }
  double force(double v) const {
    const double s = gas_velocity() - v;
    const double re = rho_g() * eps() * d * std::abs(s) / mu;
    return 3.0 * std::numbers::pi * mu * d * (1.0 + 0.15 * std::pow(re, 0.687)) * std::pow(eps(), -2.65) * s;
  }
  double speed_at(double t) const {
    const int n = std::max(1, int(std::lround(t / 1e-6)));
    const double h = t / n;
    double v = 0.0;
    auto a = [&](double u) { return force(u) / mass(); };
    for (int i = 0; i < n; ++i) {
      const double k1 = a(v), k2 = a(v + 0.5 * h * k1), k3 = a(v + 0.5 * h * k2), k4 = a(v + h * k3);
      v += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return v;
  }
};

struct BeadRun {
  double speed = 0.0;       // |v| = sqrt(2 KE / m) at the end
  double gas_speed = 0.0;   // gas velocity (z) at the bead at the end (probe/point_monitor)
  double void_fraction = 0.0;
};

BeadRun run_bead(const fs::path& out, double coupling_dt, double end_time, double mass) {
  const int rc = vibrobed_run(kPipelines + "one_bead.yaml", out,
                              {"components.coupling.dt=" + num(coupling_dt), "run.end_time=" + num(end_time)});
  EXPECT_EQ(rc, 0) << log_of(out);
  BeadRun r;
  if (rc != 0) return r;
  const auto t = series(out, "bead_state/time");
  const auto ke = series(out, "bead_state/kinetic_energy");
  const auto u = series(out, "at_bead/bead.gas_velocity");  // rows of (x, y, z)
  const auto e = series(out, "at_bead/bead.void_fraction");
  EXPECT_NEAR(t.back(), end_time, 1e-12);
  r.speed = std::sqrt(2.0 * ke.back() / mass);
  r.gas_speed = u.back();
  r.void_fraction = e.back();
  return r;
}

TEST(CouplingPipeline, OneBeadDragImpulse) {
  Scratch tmp("OneBeadDragImpulse");
  const BeadReference ref;
  std::printf("[ figures  ] one bead: eps %.6f, gas velocity seen %.6f m/s, Re %.2f, F(0) %.4e N, m %.4e kg\n",
              ref.eps(), ref.gas_velocity(), ref.rho_g() * ref.eps() * ref.d * ref.gas_velocity() / ref.mu,
              ref.force(0.0), ref.mass());
  for (double end : {1e-4, 1e-3}) {
    SCOPED_TRACE("end time " + num(end) + " s");
    const BeadRun expl = run_bead(tmp.dir / ("explicit_" + num(end)), 1e-4, end, ref.mass());
    const BeadRun every = run_bead(tmp.dir / ("every_" + num(end)), 1e-6, end, ref.mass());
    const double v_ref = ref.speed_at(end - 0.5e-6);
    std::printf("[ figures  ] t = %g s (%d gas steps): speed explicit %.6e m/s, every DEM step %.6e m/s, "
                "RK4 reference %.6e m/s; explicit / every-step %.4f, explicit / ref %.4f, every-step / ref %.4f; "
                "gas at the bead %.5f m/s (eps %.6f)\n",
                end, int(std::lround(end / 1e-4)), expl.speed, every.speed, v_ref, expl.speed / every.speed,
                expl.speed / v_ref, every.speed / v_ref, every.gas_speed, every.void_fraction);
    // (a) Explicit coupling gives the bead the same impulse as recomputing the force at every
    // DEM step: the force held over a gas step differs from the recomputed one only through the
    // bead's own speed change in that step (1e-4 of the slip here).
    // About 0.005 after one gas step and 0.90 after ten means the force acts one gas step late:
    // the force computed at t_n over [t_n+1, t_n+2], none over the first 99 DEM steps.
    EXPECT_NEAR(expl.speed / every.speed, 1.0, 0.01) << "explicit coupling's force lags";
    // (b) Both match the drag impulse integrated above. After one gas step a ratio of 0.976 is
    // F(eps = 1, u_g = U) / F(eps, U / eps_f): the first interval's force taken from the gas as
    // it is before its first step (no particles deposited yet) instead of the gas at t = 0 with
    // the bead in it.
    EXPECT_NEAR(expl.speed / v_ref, 1.0, 0.02) << "explicit coupling";
    EXPECT_NEAR(every.speed / v_ref, 1.0, 0.02) << "coupling at every DEM step";
  }
}

// ---------------------------------------------------------------------------------------------
// Minimum fluidization (tests/verification/pipelines/min_fluidization.yaml)
// ---------------------------------------------------------------------------------------------

// The packed bed's particles (x, y, z, d per line) from its committed packing file.
std::vector<double> packing_diameters(const std::string& file) {
  std::ifstream f(file);
  std::string line;
  std::getline(f, line);  // header
  std::vector<double> d;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    std::stringstream s(line);
    std::string x, y, z, dd;
    std::getline(s, x, ',');
    std::getline(s, y, ',');
    std::getline(s, z, ',');
    std::getline(s, dd, ',');
    d.push_back(std::stod(dd));
  }
  return d;
}

// The references, as in test_minimum_fluidization.cpp:
//  - the plateau: in a fluidized bed the gas carries the whole bed, so the bed's pressure drop is
//    its weight per area net of buoyancy, sum m g (1 - rho_g / rho_p) / A, from the particles of
//    the packing file (the side walls are frictionless, so they carry none of it);
//  - Umf = 0.22 m/s: the paper's measured and simulated value for these particles (Guo et al.
//    2024, section 2.2; docs/CASE.md "Materials"), found by the usual construction (Kunii & Levenspiel,
//    Fluidization Engineering, 2nd ed., ch. 3): the fixed-bed points fitted with Ergun's form
//    dp = a U + b U^2, intersected with the plateau.
// Each superficial velocity is one `vibrobed run` continuing the previous one's state (`--resume`
// with the new `--set components.inlet.superficial_velocity`): the velocity steps up as in an
// experiment (the hand-written test ramps it over 2 ms; a run can only step it). Holds as in the
// hand-written test: 8 ms up to 0.20 m/s (a fixed bed only needs the gas to settle, ~1e-4 s),
// averaged over the last 4 ms; 60 ms from 0.25 m/s (the lifted bed must dilate, and the narrow
// column slugs), averaged over the last 45 ms. The distributor's own pressure drop (and the gas's
// hydrostatic head) is measured in the column without the bed at each velocity and subtracted.
TEST(CouplingPipeline, MinimumFluidization) {
  Scratch tmp("MinimumFluidizationPipeline");
  const std::string pipeline = kPipelines + "min_fluidization.yaml";
  const double rho_p = 2500.0, g = 9.81, area = 4e-3 * 4e-3, bed_depth = 12e-3, mu = 1.8e-5;
  const double rho_g = 101325.0 * 0.029 / (8.314462618 * 293.15);
  const std::vector<double> d = packing_diameters(kPipelines + "min_fluidization_bed.csv");
  double mass = 0.0, solid = 0.0, d2 = 0.0, d3 = 0.0;
  for (double di : d) {
    const double v = std::numbers::pi * di * di * di / 6.0;
    mass += rho_p * v, solid += v, d2 += di * di, d3 += di * di * di;
  }
  const double weight = mass * g * (1.0 - rho_g / rho_p) / area;
  const double eps_bulk = 1.0 - solid / (area * bed_depth);

  struct Level {
    double U, end, average_from, dp = 0, dp_sd = 0;
  };
  std::vector<Level> levels;
  double t = 0.0;
  for (double U : {0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35}) {
    const bool fixed_bed = U < 0.249;
    const double hold = fixed_bed ? 0.008 : 0.060;
    levels.push_back({U, t + hold, t + (fixed_bed ? 0.004 : 0.015)});
    t += hold;
  }
  const fs::path bed = tmp.dir / "bed";
  for (std::size_t q = 0; q < levels.size(); ++q) {
    const std::vector<std::string> sets = {"components.inlet.superficial_velocity=" + num(levels[q].U),
                                           "run.end_time=" + num(levels[q].end)};
    ASSERT_EQ(vibrobed_run(q == 0 ? pipeline : "", bed, sets), 0) << log_of(bed);
  }
  const auto time = series(bed, "dp/time");
  const auto dp = series(bed, "dp/column");
  ASSERT_EQ(time.size(), dp.size());
  ASSERT_NEAR(time.back(), levels.back().end, 1e-9);
  for (Level& l : levels) {
    // The distributor alone: the same column and velocity without the bed, 4 ms, last 2 ms.
    const fs::path blank = tmp.dir / ("blank_" + num(l.U));
    ASSERT_EQ(vibrobed_run(pipeline, blank,
                           {"components.inlet.superficial_velocity=" + num(l.U), "run.end_time=0.004",
                            "components.bed=~", "components.dem.groups=[distributor]"}),
              0)
        << log_of(blank);
    const auto bt = series(blank, "dp/time"), bp = series(blank, "dp/column");
    double b = 0.0;
    int nb = 0;
    for (std::size_t i = 0; i < bt.size(); ++i)
      if (bt[i] > 0.002 + 1e-9) b += bp[i], ++nb;
    b /= nb;
    double s = 0.0, s2 = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] > l.average_from + 1e-9 && time[i] < l.end + 1e-9) s += dp[i] - b, s2 += (dp[i] - b) * (dp[i] - b), ++n;
    ASSERT_GT(n, 0);
    l.dp = s / n;
    l.dp_sd = std::sqrt(std::max(s2 / n - l.dp * l.dp, 0.0));
    std::printf("[ figures  ] U = %.3f m/s: bed pressure drop %.2f Pa (sd %.2f), %.3f of the weight "
                "(distributor and gas head alone %.2f Pa)\n",
                l.U, l.dp, l.dp_sd, l.dp / weight, b);
  }

  // Plateau: the points at 1.4 Umf and beyond (U >= 0.30, the paper's operating point), each
  // within 5 % of the weight; Umf from the fixed-bed branch (umf_fit.hpp).
  std::vector<double> us, dps;
  for (const Level& l : levels) {
    us.push_back(l.U), dps.push_back(l.dp);
    if (l.U >= 0.30 - 1e-12) EXPECT_NEAR(l.dp / weight, 1.0, 0.05) << "U = " << l.U;
  }
  const vb::testing::UmfFit fit = vb::testing::fit_umf(us, dps, weight);
  ASSERT_GT(fit.plateau_points, 0);
  ASSERT_GE(fit.fixed_points, 2);
  const double plateau = fit.plateau, a = fit.a, b = fit.b, umf = fit.umf;
  const int fixed_points = fit.fixed_points;
  // For comparison only: Ergun's Umf at the bulk voidage and the Sauter mean diameter.
  const double d32 = d3 / d2;
  auto ergun = [&](double u) {
    const double e = eps_bulk;
    return (150.0 * mu * u * (1 - e) * (1 - e) / (e * e * e * d32 * d32) + 1.75 * rho_g * u * u * (1 - e) / (e * e * e * d32)) *
           bed_depth;
  };
  double lo = 0.01, hi = 1.0;
  for (int it = 0; it < 100; ++it) (ergun(0.5 * (lo + hi)) > weight ? hi : lo) = 0.5 * (lo + hi);
  std::printf("[ figures  ] bed: %zu particles, voidage %.4f (bulk, 12 mm), weight per area %.2f Pa; fixed-bed fit on "
              "%d points: dp = %.1f U + %.1f U^2; plateau %.2f Pa (%.3f of the weight); Umf = %.4f m/s (paper 0.22; "
              "Ergun at the bulk voidage and d32 = %.3f mm: %.4f)\n",
              d.size(), eps_bulk, weight, fixed_points, a, b, plateau, plateau / weight, umf, d32 * 1e3, 0.5 * (lo + hi));
  EXPECT_NEAR(umf / 0.22, 1.0, 0.10);
  // A realistic packing (the paper's bed: eps 0.41; poured beds 0.36-0.42).
  EXPECT_GT(eps_bulk, 0.37);
  EXPECT_LT(eps_bulk, 0.44);
}

}  // namespace
}  // namespace vb
