// The finite-volume coefficients of the gas step (components/gas/kernels/finite_volume.hpp) and
// the structured pressure solvers (components/gas/pressure_solver.hpp). Expected values are
// worked by hand from the formulas named in the kernel header.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include "components/gas/gas_solver.hpp"
#include "components/gas/kernels/finite_volume.hpp"
#include "components/gas/pressure_solver.hpp"
#include "components/gas/structured_multigrid.hpp"

using namespace vb::gas;

TEST(GasFvKernels, MassFluxUsesTheFaceMeansOfEpsAndRho) {
  // eps_f = (0.4 + 0.6) / 2 = 0.5, rho_f = (1.2 + 1.0) / 2 = 1.1: 0.5 * 1.1 * 0.3 * 4e-6.
  EXPECT_DOUBLE_EQ(fv::mass_flux(0.4, 0.6, 1.2, 1.0, 0.3, 4e-6), 0.5 * 1.1 * 0.3 * 4e-6);
  EXPECT_DOUBLE_EQ(fv::face_mean(0.4, 0.6), 0.5);
}

TEST(GasFvKernels, MassImbalanceIsStorageplusNetOutflow) {
  // (0.5 * 1.2 - 0.4 * 1.2) * 8e-9 / 1e-4 = 9.6e-6 kg/s of storage; outflows 1e-6 - 2e-6 + 3e-6.
  const double s = fv::mass_imbalance(0.5, 1.2, 0.4, 1.2, 8e-9, 1e4, 1e-6, -2e-6, 3e-6);
  EXPECT_NEAR(s, 9.6e-6 + 2e-6, 1e-18);
  // A steady cell whose inflow equals its outflow is balanced.
  EXPECT_EQ(fv::mass_imbalance(0.4, 1.2, 0.4, 1.2, 8e-9, 1e4, 0.0, 0.0, 0.0), 0.0);
}

TEST(GasFvKernels, MomentumLinkIsDiffusionPlusUpwindInflow) {
  // Patankar's upwind scheme: the neighbour's link carries the inflow only.
  EXPECT_DOUBLE_EQ(fv::momentum_link(2.0, 3.0), 2.0);   // outflow: diffusion only
  EXPECT_DOUBLE_EQ(fv::momentum_link(2.0, -3.0), 5.0);  // inflow 3 from the neighbour
  // The outward flux through a control-volume face is the mean of the two straddling fluxes,
  // with the sign of the side.
  EXPECT_DOUBLE_EQ(fv::outward_flux(+1, 1.0, 3.0), 2.0);
  EXPECT_DOUBLE_EQ(fv::outward_flux(-1, 1.0, 3.0), -2.0);
  // a0 = mean of eps0 rho0 times V / dt.
  EXPECT_DOUBLE_EQ(fv::momentum_time_coefficient(0.4, 0.6, 8e-9, 1e4), 0.5 * 8e-9 * 1e4);
}

TEST(GasFvKernels, DeferredCorrectionIsZeroForUpwindAndExactForLinearData) {
  // Linear data u = 1, 2, 3 (upstream-upstream, upwind, downwind): every limiter gives the exact
  // face value 2.5, so the correction moves -F (2.5 - 2) to the right-hand side.
  for (auto s : {ConvectionScheme::smart, ConvectionScheme::van_leer, ConvectionScheme::minmod})
    EXPECT_DOUBLE_EQ(fv::deferred_correction(s, 2.0, 1.0, 2.0, 3.0), -2.0 * 0.5);
  EXPECT_EQ(fv::deferred_correction(ConvectionScheme::upwind, 2.0, 1.0, 2.0, 3.0), 0.0);
  // At a local extremum the limiters fall back to upwind.
  EXPECT_EQ(fv::deferred_correction(ConvectionScheme::smart, 2.0, 3.0, 2.0, 3.0), 0.0);
}

TEST(GasFvKernels, HighFaceCorrectionPicksTheUpwindSideAndServesBothRows) {
  // Velocities at nodes -1, 0, +1, +2 along the axis; the face lies between nodes 0 and +1.
  const double um1 = 1.0, u0 = 2.0, up1 = 3.0, up2 = 4.5;
  for (auto s : {ConvectionScheme::smart, ConvectionScheme::van_leer, ConvectionScheme::minmod}) {
    // Outflow from node 0: node 0 is upwind, -1 upstream of it, +1 downwind.
    EXPECT_EQ(fv::high_face_correction(s, 2.0, um1, u0, up1, up2), fv::deferred_correction(s, 2.0, um1, u0, up1));
    // Inflow: node +1 is upwind, +2 upstream of it, 0 downwind.
    EXPECT_EQ(fv::high_face_correction(s, -2.0, um1, u0, up1, up2), fv::deferred_correction(s, -2.0, up2, up1, u0));
    // The row above sees the face as its low face, with outward flow -F and the same three
    // nodes along the flow: exactly the negated correction.
    for (double F : {2.0, -2.0, 1e-7, -3.3}) {
      const bool in = F < 0.0;  // inflow through the high face of node 0
      const double above = fv::deferred_correction(s, -F, in ? up2 : um1, in ? up1 : u0, in ? u0 : up1);
      EXPECT_EQ(fv::high_face_correction(s, F, um1, u0, up1, up2), -above);
    }
  }
  // No flow, no correction; upwind never corrects.
  EXPECT_EQ(fv::high_face_correction(ConvectionScheme::smart, 0.0, um1, u0, up1, up2), 0.0);
  EXPECT_EQ(fv::high_face_correction(ConvectionScheme::upwind, 2.0, um1, u0, up1, up2), 0.0);
}

#if defined(__SSE2__) && defined(__x86_64__)
// The two-lane SMART face correction of the face pass (gas_solver.cpp high_faces) is the scalar
// high_face_correction() bitwise in each lane (signs of zero included), for random velocities and
// flows and the special cases: no flow (+0 and -0), a flat downstream difference (r = inf or NaN
// computed and dropped), equal upstream and upwind values (r = 0), every branch of the limiter.
TEST(GasFvKernels, TwoLaneSmartCorrectionIsTheScalarOneBitwise) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int flat = 0, cases = 0;
  auto bits = [](double x) { std::uint64_t b; std::memcpy(&b, &x, 8); return b; };
  for (int n = 0; n < 20000; ++n) {
    double F[2], v[4][2];
    for (int l = 0; l < 2; ++l) {
      F[l] = n % 17 == 0 ? (l ? -0.0 : 0.0) : u(rng) * 1e-4;
      for (auto& w : v) w[l] = u(rng);
      const int kind = (n + l) % 5;
      if (kind == 1) v[2][l] = v[1][l];  // flat downstream difference (outflow)
      if (kind == 2) v[0][l] = v[1][l];  // upstream equals upwind (outflow: r = 0)
      if (kind == 3) v[1][l] = v[2][l];  // flat for inflow as well
      if (kind == 4) v[3][l] = v[2][l];  // inflow: r = 0
    }
    const __m128d r = fv::smart_high_face_correction2(_mm_set_pd(F[1], F[0]), _mm_set_pd(v[0][1], v[0][0]),
                                                      _mm_set_pd(v[1][1], v[1][0]), _mm_set_pd(v[2][1], v[2][0]),
                                                      _mm_set_pd(v[3][1], v[3][0]));
    double out[2];
    _mm_storeu_pd(out, r);
    for (int l = 0; l < 2; ++l) {
      const double ref = fv::high_face_correction(ConvectionScheme::smart, F[l], v[0][l], v[1][l], v[2][l], v[3][l]);
      ASSERT_EQ(bits(out[l]), bits(ref)) << n << " lane " << l << ": " << out[l] << " vs " << ref;
      flat += v[1][l] == v[2][l];
      ++cases;
    }
  }
  EXPECT_GT(flat, cases / 4);  // the flat cases are there
}
#endif

TEST(GasFvKernels, ExplicitMomentumSourcesAddPressureGravityAndViscousParts) {
  // -eps A dp + eps rho g V + mu/3 A d(div u), added to rhs = 1.
  const double eps = 0.5, rho = 1.2, A = 4e-6, V = 8e-9, mu = 1.8e-5;
  const double r = fv::momentum_explicit_source(1.0, eps, rho, A, V, 100.0, 110.0, -9.81, mu, 2.0, 5.0);
  EXPECT_NEAR(r, 1.0 - eps * A * 10.0 + eps * rho * -9.81 * V + mu / 3.0 * A * 3.0, 1e-18);
}

TEST(GasFvKernels, PressureCorrectionCoefficients) {
  // d = eps_f A / (a_P - sum a_nb) (SIMPLEC), guarded against a zero denominator.
  EXPECT_DOUBLE_EQ(fv::velocity_correction_coefficient(0.5, 4e-6, 2e-3), 0.5 * 4e-6 / 2e-3);
  EXPECT_TRUE(std::isfinite(fv::velocity_correction_coefficient(0.5, 4e-6, 0.0)));
  EXPECT_DOUBLE_EQ(fv::pressure_time_coefficient(0.5, 1.2e-5, 8e-9, 1e4), 0.5 * 1.2e-5 * 8e-9 * 1e4);
  const double eps = 0.5, rho = 1.2, d = 1e-3, A = 4e-6, psi = 1.2e-5;
  const double cf = eps * rho * d * A, gc = eps * psi * 0.3 * A;
  // Outflow: the density correction of the row's own cell (upwind) goes on its diagonal ...
  const auto out = fv::pressure_face(eps, rho, d, A, psi, 0.3);
  EXPECT_DOUBLE_EQ(out.self, cf + gc);
  EXPECT_DOUBLE_EQ(out.neighbour, -cf);
  // ... inflow: on the neighbour's link. Either way the row sum is the compressible part alone.
  const auto in = fv::pressure_face(eps, rho, d, A, psi, -0.3);
  EXPECT_DOUBLE_EQ(in.self, cf);
  EXPECT_DOUBLE_EQ(in.neighbour, -cf - gc);
  EXPECT_NEAR(out.self + out.neighbour, gc, 1e-9 * gc);
  EXPECT_DOUBLE_EQ(fv::pressure_outlet(eps, rho, d, A), 2.0 * cf);
}

namespace {

// A pressure-correction-like system: variable face coefficients c = eps_L eps_R on the interior
// faces, the outlet on top (2 c to the diagonal), an upwind compressible part on +z faces and a
// small storage term; random right-hand side.
CellStencil pressure_like(std::array<int, 3> n, std::array<bool, 3> periodic, unsigned seed) {
  CellStencil a;
  a.resize(n, periodic);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> eps(a.rows());
  for (auto& e : eps) e = 0.4 + 0.6 * U(rng);
  std::size_t r = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i, ++r) {
        double dg = 1e-3;
        for (int l = 0; l < 6; ++l) {
          const long nb = a.neighbour(i, j, k, l);
          if (l == 5 && k == n[2] - 1) {
            dg += 2.0 * eps[r] * eps[r];
            continue;
          }
          if (nb < 0) continue;
          const double c = eps[r] * eps[std::size_t(nb)];
          const double g = l == 5 ? 0.05 * c : 0.0;
          dg += c + g;
          a.link[l][r] += -c;
        }
        a.diag[r] = dg;
        a.rhs[r] = U(rng) - 0.5;
      }
  return a;
}

double relative_residual(const CellStencil& a, const std::vector<double>& x) {
  std::vector<double> ax;
  a.multiply(x, ax);
  double rr = 0.0, bb = 0.0;
  for (std::size_t q = 0; q < ax.size(); ++q) {
    rr += (a.rhs[q] - ax[q]) * (a.rhs[q] - ax[q]);
    bb += a.rhs[q] * a.rhs[q];
  }
  return std::sqrt(rr / bb);
}

}  // namespace

TEST(GasPressureSolver, EverySolverMeetsItsToleranceOnAPressureLikeSystem) {
  // Walls, a periodic axis (odd and even), and periodic axes of one and two cells.
  const std::vector<std::pair<std::array<int, 3>, std::array<bool, 3>>> cases = {
      {{20, 5, 16}, {false, false, false}}, {{12, 3, 10}, {true, false, false}},
      {{8, 1, 9}, {false, true, false}},    {{2, 2, 12}, {true, true, false}},
      {{1, 1, 7}, {false, false, false}}};
  for (const auto& [n, per] : cases)
    for (auto kind : {PressureSolverKind::pfmg, PressureSolverKind::multigrid, PressureSolverKind::eigen}) {
      const CellStencil a = pressure_like(n, per, 7);
      PressureSolverSettings s;
      s.kind = kind;
      s.tolerance = 1e-8;
      auto solver = make_pressure_solver(s, n, per);
      std::vector<double> x;
      const LinearSolveResult r = solver->solve(a, x);
      SCOPED_TRACE(solver->name() + " on " + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" +
                   std::to_string(n[2]) + (per[0] ? " px" : "") + (per[1] ? " py" : ""));
      EXPECT_TRUE(r.converged);
      EXPECT_LT(relative_residual(a, x), 2e-8);
      EXPECT_LT(r.iterations, 100);  // hypre's PFMG needs about 60 on the 2 x 2 periodic box
    }
}

TEST(GasPressureSolver, ZeroRightHandSideGivesZero) {
  CellStencil a = pressure_like({6, 2, 6}, {false, false, false}, 3);
  std::fill(a.rhs.begin(), a.rhs.end(), 0.0);
  for (auto kind : {PressureSolverKind::pfmg, PressureSolverKind::multigrid}) {
    PressureSolverSettings s;
    s.kind = kind;
    auto solver = make_pressure_solver(s, a.dims, a.periodic);
    std::vector<double> x(a.rows(), 1.0);
    EXPECT_TRUE(solver->solve(a, x).converged);
    for (double v : x) EXPECT_EQ(v, 0.0);
  }
}

TEST(GasPressureSolver, MultigridCoarseGridsAreGalerkinAndRowSumsArePreserved) {
  // Piecewise-constant Galerkin: each coarse row sum is the sum of its aggregate's fine row sums.
  const CellStencil a = pressure_like({9, 4, 8}, {true, false, false}, 11);
  StructuredMultigrid mg;
  mg.setup(a);
  ASSERT_GE(mg.levels(), 2);
  const CellStencil& c = mg.level(1);
  EXPECT_EQ(c.dims, (std::array<int, 3>{5, 2, 4}));
  std::vector<double> fine_sum(c.rows(), 0.0), coarse_sum(c.rows(), 0.0);
  std::size_t r = 0;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 9; ++i, ++r) {
        double s = a.diag[r];
        for (int l = 0; l < 6; ++l) s += a.link[l][r];
        fine_sum[std::size_t((k / 2 * 2 + j / 2) * 5 + i / 2)] += s;
      }
  for (std::size_t q = 0; q < c.rows(); ++q) {
    coarse_sum[q] = c.diag[q];
    for (int l = 0; l < 6; ++l) coarse_sum[q] += c.link[l][q];
    EXPECT_NEAR(coarse_sum[q], fine_sum[q], 1e-12 * std::fabs(fine_sum[q]) + 1e-15);
  }
}

TEST(GasPressureSolver, MultigridGivesTheSameBitsForAnyThreadCount) {
  const CellStencil a = pressure_like({64, 5, 48}, {false, false, false}, 5);
  std::vector<std::vector<double>> xs;
  for (int threads : {1, 2, 3}) {
    PressureSolverSettings s;
    s.kind = PressureSolverKind::multigrid;
    s.threads = threads;
    auto solver = make_pressure_solver(s, a.dims, a.periodic);
    std::vector<double> x;
    EXPECT_TRUE(solver->solve(a, x).converged);
    xs.push_back(x);
  }
  EXPECT_EQ(xs[0], xs[1]);
  EXPECT_EQ(xs[0], xs[2]);
}

namespace {

// A packed layer in the lower half of a 40 x 5 x 84 grid (16800 cells: two threads' worth of
// rows), `steps` steps at the paper's fluid step with a fixed drag coefficient; returns the fields.
GasFields packed_layer_steps(PressureSolverKind kind, int threads, double tolerance, int steps = 3) {
  GasConfig c;
  c.grid.cells = {40, 5, 84};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  c.gravity = [](double) { return Eigen::Vector3d(0, 0, -9.81); };
  c.solver.threads = threads;
  c.solver.pressure_solver.kind = kind;
  c.solver.pressure_solver.tolerance = tolerance;
  GasSolver s(c);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 84; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 40; ++i) s.void_fraction()(i, j, k) = k < 40 ? 0.38 + 0.1 * U(rng) : 1.0;
  s.initialise(0.0);
  for (int a = 0; a < 3; ++a) {
    const vb::GridSpec& g = s.grid().faces(a);
    for (int k = 0; k < g.cells[2]; ++k)
      for (int j = 0; j < g.cells[1]; ++j)
        for (int i = 0; i < g.cells[0]; ++i)
          s.exchange().coefficient[a](i, j, k) = k < 40 ? 2e5 * (1.0 + U(rng)) : 0.0;
  }
  for (int n = 0; n < steps; ++n) s.step(n * 1e-4, 1e-4);
  return s.fields();
}

}  // namespace

TEST(GasPressureSolver, GasStepGivesTheSameBitsForOneAndTwoThreads) {
  for (auto kind : {PressureSolverKind::multigrid, PressureSolverKind::pfmg}) {
    const GasFields a = packed_layer_steps(kind, 1, 1e-6, 2), b = packed_layer_steps(kind, 2, 1e-6, 2);
    EXPECT_EQ(a.pressure.values, b.pressure.values);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(a.velocity[c].values, b.velocity[c].values);
  }
}

TEST(GasPressureSolver, SolversConvergeToTheSameStep) {
  // Every solver iterates the step to the same mass and momentum tolerances: the pressures agree
  // far below the bed's pressure drop (~ 300 Pa here).
  const GasFields mg = packed_layer_steps(PressureSolverKind::multigrid, 1, 1e-6);
  const GasFields pf = packed_layer_steps(PressureSolverKind::pfmg, 1, 1e-6);
  const GasFields eg = packed_layer_steps(PressureSolverKind::eigen, 1, 1e-6);
  double d_pf = 0.0, d_eg = 0.0, drop = 0.0;
  for (std::size_t q = 0; q < mg.pressure.values.size(); ++q) {
    d_pf = std::max(d_pf, std::fabs(mg.pressure.values[q] - pf.pressure.values[q]));
    d_eg = std::max(d_eg, std::fabs(mg.pressure.values[q] - eg.pressure.values[q]));
    drop = std::max(drop, mg.pressure.values[q] - 101325.0);
  }
  std::printf("[gas] pressure drop %.1f Pa; multigrid - pfmg %.2e Pa, multigrid - eigen %.2e Pa\n", drop, d_pf, d_eg);
  EXPECT_GT(drop, 50.0);
  EXPECT_LT(d_pf, 1e-3 * drop);
  EXPECT_LT(d_eg, 1e-3 * drop);
}
