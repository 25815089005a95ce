// What a particle next to a no-slip side wall sees of the gas (coupling/cfd_dem near_walls).
// Reference: plug flow through a packed bed is uniform up to a wall layer of the Brinkman length
// sqrt(mu eps / beta) (Brinkman 1949, Appl. Sci. Res. A1:27), about 10 um for the paper's beads
// at eps = 0.45, i.e. far below half a 2 mm cell: a particle touching the wall must see the
// interstitial velocity U / eps like any other. Trilinear interpolation towards the no-slip ghost
// node instead gives, at r = 0.25 mm from the wall (s = x/h - 1/2 = -3/8 between the mirror ghost
// -u and the first node u), u (1 - 2 * 3/8) = u / 4: the artefact near_walls: to_wall keeps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/coupling/kernels/drag.hpp"

using namespace vb::gas;

namespace {

struct WallColumn {
  GasConfig config;
  std::unique_ptr<GasSolver> solver;
  double u = 0.0;  // interstitial plug velocity, m/s
  WallColumn() {
    config.grid.cells = {3, 3, 6};
    config.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
    config.boundaries.inlet_superficial_velocity = [](double) { return 0.2; };
    config.gravity = [](double) { return Eigen::Vector3d(0, 0, -9.81); };
    solver = std::make_unique<GasSolver>(config);
    const double eps = 0.45;
    u = 0.2 / eps;
    auto& f = solver->fields();
    for (double& v : f.void_fraction.values) v = eps;
    for (double& v : f.velocity[2].values) v = u;  // owned faces; refresh() rewrites the ghosts
    solver->refresh(0.0);
  }
  // Drag force along z on particles at rest at the given (x, y), mid-height.
  std::vector<double> drag_z(const std::vector<Eigen::Vector2d>& xy, NearWallInterpolation mode) const {
    std::vector<Eigen::Vector3d> x, v(xy.size(), Eigen::Vector3d::Zero()), f(xy.size());
    std::vector<double> r(xy.size(), 0.25e-3);
    for (const auto& p : xy) x.emplace_back(p.x(), p.y(), 6e-3);
    DragCoupling coupling(solver->layout());
    DragSettings s;
    s.near_walls = mode;
    s.pressure_gradient_force = false;
    coupling.apply(solver->fields(), config.gas, 0.0, s, ParticleView{x, v, r}, f, nullptr);
    std::vector<double> out;
    for (const auto& fi : f) out.push_back(fi.z());
    return out;
  }
};

}  // namespace

TEST(GasVerification, ParticlesTouchingANoSlipWallSeeThePlugFlow) {
  const WallColumn col;
  const std::vector<Eigen::Vector2d> where = {{3e-3, 3e-3}, {0.25e-3, 3e-3}, {3e-3, 5.75e-3}, {0.25e-3, 0.25e-3}};
  const auto inside = col.drag_z(where, NearWallInterpolation::nearest_interior);
  const auto to_wall = col.drag_z(where, NearWallInterpolation::to_wall);
  std::printf("[gas] drag at the centre %.6e N; touching a wall: %.6e (nearest_interior), %.6e (to_wall, ratio %.4f)\n",
              inside[0], inside[1], to_wall[1], to_wall[1] / to_wall[0]);
  ASSERT_GT(inside[0], 0.0);
  for (std::size_t p = 1; p < where.size(); ++p) EXPECT_NEAR(inside[p] / inside[0], 1.0, 1e-12) << "particle " << p;
  // The artefact, for the record: at the wall the to_wall slip is u/4, so its drag is the drag
  // law's at u/4 (same eps and rho; the law's own kernel, paper eqs. 9-11).
  const auto& f = col.solver->fields();
  const double rho = 0.5 * (f.density(1, 1, 2) + f.density(1, 1, 3)), d = 0.5e-3, mu = col.config.gas.viscosity;
  const double expected = drag_beta(DragLaw::gidaspow, 0.45, rho, d, col.u / 4, mu) * (col.u / 4) /
                          (drag_beta(DragLaw::gidaspow, 0.45, rho, d, col.u, mu) * col.u);
  std::printf("[gas] to_wall / centre = %.6f, drag law at u/4 over u = %.6f\n", to_wall[1] / to_wall[0], expected);
  EXPECT_EQ(to_wall[0], inside[0]);
  EXPECT_NEAR(to_wall[1] / to_wall[0], expected, 1e-9);
  EXPECT_LT(to_wall[3], to_wall[1]);  // a corner is worse still
}
