// Gas solver building blocks: boundary ghost rules, the linear-solver interface, failure
// reporting, time-dependent boundary data and gravity, adaptive stepping, robustness at the
// paper's fluid step.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "framework/core/errors.hpp"

using namespace vb::gas;

namespace {

GasConfig box(SideWall x, SideWall y, double U = 0.2) {
  GasConfig c;
  c.grid.cells = {4, 3, 5};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.x_walls = x;
  c.boundaries.y_walls = y;
  c.boundaries.inlet_superficial_velocity = [U](double) { return U; };
  c.gravity = [](double) { return Eigen::Vector3d(0, 0, -9.81); };
  return c;
}

}  // namespace

TEST(GasBoundary, GhostRulesImplementTheBoundaryConditions) {
  GasConfig c = box(SideWall::no_slip, SideWall::free_slip, 0.3);
  c.boundaries.wall_velocity_z = [](double) { return 0.05; };
  GasSolver s(c);
  auto& f = s.fields();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int q = 0; q < 3; ++q)
    for (double& v : f.velocity[q].values) v = u(rng);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        f.pressure(i, j, k) = 101325.0 + 10 * u(rng);
        s.void_fraction()(i, j, k) = 0.5 + 0.4 * std::fabs(u(rng));
      }
  s.refresh(0.0);
  const auto& w = f.velocity[2];
  for (int k = 1; k <= 5; ++k)
    for (int j = 0; j < 3; ++j) {
      // No-slip x walls moving at 0.05 m/s along z: the wall value (mean of ghost and first node)
      // is 0.05.
      EXPECT_NEAR(0.5 * (w(-1, j, k) + w(0, j, k)), 0.05, 1e-15);
      EXPECT_NEAR(0.5 * (w(4, j, k) + w(3, j, k)), 0.05, 1e-15);
    }
  for (int k = 0; k < 5; ++k)
    for (int i = 1; i < 4; ++i) {
      EXPECT_EQ(f.velocity[0](i, -1, k), f.velocity[0](i, 0, k));  // free-slip y walls
      EXPECT_EQ(f.velocity[1](i, 0, k), 0.0);                      // impermeable
      EXPECT_EQ(f.velocity[1](i, 3, k), 0.0);
    }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(w(i, j, 0) * f.void_fraction(i, j, 0), 0.3, 1e-15);  // superficial U at the inlet
      EXPECT_NEAR(0.5 * (f.pressure(i, j, 5) + f.pressure(i, j, 4)), 101325.0, 1e-9);
      EXPECT_NEAR(0.5 * (f.velocity[0](1, j, -1) + f.velocity[0](1, j, 0)), 0.0,
                  1e-15);                                         // no tangential inflow
      EXPECT_EQ(f.velocity[0](1, j, 5), f.velocity[0](1, j, 4));  // zero gradient at the outlet
    }
  // Periodic: halos wrap.
  GasSolver p(box(SideWall::periodic, SideWall::periodic));
  auto& g = p.fields();
  for (double& v : g.velocity[0].values) v = u(rng);
  p.refresh(0.0);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(g.velocity[0](4, j, k), g.velocity[0](0, j, k));
      EXPECT_EQ(g.velocity[0](-1, j, k), g.velocity[0](3, j, k));
      EXPECT_EQ(g.velocity[0](1, -1, k), g.velocity[0](1, 2, k));
    }
}

namespace {

// A 3-D convection-diffusion operator on n^3 cells with Dirichlet sides (symmetric if c = 0).
void convection_diffusion(int n, double conv, StencilMatrix& m) {
  const std::size_t rows = std::size_t(n) * n * n;
  auto id = [n](int i, int j, int k) { return int((std::size_t(k) * n + j) * n + i); };
  std::vector<std::array<int, 6>> links(rows);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int q[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                             {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (int l = 0; l < 6; ++l) {
          const bool in = q[l][0] >= 0 && q[l][0] < n && q[l][1] >= 0 && q[l][1] < n &&
                          q[l][2] >= 0 && q[l][2] < n;
          links[id(i, j, k)][l] = in ? id(q[l][0], q[l][1], q[l][2]) : -1;
        }
      }
  m.build(rows, links);
  m.set_zero();
  for (std::size_t r = 0; r < rows; ++r) {
    m.add_diagonal(r, 6.0 + 0.01 + 3.0 * conv);
    for (int l = 0; l < 6; ++l)
      if (links[r][l] >= 0) m.add_link(r, l, -1.0 - (l % 2 == 0 ? conv : 0.0));
    m.rhs()[Eigen::Index(r)] = std::sin(0.1 * double(r));
  }
}

}  // namespace

TEST(GasLinearSolver, KrylovSolversAgreeWithADirectSolve) {
  for (double conv : {0.0, 0.8}) {
    StencilMatrix m;
    convection_diffusion(10, conv, m);
    Eigen::SparseMatrix<double> a = m.matrix();
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(a);
    const Eigen::VectorXd ref = lu.solve(m.rhs());
    std::vector<LinearSolverSettings> settings = {
        {KrylovMethod::bicgstab, Preconditioner::ilut, 1e-10, 1000},
        {KrylovMethod::bicgstab, Preconditioner::diagonal, 1e-10, 1000},
        {KrylovMethod::bicgstab, Preconditioner::dilu, 1e-10, 1000},
        {KrylovMethod::bicgstab, Preconditioner::multigrid, 1e-10, 1000}};
    if (conv == 0.0) settings.push_back({KrylovMethod::cg, Preconditioner::diagonal, 1e-10, 1000});
    for (const auto& st : settings) {
      auto solver = make_linear_solver(st, {10, 10, 10});
      Eigen::VectorXd x = Eigen::VectorXd::Zero(ref.size());
      const LinearSolveResult r = solver->solve(m.matrix(), m.rhs(), x);
      EXPECT_TRUE(r.converged) << solver->name();
      EXPECT_LT((x - ref).norm() / ref.norm(), 1e-8) << solver->name();
    }
  }
}

// The multigrid preconditioner must pay for itself on a Poisson-like pressure system: far fewer
// iterations than Jacobi, also when reused with new values on the same pattern.
TEST(GasLinearSolver, MultigridCutsIterationsOnAPoissonSystem) {
  StencilMatrix m;
  convection_diffusion(24, 0.0, m);
  auto diag = make_linear_solver({KrylovMethod::bicgstab, Preconditioner::diagonal, 1e-8, 2000});
  auto mg = make_linear_solver({KrylovMethod::bicgstab, Preconditioner::multigrid, 1e-8, 2000},
                               {24, 24, 24});
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(m.rhs().size()), x2 = x1;
  const int n_diag = diag->solve(m.matrix(), m.rhs(), x1).iterations;
  const int n_mg = mg->solve(m.matrix(), m.rhs(), x2).iterations;
  EXPECT_LT(3 * n_mg, n_diag) << n_mg << " vs " << n_diag;
  EXPECT_LT((x1 - x2).norm() / x1.norm(), 1e-6);
  // Same pattern, new values: the cached hierarchy is rebuilt from the new matrix.
  for (std::size_t r = 0; r < m.rows(); ++r) m.add_diagonal(r, 1.0);
  Eigen::VectorXd ref = Eigen::VectorXd::Zero(m.rhs().size());
  diag->solve(m.matrix(), m.rhs(), ref);
  x2.setZero();
  EXPECT_TRUE(mg->solve(m.matrix(), m.rhs(), x2).converged);
  EXPECT_LT((x2 - ref).norm() / ref.norm(), 1e-6);
}

TEST(GasLinearSolver, StencilMatrixMergesRepeatedAndSelfLinks) {
  // Row 0 links to itself (a periodic axis of one cell) and twice to row 1 (two cells).
  StencilMatrix m;
  m.build(2, {std::array<int, 6>{0, 0, 1, 1, -1, -1}, std::array<int, 6>{0, 0, -1, -1, -1, -1}});
  m.set_zero();
  m.add_diagonal(0, 5.0);
  for (int l = 0; l < 4; ++l) m.add_link(0, l, -1.0);
  m.add_diagonal(1, 3.0);
  EXPECT_EQ(m.matrix().nonZeros(), 4);  // (0,0), (0,1), (1,0), (1,1)
  EXPECT_DOUBLE_EQ(m.matrix().coeff(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(m.matrix().coeff(0, 1), -2.0);
}

TEST(GasSolver, UnconvergedStepThrowsRunErrorAndRestoresTheState) {
  GasConfig c = box(SideWall::no_slip, SideWall::no_slip);
  c.solver.max_iterations = 1;
  c.solver.mass_tolerance = 1e-15;
  c.solver.momentum_tolerance = 1e-15;
  GasSolver s(c);
  s.initialise(0.0);
  const std::vector<double> p0 = s.fields().pressure.values;
  try {
    s.step(0.5, 1e-4);
    FAIL() << "expected vb::RunError";
  } catch (const vb::RunError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("t = 0.5 s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("mass residual"), std::string::npos) << msg;
    EXPECT_NE(msg.find("momentum residual"), std::string::npos) << msg;
  }
  EXPECT_EQ(s.fields().pressure.values, p0);
  const StepReport r = s.try_step(0.5, 1e-4);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(std::isfinite(r.mass_residual));
}

TEST(GasSolver, BoundaryDataAndGravityAreEvaluatedAtTheStepEndTime) {
  GasConfig c = box(SideWall::no_slip, SideWall::no_slip);
  std::vector<double> tg, tu;
  c.gravity = [&tg](double t) {
    tg.push_back(t);
    return Eigen::Vector3d(0, 0, -9.81);
  };
  c.boundaries.inlet_superficial_velocity = [&tu](double t) {
    tu.push_back(t);
    return 0.1 + t;
  };
  GasSolver s(c);
  tg.clear();
  tu.clear();
  s.step(0.25, 1e-4);
  ASSERT_FALSE(tg.empty());
  for (double t : tg) EXPECT_DOUBLE_EQ(t, 0.25 + 1e-4);
  for (double t : tu) EXPECT_DOUBLE_EQ(t, 0.25 + 1e-4);
  EXPECT_NEAR(s.inlet_mass_flow(), (0.1 + 0.25 + 1e-4) * s.fields().density(0, 0, 0) * 4 * 3 * 4e-6,
              1e-6 * s.inlet_mass_flow());  // density varies slightly across the inlet
}

// Moving-frame gravity g(t) = -9.81 + A w^2 sin(w t) (paper Method 1, A = 4.5 mm, f = 5 Hz)
// reaches the gas: a closed column at rest carries the hydrostatic pressure of the current g.
TEST(GasSolver, OscillatingGravityDrivesTheHydrostaticPressure) {
  GasConfig c;
  c.grid.cells = {1, 1, 20};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.x_walls = SideWall::free_slip;
  c.boundaries.y_walls = SideWall::free_slip;
  const double w = 2 * std::numbers::pi * 5.0, A = 4.5e-3;
  auto gz = [w, A](double t) { return -9.81 + A * w * w * std::sin(w * t); };
  // The framework's moving-frame gravity of a shaker at delta = A sin(w t): g0 - delta'' e_z.
  c.gravity = gravity_from(std::make_shared<vb::MovingFrameGravity>(
      Eigen::Vector3d(0, 0, -9.81), std::make_shared<vb::SinusoidalLaw>(A, 5.0, 0.0),
      Eigen::Vector3d(0, 0, 1)));
  GasSolver s(c);
  s.initialise(0.0);
  const double dt = 1e-3;
  double t = 0.0;
  for (int n = 0; n < 60; ++n, t += dt) {
    s.step(t, dt);
    const double dp = s.fields().pressure(0, 0, 0) - c.boundaries.outlet_pressure;
    const double expect =
        -s.fields().density(0, 0, 10) * gz(t + dt) * 39e-3;  // centre of cell 0 to the top
    EXPECT_NEAR(dp, expect, 0.01 * 9.81 * 1.2 * 39e-3) << "t = " << t + dt;
  }
}

TEST(GasSolver, UniformFlowIsPreservedByEveryConvectionScheme) {
  for (auto scheme : {ConvectionScheme::upwind, ConvectionScheme::van_leer, ConvectionScheme::smart,
                      ConvectionScheme::minmod}) {
    GasConfig c = box(SideWall::free_slip, SideWall::periodic, 0.4);
    c.gravity = [](double) { return Eigen::Vector3d::Zero(); };
    c.solver.convection = scheme;
    GasSolver s(c);
    s.initialise(0.0);
    for (int n = 0; n < 10; ++n) s.step(n * 1e-4, 1e-4);
    const auto& f = s.fields();
    for (int k = 1; k <= 5; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
          EXPECT_NEAR(f.velocity[2](i, j, k), 0.4, 1e-6);
          EXPECT_NEAR(f.velocity[0](std::min(i, 3), j, std::min(k, 4)), 0.0, 1e-9);
        }
  }
}

TEST(GasSolver, AdvanceTakesAdaptiveStepsAndEndsExactly) {
  GasConfig c = box(SideWall::no_slip, SideWall::no_slip);
  c.solver.dt_max = 1e-4;
  GasSolver s(c);
  s.initialise(0.0);
  const AdvanceReport r = s.advance(0.0, 1e-3);
  EXPECT_EQ(r.steps, 10);
  EXPECT_EQ(r.rejected, 0);
  // A column started far from equilibrium with few iterations allowed: long steps fail and are
  // halved, and the advance still ends at t1.
  GasConfig h;
  h.grid.cells = {1, 1, 50};
  h.grid.spacing = Eigen::Vector3d(1.0, 1.0, 20.0);
  h.boundaries.x_walls = SideWall::free_slip;
  h.boundaries.y_walls = SideWall::free_slip;
  h.solver.max_iterations = 8;
  h.solver.dt_max = 20.0;
  h.solver.dt_min = 1e-3;
  GasSolver q(h);
  for (int k = 0; k < 50; ++k) q.fields().pressure(0, 0, k) = 101325.0;
  q.refresh(0.0);
  const AdvanceReport r2 = q.advance(0.0, 40.0);
  EXPECT_GT(r2.rejected, 0);
  EXPECT_GE(r2.steps, 2);
  // dt_min reached without convergence: RunError.
  h.solver.dt_min = 10.0;
  GasSolver z(h);
  for (int k = 0; k < 50; ++k) z.fields().pressure(0, 0, k) = 101325.0;
  z.refresh(0.0);
  EXPECT_THROW(z.advance(0.0, 40.0), vb::RunError);
}

// A packed bed (eps ~ 0.4, floor 0.37) of the paper's particles fluidised above U_mf at the
// paper's fluid step of 1e-4 s, with the full explicit coupling each step.
TEST(GasSolver, PackedBedIsStableAtThePaperFluidStep) {
  GasConfig c;
  c.grid.cells = {8, 5, 16};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  c.gravity = [](double) { return Eigen::Vector3d(0, 0, -9.81); };
  GasSolver s(c);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
  // Solid fraction ~0.6 in the lower 20 mm: 20 * 16 * 10 mm^3 * 0.6 / V_p = 29300 beads.
  for (int p = 0; p < 29300; ++p) {
    x.emplace_back(16e-3 * u(rng), 10e-3 * u(rng), 2e-3 + 20e-3 * u(rng));
    v.emplace_back(0.0, 0.0, 0.0);
    r.push_back(2.5e-4);
  }
  VoidFractionSettings vf;  // DPVM, 0.5 mm filter, floor 0.37
  vb::GridField solid;
  compute_void_fraction(s.layout(), vf, x, r, solid, s.void_fraction());
  s.initialise(0.0);
  DragCoupling coupling(s.layout());
  std::vector<Eigen::Vector3d> force(x.size());
  int iters = 0;
  for (int n = 0; n < 20; ++n) {
    s.exchange().clear();
    coupling.apply(s.fields(), c.gas, 0.0, DragSettings{}, ParticleView{x, v, r}, force,
                   &s.exchange());
    const StepReport rep = s.step(n * 1e-4, 1e-4);
    iters += rep.iterations;
  }
  double emin = 1.0;
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 8; ++i) emin = std::min(emin, s.void_fraction()(i, j, k));
  std::printf("[gas] packed bed at dt = 1e-4 s: min eps %.3f, %.1f outer iterations per step\n",
              emin, iters / 20.0);
  EXPECT_LT(emin, 0.45);
  for (double p : s.fields().pressure.values) ASSERT_TRUE(std::isfinite(p));
  // The bed carries (most of) its weight at U = 0.3 > U_mf: drag balances gravity to tens of %.
  Eigen::Vector3d ftot = Eigen::Vector3d::Zero();
  for (const auto& f : force) ftot += f;
  const double weight = 29300 * 2500.0 * std::numbers::pi / 6 * 1.25e-10 * 9.81;
  EXPECT_GT(ftot.z(), 0.5 * weight);
}

// SIMPLE and SIMPLEC are two ways to iterate to the same discrete equations: converged steps
// agree to the tolerances.
TEST(GasSolver, SimpleAndSimplecConvergeToTheSameStep) {
  std::vector<double> w[2];
  for (int v = 0; v < 2; ++v) {
    GasConfig c = box(SideWall::no_slip, SideWall::periodic, 0.2);
    c.solver.mass_tolerance = 1e-9;
    c.solver.momentum_tolerance = 1e-7;
    c.solver.max_iterations = 200;
    if (v == 1) {
      c.solver.coupling = PressureCoupling::simple;
      c.solver.pressure_relaxation = 0.5;
      c.solver.momentum_relaxation = 0.8;
    }
    GasSolver s(c);
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) s.void_fraction()(i, j, k) = 0.5 + 0.1 * i + 0.05 * k;
    s.initialise(0.0);
    for (int n = 0; n < 5; ++n) s.step(n * 1e-3, 1e-3);
    w[v] = s.fields().velocity[2].values;
  }
  double diff = 0.0;
  for (std::size_t q = 0; q < w[0].size(); ++q) diff = std::max(diff, std::fabs(w[0][q] - w[1][q]));
  EXPECT_LT(diff, 1e-5);  // m/s, on velocities of ~0.3 m/s
}
