// Hard cases for the gas (issue 6, item 5). Each must converge, adapt its step, or stop with a
// diagnosis (what, when, the residuals); never NaN, never silent garbage. Numbers found are
// printed and quoted in tests/hard/README.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/gas/kernels/ergun.hpp"
#include "framework/core/errors.hpp"

using namespace vb::gas;

namespace {

Eigen::Vector3d earth(double) { return Eigen::Vector3d(0, 0, -9.81); }

bool all_finite(const GasFields& f) {
  auto ok = [](const vb::GridField& g) {
    for (double v : g.values)
      if (!std::isfinite(v)) return false;
    return true;
  };
  return ok(f.pressure) && ok(f.density) && ok(f.velocity[0]) && ok(f.velocity[1]) && ok(f.velocity[2]);
}

// Beads on a regular lattice, n per cell and axis, filling the whole column.
struct Beads {
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
};

Beads lattice(const StaggeredGrid& g, std::array<int, 3> n, double radius) {
  Beads b;
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i)
        for (int c = 0; c < n[2]; ++c)
          for (int q = 0; q < n[1]; ++q)
            for (int a = 0; a < n[0]; ++a) {
              b.x.emplace_back((i + (a + 0.5) / n[0]) * g.h(0), (j + (q + 0.5) / n[1]) * g.h(1), (k + (c + 0.5) / n[2]) * g.h(2));
              b.v.emplace_back(Eigen::Vector3d::Zero());
              b.r.push_back(radius);
            }
  return b;
}

// A 1 x 1 x 20 column of 2 mm cells, periodic sides, filled with 0.5 mm beads, Gidaspow drag.
struct PackedColumn {
  GasConfig config;
  std::unique_ptr<GasSolver> solver;
  Beads beads;
  std::unique_ptr<DragCoupling> coupling;
  std::vector<Eigen::Vector3d> force;

  PackedColumn(std::function<double(double)> inlet, std::array<int, 3> per_cell, double floor) {
    config.grid.cells = {1, 1, 20};
    config.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
    config.boundaries.inlet_superficial_velocity = std::move(inlet);
    config.boundaries.x_walls = SideWall::periodic;
    config.boundaries.y_walls = SideWall::periodic;
    config.gravity = earth;
    solver = std::make_unique<GasSolver>(config);
    beads = lattice(solver->grid(), per_cell, 0.25e-3);
    VoidFractionSettings vf;
    vf.method = VoidFractionMethod::centroid;
    vf.minimum = floor;
    vb::GridField solid;
    compute_void_fraction(solver->layout(), vf, beads.x, beads.r, solid, solver->void_fraction());
    solver->initialise(0.0);
    coupling = std::make_unique<DragCoupling>(solver->layout());
    force.resize(beads.x.size());
  }
  // Gas steps of at most dt from t0 to t1, the drag recomputed once per interval of dt.
  AdvanceReport run(double t0, double t1, double dt) {
    AdvanceReport total;
    const ParticleView pv{beads.x, beads.v, beads.r};
    for (double t = t0; t < t1 - 1e-12; t += dt) {
      solver->exchange().clear();
      coupling->apply(solver->fields(), config.gas, 0.0, DragSettings{}, pv, force, &solver->exchange());
      const AdvanceReport a = solver->advance(t, t + dt);
      total.steps += a.steps;
      total.rejected += a.rejected;
    }
    return total;
  }
  // -dp/dz - rho g over the middle of the column, and the Ergun value at the measured U and eps.
  std::pair<double, double> pressure_gradient_and_ergun() const {
    const auto& f = solver->fields();
    const int k0 = 5, k1 = 15;
    const double dpdz = (f.pressure(0, 0, k1) - f.pressure(0, 0, k0)) / ((k1 - k0) * 2e-3);
    const double rho = 0.5 * (f.density(0, 0, k0) + f.density(0, 0, k1));
    const double U = solver->inlet_mass_flow() / (rho * 4e-6);
    return {-dpdz - rho * 9.81, ergun_pressure_gradient(U, f.void_fraction(0, 0, 10), rho, 5e-4, config.gas.viscosity)};
  }
};

}  // namespace

// 5a. Fluid steps at and beyond the convective CFL limit. A jet through a 3-D duct with a packed
// block (the gas accelerates to ~1 m/s interstitial in it). Implicit Euler has no CFL limit of
// its own, but the outer iterations may fail to converge at large Courant numbers; then advance()
// halves the step down to dt_min. Asserted: every case either converges with finite fields and a
// closed mass balance (reference: the integral of eq. 1, inflow = outflow at steady state), or
// stops with a RunError naming the time and the residuals, the fields left finite.
TEST(HardGas, StepsAtAndBeyondTheCflLimit) {
  const double U = 0.5, h = 2e-3, u_max = U / 0.45;
  for (double courant : {0.5, 1.0, 4.0, 20.0}) {
    GasConfig c;
    c.grid.cells = {6, 3, 12};
    c.grid.spacing = Eigen::Vector3d(h, h, h);
    c.boundaries.inlet_superficial_velocity = [U](double) { return U; };
    c.gravity = earth;
    const double dt = courant * h / u_max;
    c.solver.dt_max = dt;
    c.solver.dt_min = 1e-6;
    GasSolver s(c);
    for (int k = 0; k < 12; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 6; ++i) s.void_fraction()(i, j, k) = (k >= 4 && k <= 7) ? 0.45 : 1.0;
    s.initialise(0.0);
    s.commit_void_fraction_history();
    AdvanceReport a;
    std::string stopped;
    try {
      a = s.advance(0.0, 0.05);
    } catch (const vb::RunError& e) {
      stopped = e.what();
    }
    ASSERT_TRUE(all_finite(s.fields())) << "Courant " << courant;
    if (stopped.empty()) {
      const double in = s.inlet_mass_flow(), out = s.outlet_mass_flow();
      std::printf("[hard gas] Courant %.1f (dt = %.2e s): converged, %d steps, %d rejected, |in - out|/in = %.2e\n", courant, dt,
                  a.steps, a.rejected, std::fabs(in - out) / in);
      EXPECT_LT(std::fabs(in - out) / in, 1e-3) << "Courant " << courant;
    } else {
      std::printf("[hard gas] Courant %.1f: stopped: %s\n", courant, stopped.c_str());
      EXPECT_NE(stopped.find("t = "), std::string::npos) << stopped;
      EXPECT_NE(stopped.find("residual"), std::string::npos) << stopped;
    }
  }
}

// 5a'. With the step fixed (dt_min = dt_max, no adaptation) and too few iterations allowed, a
// large step cannot converge: it must stop with the time, the step and both residuals, and the
// state of the start of the step restored (finite, the mass unchanged).
TEST(HardGas, UnconvergedFixedStepStopsWithTheResiduals) {
  GasConfig c;
  c.grid.cells = {6, 3, 12};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.inlet_superficial_velocity = [](double t) { return t > 0 ? 2.0 : 0.0; };
  c.gravity = earth;
  c.solver.dt_max = c.solver.dt_min = 5e-3;
  c.solver.max_iterations = 2;
  GasSolver s(c);
  s.initialise(0.0);
  const double mass0 = s.gas_mass();
  std::string stopped;
  try {
    s.advance(0.0, 0.02);
  } catch (const vb::RunError& e) {
    stopped = e.what();
  }
  std::printf("[hard gas] fixed step 5 ms, 2 iterations: %s\n", stopped.c_str());
  ASSERT_FALSE(stopped.empty()) << "a 5 ms step at Courant 5 converged in 2 iterations";
  EXPECT_NE(stopped.find("from t = 0 s (dt = 0.005 s) did not converge in 2 iterations"), std::string::npos) << stopped;
  EXPECT_NE(stopped.find("mass residual"), std::string::npos);
  EXPECT_TRUE(all_finite(s.fields()));
  EXPECT_EQ(s.gas_mass(), mass0);
}

// 5b. Void fraction at the packing floor: 4 x 4 x 6 = 96 beads of 0.5 mm per 2 mm cell would
// give eps = 1 - 96 (pi/6) d^3 / h^3 = 0.2146, below any real packing; the deposition clamps it
// at the floor (0.37, the reference case's value) and the gas must still step at the paper's
// 1e-4 s. The floor caps eps in the gas equations and in beta, but every bead still feels (and
// returns) its drag, so the momentum sink is K = beta(0.37)/(1 - 0.37) * phi with the beads'
// true solid fraction phi = 0.7854. Reference: Ergun at eps = 0.37 (Ergun 1952, Chem. Eng. Prog.
// 48:89; Gidaspow's dense branch is Ergun's) scaled by phi / (1 - 0.37); 5 %.
TEST(HardGas, VoidFractionAtThePackingFloor) {
  PackedColumn col([](double) { return 0.2; }, {4, 4, 6}, 0.37);
  for (int k = 0; k < 20; ++k) ASSERT_EQ(col.solver->void_fraction()(0, 0, k), 0.37);
  const AdvanceReport a = col.run(0.0, 0.02, 1e-4);
  ASSERT_TRUE(all_finite(col.solver->fields()));
  const auto [sim, ergun_floor] = col.pressure_gradient_and_ergun();
  const double phi = 96 * std::numbers::pi / 6 * std::pow(5e-4, 3) / std::pow(2e-3, 3);
  const double reference = ergun_floor * phi / (1 - 0.37);
  std::printf("[hard gas] packing floor eps = 0.37 (true solid fraction %.4f), U = 0.2 m/s: -dp/dz - rho g = %.1f Pa/m, "
              "reference %.1f (%+.2e), %d steps, %d rejected\n", phi, sim, reference, sim / reference - 1, a.steps, a.rejected);
  EXPECT_NEAR(sim / reference, 1.0, 0.05);
}

// 5c. A sudden jump of the inlet from 0 to 3 Umf = 0.66 m/s (Umf = 0.22 m/s, docs/CASE.md) into a
// packed column (72 beads per cell, eps = 0.4109). The solver must take the jump (adapting its
// step if it needs to) and settle on the fixed-bed pressure gradient of the new velocity.
// Reference: Ergun (1952) at the measured U and eps; 5 %.
TEST(HardGas, InletJumpFromZeroToThreeUmf) {
  PackedColumn col([](double t) { return t < 0.005 ? 0.0 : 3 * 0.22; }, {6, 4, 3}, 0.0);
  const AdvanceReport a = col.run(0.0, 0.03, 1e-4);
  ASSERT_TRUE(all_finite(col.solver->fields()));
  const auto [sim, ergun] = col.pressure_gradient_and_ergun();
  std::printf("[hard gas] inlet jump 0 -> 0.66 m/s: -dp/dz - rho g = %.0f Pa/m, Ergun %.0f (%+.2e), %d steps, %d rejected\n", sim,
              ergun, sim / ergun - 1, a.steps, a.rejected);
  EXPECT_NEAR(sim / ergun, 1.0, 0.05);
}

// 7 (the gas side). A NaN or Inf handed to the gas (void fraction from the deposition, drag from
// the coupling) is caught before the step that would use it, naming the cell or face and the
// time, with the fields left as they were.
TEST(HardGas, NonFiniteInputIsNamedByCellAndTime) {
  GasConfig c;
  c.grid.cells = {6, 3, 12};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  c.gravity = earth;
  GasSolver s(c);
  s.initialise(0.0);
  s.advance(0.0, 1e-4);
  s.void_fraction()(2, 1, 5) = std::nan("");
  std::string msg;
  try {
    s.advance(1e-4, 2e-4);
  } catch (const vb::RunError& e) {
    msg = e.what();
  }
  std::printf("[hard gas] NaN void fraction: %s\n", msg.c_str());
  EXPECT_NE(msg.find("non-finite void fraction nan at cell (2, 1, 5) at t = 0.0001 s"), std::string::npos) << msg;
  EXPECT_TRUE(all_finite(s.fields()));
  s.void_fraction()(2, 1, 5) = 1.0;
  s.exchange().source[2](3, 0, 7) = std::numeric_limits<double>::infinity();
  msg.clear();
  try {
    s.advance(1e-4, 2e-4);
  } catch (const vb::RunError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("non-finite drag source S (z faces) inf at face (3, 0, 7)"), std::string::npos) << msg;
}
