// Verification of the gas solver and the particle-gas coupling against independent references.
// Each test names its reference; the measured deviations are printed so the report can quote them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/interpolation.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/coupling/kernels/drag.hpp"
#include "components/gas/kernels/ergun.hpp"
#include "components/gas/kernels/ideal_gas.hpp"

using namespace vb::gas;

namespace {

Eigen::Vector3d no_gravity(double) { return Eigen::Vector3d::Zero(); }
Eigen::Vector3d earth(double) { return Eigen::Vector3d(0, 0, -9.81); }

}  // namespace

// 1. Plane Poiseuille flow between the x walls (4 mm gap, 20 cells), driven by a uniform inlet
// at U = 0.01 m/s, developed by mid-height. Reference: the analytic profile of plane Poiseuille
// flow with the same flow rate, u(x) = 6 U x (h - x) / h^2 (White, Viscous Fluid Flow, 3rd ed.,
// eq. 3-38). Tolerance 1 % of the centreline velocity.
TEST(GasVerification, PlanePoiseuille) {
  GasConfig c;
  const double h = 4e-3, U = 0.01;
  const int nx = 20, nz = 40;
  c.grid.cells = {nx, 1, nz};
  c.grid.spacing = Eigen::Vector3d(h / nx, 1e-3, 1e-3);
  c.boundaries.inlet_superficial_velocity = [U](double) { return U; };
  c.boundaries.y_walls = SideWall::periodic;
  c.gravity = no_gravity;
  GasSolver s(c);
  s.initialise(0.0);
  const double dt = 0.01;  // viscous time h^2/(pi^2 nu) = 0.11 s; 1 s of flow
  for (int n = 0; n < 100; ++n) s.step(n * dt, dt);
  const auto& w = s.fields().velocity[2];
  double err = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double x = (i + 0.5) * h / nx;
    err = std::max(err, std::fabs(w(i, 0, nz / 2) - 6 * U * x * (h - x) / (h * h)) / (1.5 * U));
  }
  std::printf("[gas] plane Poiseuille: max deviation %.3e of the centreline velocity\n", err);
  EXPECT_LT(err, 0.01);
}

// 2. Isothermal column of ideal gas at rest, 2000 m tall (100 cells of 20 m) so that the
// exponential differs from a linear profile by ~3 %, with a non-uniform void fraction (the gas
// equation carries eps on both grad p and rho g, so hydrostatics must not depend on it). Starts
// from a uniform pressure, so the gas must flow in through the outlet to reach equilibrium.
// Reference: p(z) = p_out exp(-M g (z - H) / (R T)) (barometric formula).
TEST(GasVerification, HydrostaticIdealGasColumn) {
  GasConfig c;
  const int nz = 100;
  const double dz = 20.0;
  c.grid.cells = {1, 1, nz};
  c.grid.spacing = Eigen::Vector3d(1.0, 1.0, dz);
  c.boundaries.x_walls = SideWall::free_slip;
  c.boundaries.y_walls = SideWall::free_slip;
  c.gravity = earth;
  c.solver.momentum_relaxation = 0.8;  // steps far beyond the flow's time scales
  c.solver.dt_max = 50.0;
  c.solver.dt_min = 1e-3;
  GasSolver s(c);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> e(0.4, 1.0);
  for (int k = 0; k < nz; ++k) s.void_fraction()(0, 0, k) = e(rng);
  s.commit_void_fraction_history();
  for (int k = 0; k < nz; ++k) s.fields().pressure(0, 0, k) = c.boundaries.outlet_pressure;
  s.refresh(0.0);
  // Adaptive implicit steps (the inrush at the start needs short ones) growing to 50 s, much
  // longer than the acoustic period 4 H / c = 28 s, damp the column's oscillation.
  const AdvanceReport adv = s.advance(0.0, 2000.0);
  std::printf("[gas] hydrostatic column: %d steps, %d rejected\n", adv.steps, adv.rejected);
  const double H = nz * dz;
  const double a = c.gas.molar_mass * 9.81 / (gas_constant * c.gas.temperature);
  double err = 0.0, lin = 0.0;
  for (int k = 0; k < nz; ++k) {
    const double z = (k + 0.5) * dz;
    const double pe = c.boundaries.outlet_pressure * std::exp(-a * (z - H));
    err = std::max(err, std::fabs(s.fields().pressure(0, 0, k) - pe) / pe);
    const double pl = c.boundaries.outlet_pressure * (1.0 - a * (z - H));  // constant density
    lin = std::max(lin, std::fabs(pl - pe) / pe);
  }
  std::printf(
      "[gas] hydrostatic column: max relative deviation %.3e (a constant-density profile "
      "would deviate %.3e)\n",
      err, lin);
  // The scheme is second order: the half cell below the outlet alone contributes
  // (M g dz / 2RT)^2 / 2 = 6.8e-7.
  EXPECT_LT(err, 2e-6);
  EXPECT_GT(lin, 1e-2);
}

namespace {

// Fixed particles on a regular lattice of n[0] x n[1] x n[2] per cell (overlapping when dense:
// the drag model sees only points, so the lattice just sets the void fraction).
struct FixedBed {
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
};

FixedBed lattice_bed(const StaggeredGrid& g, std::array<int, 3> n, double radius) {
  FixedBed b;
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i)
        for (int c = 0; c < n[2]; ++c)
          for (int bq = 0; bq < n[1]; ++bq)
            for (int a = 0; a < n[0]; ++a) {
              b.x.emplace_back((i + (a + 0.5) / n[0]) * g.h(0), (j + (bq + 0.5) / n[1]) * g.h(1),
                               (k + (c + 0.5) / n[2]) * g.h(2));
              b.v.emplace_back(Eigen::Vector3d::Zero());
              b.r.push_back(radius);
            }
  return b;
}

}  // namespace

// 4. Gas through a fixed bed of the paper's particles (d = 0.5 mm) at eps ~ 0.4, through the
// whole coupling: void fraction by deposition, interpolation, Gidaspow drag, implicit reaction,
// at the paper's fluid step of 1e-4 s. Reference: Ergun (1952), Chem. Eng. Prog. 48:89,
// -dp/dz - rho g = 150 (1-eps)^2 mu U/(eps^3 d^2) + 1.75 (1-eps) rho U^2/(eps^3 d). Tolerance 5 %.
TEST(GasVerification, FixedBedPressureDropMatchesErgun) {
  for (double U : {0.05, 0.1, 0.2}) {
    GasConfig c;
    const int nz = 20;
    c.grid.cells = {1, 1, nz};
    c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
    c.boundaries.inlet_superficial_velocity = [U](double) { return U; };
    c.boundaries.x_walls = SideWall::periodic;
    c.boundaries.y_walls = SideWall::periodic;
    c.gravity = earth;
    GasSolver s(c);
    // 72 beads of 0.5 mm per 2 mm cell: eps = 1 - 72 (pi/6) d^3 / (2 mm)^3 = 0.4109.
    FixedBed bed = lattice_bed(s.grid(), {6, 4, 3}, 0.25e-3);
    VoidFractionSettings vf;
    vf.method = VoidFractionMethod::centroid;
    vf.minimum = 0.0;
    vb::GridField solid;
    compute_void_fraction(s.layout(), vf, bed.x, bed.r, solid, s.void_fraction());
    s.initialise(0.0);
    DragCoupling coupling(s.layout());
    std::vector<Eigen::Vector3d> force(bed.x.size());
    const ParticleView pv{bed.x, bed.v, bed.r};
    const double dt = 1e-4;
    double t = 0.0;
    for (int n = 0; n < 200; ++n, t += dt) {
      s.exchange().clear();
      coupling.apply(s.fields(), c.gas, 0.0, DragSettings{}, pv, force, &s.exchange());
      s.step(t, dt);
    }
    const auto& f = s.fields();
    const int k0 = 5, k1 = 15;
    const double eps = f.void_fraction(0, 0, 10);
    const double dpdz = (f.pressure(0, 0, k1) - f.pressure(0, 0, k0)) / ((k1 - k0) * 2e-3);
    const double rho = 0.5 * (f.density(0, 0, k0) + f.density(0, 0, k1));
    const double Ulocal = s.inlet_mass_flow() / (rho * 4e-6);
    const double ergun = ergun_pressure_gradient(Ulocal, eps, rho, 2 * 0.25e-3, c.gas.viscosity);
    const double sim = -dpdz - rho * 9.81;
    std::printf(
        "[gas] fixed bed U = %.2f m/s eps = %.4f: -dp/dz - rho g = %.2f Pa/m, Ergun %.2f, "
        "deviation %.3e\n",
        U, eps, sim, ergun, sim / ergun - 1.0);
    EXPECT_NEAR(sim / ergun, 1.0, 0.05);
  }
}

namespace {

// A 6 x 3 x 12 duct of 2 mm cells with no-slip walls and a packed block (eps = 0.45, Ergun drag
// on the gas through a fixed K field) in k = 4..7: enough structure for a 3-D flow.
GasConfig duct_config(std::function<double(double)> inlet) {
  GasConfig c;
  c.grid.cells = {6, 3, 12};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.inlet_superficial_velocity = std::move(inlet);
  c.gravity = earth;
  return c;
}

void set_packed_block(GasSolver& s, double eps) {
  const auto& g = s.grid();
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i) s.void_fraction()(i, j, k) = (k >= 4 && k <= 7) ? eps : 1.0;
}

void set_block_drag(GasSolver& s, double eps, double U) {
  const double beta = beta_gidaspow(eps, 1.2, 5e-4, U / eps, 1.8e-5);
  auto& K = s.exchange().coefficient;
  for (int c = 0; c < 3; ++c) {
    std::fill(K[c].values.begin(), K[c].values.end(), 0.0);
    const auto& fg = s.grid().faces(c);
    for (int k = 0; k < fg.cells[2]; ++k)
      for (int j = 0; j < fg.cells[1]; ++j)
        for (int i = 0; i < fg.cells[0]; ++i) {
          const double z = c == 2 ? k * 2e-3 : (k + 0.5) * 2e-3;
          if (z > 8e-3 && z < 16e-3) K[c](i, j, k) = (1 - eps) * beta;
        }
  }
}

}  // namespace

// 3a. Steady flow: what enters through the inlet leaves through the outlet. Reference: the
// integral mass balance of eq. 1 at steady state; tolerance 1e-6 relative.
TEST(GasVerification, SteadyMassBalance) {
  GasSolver s(duct_config([](double) { return 0.2; }));
  set_packed_block(s, 0.45);
  s.initialise(0.0);
  set_block_drag(s, 0.45, 0.2);
  double t = 0.0;
  const double dt = 5e-3;
  for (int n = 0; n < 200; ++n, t += dt) s.step(t, dt);
  const double in = s.inlet_mass_flow(), out = s.outlet_mass_flow();
  std::printf("[gas] steady mass balance: in %.9e kg/s, out %.9e kg/s, relative difference %.3e\n",
              in, out, std::fabs(in - out) / in);
  EXPECT_LT(std::fabs(in - out) / in, 1e-6);
}

// 3b. Transient: an oscillating inlet U(t) = 0.2 + 0.1 sin(2 pi 5 t) and a breathing packed block
// eps(t) = 0.45 + 0.05 sin(2 pi 5 t), at the paper's step of 1e-4 s. Reference: eq. 1 integrated
// over the domain, M(t1) - M(t0) = int (inflow - outflow) dt; tolerance 1e-6 of the inflow.
TEST(GasVerification, TransientMassBalance) {
  const double w = 2 * std::numbers::pi * 5.0;
  GasSolver s(duct_config([w](double t) { return 0.2 + 0.1 * std::sin(w * t); }));
  set_packed_block(s, 0.45);
  s.initialise(0.0);
  set_block_drag(s, 0.45, 0.2);
  const double dt = 1e-4;
  const double m0 = s.gas_mass();
  double net = 0.0, inflow = 0.0;
  double t = 0.0;
  for (int n = 0; n < 500; ++n, t += dt) {
    set_packed_block(s, 0.45 + 0.05 * std::sin(w * (t + dt)));
    s.step(t, dt);
    net += dt * (s.inlet_mass_flow() - s.outlet_mass_flow());
    inflow += dt * s.inlet_mass_flow();
  }
  const double dm = s.gas_mass() - m0;
  std::printf(
      "[gas] transient mass balance: dM = %.6e kg, int(in - out) dt = %.6e kg, "
      "|difference| / int(in) dt = %.3e\n",
      dm, net, std::fabs(dm - net) / inflow);
  EXPECT_LT(std::fabs(dm - net) / inflow, 1e-6);
  EXPECT_GT(std::fabs(dm), 1e-3 * inflow);  // the balance is not trivially zero
}

// 5. A single 0.5 mm glass bead (2500 kg/m^3) in air at rest, integrated as a point particle
// with the coupling's force (Gidaspow at eps = 1: Schiller-Naumann, plus -V grad p from the
// hydrostatic gas). Reference: the terminal velocity solving 3/4 C_D rho_g w^2 / d = (rho_p -
// rho_g) g with C_D = 24/Re (1 + 0.15 Re^0.687) (Schiller & Naumann 1933), found here by
// bisection independently of the kernels; about 3.7 m/s at Re ~ 124. Tolerance 2 %.
TEST(GasVerification, SingleBeadTerminalVelocity) {
  GasConfig c;
  c.grid.cells = {2, 2, 2};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.gravity = earth;
  GasSolver s(c);
  s.initialise(0.0);
  const double d = 5e-4, rho_p = 2500.0, mu = c.gas.viscosity;
  const Eigen::Vector3d x0(2e-3, 2e-3, 2e-3);
  const double rho_g = sample_gas(s.grid(), s.fields(), x0).density;
  // Reference by bisection.
  auto excess = [&](double wt) {
    const double re = rho_g * d * wt / mu;
    const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    return 0.75 * cd * rho_g * wt * wt / d - (rho_p - rho_g) * 9.81;
  };
  double lo = 0.1, hi = 20.0;
  for (int it = 0; it < 200; ++it) (excess(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
  const double w_ref = 0.5 * (lo + hi);
  // Levitated bead: the position stays put (the gas is uniform), the velocity relaxes.
  std::vector<Eigen::Vector3d> x{x0}, v{Eigen::Vector3d::Zero()}, f(1);
  std::vector<double> r{d / 2};
  DragCoupling coupling(s.layout());
  const double m = rho_p * std::numbers::pi / 6 * d * d * d;
  const double dt = 1e-4;
  for (int n = 0; n < 30000; ++n) {
    coupling.apply(s.fields(), c.gas, 0.0, DragSettings{}, ParticleView{x, v, r}, f, nullptr);
    v[0] += dt * (f[0] / m + earth(0.0));
  }
  const double w = -v[0].z();
  const double re = rho_g * d * w / mu;
  std::printf("[gas] terminal velocity: %.4f m/s (reference %.4f m/s, Re %.1f), deviation %.3e\n",
              w, w_ref, re, w / w_ref - 1.0);
  EXPECT_NEAR(w / w_ref, 1.0, 0.02);
  EXPECT_NEAR(w, 3.7, 0.1);
  EXPECT_NEAR(re, 124.0, 4.0);
}

namespace {

struct Cloud {
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
};

// Random particles over the whole box (and a little beyond it), radii 0.2-0.3 mm.
Cloud random_cloud(const StaggeredGrid& g, int n, unsigned seed, double margin) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Cloud c;
  const Eigen::Vector3d L = g.extent();
  for (int p = 0; p < n; ++p) {
    Eigen::Vector3d x;
    for (int a = 0; a < 3; ++a) x[a] = -margin + (L[a] + 2 * margin) * u01(rng);
    c.x.push_back(x);
    c.v.emplace_back(u01(rng) - 0.5, u01(rng) - 0.5, 2.0 * u01(rng) - 0.5);
    c.r.push_back(2e-4 + 1e-4 * u01(rng));
  }
  return c;
}

GasConfig small_box(SideWall x, SideWall y) {
  GasConfig c;
  c.grid.cells = {5, 3, 6};
  c.grid.spacing = Eigen::Vector3d(2e-3, 1.5e-3, 2e-3);
  c.boundaries.x_walls = x;
  c.boundaries.y_walls = y;
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  c.boundaries.wall_velocity_z = [](double) { return 0.07; };
  c.gravity = earth;
  return c;
}

// Random owned velocities and pressures; halos and gradients from the boundary rules.
void randomise_gas(GasSolver& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto& f = s.fields();
  const auto& L = s.layout();
  for (int c = 0; c < 3; ++c)
    for (int k = L.core_lo(c, 2); k <= L.core_hi(c, 2); ++k)
      for (int j = L.core_lo(c, 1); j <= L.core_hi(c, 1); ++j)
        for (int i = L.core_lo(c, 0); i <= L.core_hi(c, 0); ++i) f.velocity[c](i, j, k) = u(rng);
  for (int k = 0; k < s.grid().n(2); ++k)
    for (int j = 0; j < s.grid().n(1); ++j)
      for (int i = 0; i < s.grid().n(0); ++i) {
        f.pressure(i, j, k) = 101325.0 + 50.0 * u(rng);
        s.void_fraction()(i, j, k) = 0.7 + 0.25 * u(rng);
      }
  s.refresh(0.0);
}

}  // namespace

// 6a. Both deposition methods (and smoothing) conserve the particle volume: the sum of the
// deposited volume equals sum 4/3 pi r^3 to round-off, walls and periodic sides included.
// Reference: the particle volumes themselves.
TEST(GasVerification, VoidFractionDepositionIsConservative) {
  for (SideWall y : {SideWall::no_slip, SideWall::periodic}) {
    GasSolver s(small_box(SideWall::no_slip, y));
    Cloud cl = random_cloud(s.grid(), 3000, 5, 1e-3);
    double total = 0.0;
    for (double r : cl.r) total += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    for (auto method :
         {VoidFractionMethod::centroid, VoidFractionMethod::divided_particle_volume}) {
      for (int passes : {0, 3}) {
        VoidFractionSettings vs;
        vs.method = method;
        vs.filter_width = 0.5e-3;
        vs.smoothing_passes = passes;
        vs.minimum = 0.0;
        vb::GridField solid;
        compute_void_fraction(s.layout(), vs, cl.x, cl.r, solid, s.void_fraction());
        const double dep = owned_sum(s.grid(), solid);
        std::printf("[gas] deposition %s, %d smoothing passes: relative volume error %.2e\n",
                    method == VoidFractionMethod::centroid ? "centroid" : "DPVM", passes,
                    std::fabs(dep - total) / total);
        EXPECT_NEAR(dep, total, 1e-13 * total);
      }
    }
  }
}

// 6b. Trilinear interpolation on the staggered lattices reproduces linear fields exactly.
// Reference: the linear functions evaluated at the particle positions.
TEST(GasVerification, InterpolationReproducesLinearFields) {
  GasSolver s(small_box(SideWall::no_slip, SideWall::no_slip));
  auto& f = s.fields();
  auto lin = [](const Eigen::Vector3d& x, int c) {
    return 0.3 * c + (1.0 + c) * x.x() - 2.0 * x.y() + (0.5 - c) * x.z() * 3.0;
  };
  auto fill = [&](vb::GridField& g, int c) {
    const int h = g.grid.halo;
    for (int k = -h; k < g.grid.cells[2] + h; ++k)
      for (int j = -h; j < g.grid.cells[1] + h; ++j)
        for (int i = -h; i < g.grid.cells[0] + h; ++i)
          g(i, j, k) = lin(g.grid.cell_centre(i, j, k), c);
  };
  for (int c = 0; c < 3; ++c) {
    fill(f.velocity[c], c);
    fill(f.pressure_gradient[c], c + 3);
  }
  fill(f.void_fraction, 6);
  fill(f.density, 7);
  Cloud cl = random_cloud(s.grid(), 500, 9, 0.0);
  double err = 0.0;
  for (const auto& x : cl.x) {
    const GasSample g = sample_gas(s.grid(), f, x);
    for (int c = 0; c < 3; ++c) {
      err = std::max(err, std::fabs(g.velocity[c] - lin(x, c)));
      err = std::max(err, std::fabs(g.pressure_gradient[c] - lin(x, c + 3)));
    }
    err = std::max(err, std::fabs(g.void_fraction - lin(x, 6)));
    err = std::max(err, std::fabs(g.density - lin(x, 7)));
  }
  std::printf("[gas] interpolation of linear fields: max error %.2e\n", err);
  EXPECT_LT(err, 1e-13);
}

// 6c. The drag on the particles and its reaction on the gas balance to round-off (for the same
// gas velocity), with no-slip and moving walls, the inlet, the outlet and periodic sides in the
// stencils. Reference: Newton's third law, sum_p F_p,drag + gas + boundary faces = 0.
TEST(GasVerification, DragMomentumBalancesToRoundOff) {
  for (SideWall y : {SideWall::no_slip, SideWall::periodic, SideWall::free_slip}) {
    GasSolver s(small_box(SideWall::no_slip, y));
    randomise_gas(s, 21);
    Cloud cl = random_cloud(s.grid(), 2000, 13, 0.0);
    DragCoupling coupling(s.layout());
    std::vector<Eigen::Vector3d> force(cl.x.size());
    s.exchange().clear();
    const double uw = s.config().boundaries.wall_velocity_z(0.0);
    const CouplingTotals tot = coupling.apply(s.fields(), s.config().gas, uw, DragSettings{},
                                              ParticleView{cl.x, cl.v, cl.r}, force, &s.exchange());
    const Eigen::Vector3d gas = gas_momentum_from_exchange(s.layout(), s.exchange(), s.fields());
    const Eigen::Vector3d sum = tot.drag + gas + tot.to_boundaries;
    const double rel = sum.norm() / tot.drag.norm();
    std::printf(
        "[gas] drag balance (y walls %d): |drag + gas + boundaries| / |drag| = %.2e, "
        "boundary share %.2e\n",
        int(y), rel, tot.to_boundaries.norm() / tot.drag.norm());
    EXPECT_LT(rel, 1e-12);
  }
  // Away from every boundary the gas takes all of it.
  GasSolver s(small_box(SideWall::no_slip, SideWall::no_slip));
  randomise_gas(s, 3);
  Cloud cl;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int p = 0; p < 200; ++p) {
    cl.x.emplace_back(3e-3 + 4e-3 * u(rng), 1.5e-3 + 1.5e-3 * u(rng), 3e-3 + 6e-3 * u(rng));
    cl.v.emplace_back(u(rng), u(rng), u(rng));
    cl.r.push_back(2.5e-4);
  }
  DragCoupling coupling(s.layout());
  std::vector<Eigen::Vector3d> force(cl.x.size());
  s.exchange().clear();
  const CouplingTotals tot = coupling.apply(s.fields(), s.config().gas, 0.07, DragSettings{},
                                            ParticleView{cl.x, cl.v, cl.r}, force, &s.exchange());
  const Eigen::Vector3d gas = gas_momentum_from_exchange(s.layout(), s.exchange(), s.fields());
  EXPECT_EQ(tot.to_boundaries.norm(), 0.0);
  EXPECT_LT((tot.drag + gas).norm() / tot.drag.norm(), 1e-13);
}

// 6c'. The same balance with the case files' square-filter weights (a quarter-cell filter), which
// the reaction shares with the interpolation. Reference: Newton's third law.
TEST(GasVerification, DragMomentumBalancesWithTheSquareFilter) {
  GasSolver s(small_box(SideWall::no_slip, SideWall::periodic));
  randomise_gas(s, 5);
  Cloud cl = random_cloud(s.grid(), 2000, 17, 0.0);
  DragCoupling coupling(s.layout());
  std::vector<Eigen::Vector3d> force(cl.x.size());
  s.exchange().clear();
  DragSettings settings;
  const auto& h = s.grid().cells().spacing;
  settings.interpolation_filter_width = 0.25 * std::min({h[0], h[1], h[2]});
  const double uw = s.config().boundaries.wall_velocity_z(0.0);
  const CouplingTotals tot =
      coupling.apply(s.fields(), s.config().gas, uw, settings, ParticleView{cl.x, cl.v, cl.r}, force, &s.exchange());
  const Eigen::Vector3d gas = gas_momentum_from_exchange(s.layout(), s.exchange(), s.fields());
  const double rel = (tot.drag + gas + tot.to_boundaries).norm() / tot.drag.norm();
  std::printf("[gas] drag balance with the square filter: %.2e\n", rel);
  EXPECT_LT(rel, 1e-12);
}

// 6d. Sub-cycling: the impulse of every DEM sub-step reaches the gas. Reference: the sum over
// sub-steps of dt_s * sum_p F_p,s(drag), computed directly.
TEST(GasVerification, DragAccumulatorConservesSubstepImpulse) {
  GasSolver s(small_box(SideWall::no_slip, SideWall::periodic));
  randomise_gas(s, 8);
  Cloud cl = random_cloud(s.grid(), 500, 4, 0.0);
  DragCoupling coupling(s.layout());
  DragAccumulator acc(s.grid());
  std::vector<Eigen::Vector3d> force(cl.x.size());
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero(), boundary = Eigen::Vector3d::Zero();
  const double dts[] = {1e-6, 2e-6, 1.5e-6, 0.5e-6};
  for (double dt : dts) {
    for (auto& v : cl.v) v += Eigen::Vector3d(0.01, -0.02, 0.3);  // the particles move on
    for (auto& x : cl.x) x.z() += 1e-5;
    const CouplingTotals tot =
        acc.add_substep(coupling, s.fields(), s.config().gas, 0.07, DragSettings{},
                        ParticleView{cl.x, cl.v, cl.r}, force, dt);
    impulse += dt * tot.drag;
    boundary += dt * tot.to_boundaries;
  }
  acc.average_into(s.exchange());
  const Eigen::Vector3d gas =
      acc.time() * gas_momentum_from_exchange(s.layout(), s.exchange(), s.fields());
  const double rel = (impulse + gas + boundary).norm() / impulse.norm();
  std::printf("[gas] sub-cycled impulse balance: relative error %.2e over %.1e s\n", rel,
              acc.time());
  EXPECT_NEAR(acc.time(), 5e-6, 1e-20);
  EXPECT_LT(rel, 1e-12);
}

// The -2/3 mu div(u) term of eq. 4. Creeping flow up a column whose void fraction varies along
// z makes div(u) = d(U/eps)/dz large; the steady 1-D momentum balance is
//   eps dp/dz = 4/3 mu w'' - rho w w' (+ eps rho g, here g = 0),  w = U / eps(z),
// the 4/3 = 2 - 2/3 coming from the deviatoric normal stress. Reference: that balance integrated
// by Simpson's rule with the analytic eps(z) between two interior cell centres. A missing
// -2/3 term would change the viscous part by 1/4. Tolerance 1 %.
TEST(GasVerification, ViscousNormalStressFollowsEquation4) {
  GasConfig c;
  const int nz = 80;
  const double h = 0.5e-3, H = nz * h, U = 0.01, mu = 0.01;
  c.grid.cells = {1, 1, nz};
  c.grid.spacing = Eigen::Vector3d(1e-3, 1e-3, h);
  c.gas.viscosity = mu;  // viscous >> inertial, the inertial part is kept in the reference anyway
  c.boundaries.x_walls = SideWall::free_slip;
  c.boundaries.y_walls = SideWall::free_slip;
  c.boundaries.inlet_superficial_velocity = [U](double) { return U; };
  c.gravity = no_gravity;
  GasSolver s(c);
  auto eps = [H](double z) { return 0.7 + 0.25 * std::cos(2 * std::numbers::pi * z / H); };
  for (int k = 0; k < nz; ++k) s.void_fraction()(0, 0, k) = eps((k + 0.5) * h);
  s.initialise(0.0);
  // Short steps keep the time term comparable with the viscous links in a_P (SIMPLEC converges
  // slowly when viscous links dominate); 100 steps are many acoustic times of the column.
  for (int n = 0; n < 100; ++n) s.step(n * 1e-4, 1e-4);
  const int k0 = 16, k1 = 56;
  const double dp = s.fields().pressure(0, 0, k1) - s.fields().pressure(0, 0, k0);
  const double rho = s.fields().density(0, 0, 40);
  auto dpdz = [&](double z, double visc) {
    const double k = 2 * std::numbers::pi / H;
    const double e = eps(z), e1 = -0.25 * k * std::sin(k * z), e2 = -0.25 * k * k * std::cos(k * z);
    const double w = U / e, w1 = -U * e1 / (e * e),
                 w2 = U * (2 * e1 * e1 / (e * e * e) - e2 / (e * e));
    return (visc * mu * w2 - rho * w * w1) / e;
  };
  auto integrate = [&](double visc) {
    const double za = (k0 + 0.5) * h, zb = (k1 + 0.5) * h;
    const int n = 2000;
    const double dz = (zb - za) / n;
    double sum = dpdz(za, visc) + dpdz(zb, visc);
    for (int q = 1; q < n; ++q) sum += (q % 2 ? 4.0 : 2.0) * dpdz(za + q * dz, visc);
    return sum * dz / 3.0;
  };
  const double ref = integrate(4.0 / 3.0), without = integrate(1.0);
  std::printf(
      "[gas] viscous normal stress: dp = %.6f Pa, reference %.6f Pa (without -2/3 mu div u: "
      "%.6f), deviation %.3e\n",
      dp, ref, without, dp / ref - 1.0);
  EXPECT_NEAR(dp / ref, 1.0, 0.01);
  EXPECT_GT(std::fabs(without / ref - 1.0), 0.2);
}
