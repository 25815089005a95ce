// The neighbour lists' skin chosen from counts (components/particles/dem/kernels/skin_choice.hpp):
// the kernel against the closed-form minimum of its cost model, its limits, and the solver using
// it: the skin follows the motion and never changes the forces.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/kernels/skin_choice.hpp"
#include "components/particles/dem/scene.hpp"

using namespace vb;
using namespace vb::dem;

namespace {
// A scene whose cells are far wider than any skin tried (d = 1 km), so the rebuild's cost is a
// constant R and the model's cost per step is C_half + slope (s - s0/2) + R u / s, minimal at
// s* = sqrt(R u / slope) (d/ds = 0). The free-particle count is set to put s* at `target`.
SkinObservation constant_rebuild_cost(double target) {
  SkinObservation o;
  o.skin = 1e-4;
  o.steps = 20.0;               // u = s0 / N0 = 5e-6 m per step
  o.candidates = 1.2e5;
  o.candidates_half_skin = 1e5;  // slope = 2e4 / 5e-5 = 4e8 per m
  o.largest_diameter = 1000.0;
  const double u = o.skin / o.steps, slope = (o.candidates - o.candidates_half_skin) / (0.5 * o.skin);
  const double cells = std::pow((o.largest_diameter + target) / (1.1 * o.largest_diameter), 3.0);
  o.free_particles = target * target * slope / (u * SkinModel{}.rebuild_cost * cells);
  return o;
}
// No bounds but the factor per rebuild (d = 1 km would put 0.02 d far above any skin).
SkinModel unbounded() {
  SkinModel m;
  m.min_fraction = 0.0;
  m.max_fraction = 1.0;
  return m;
}
}  // namespace

TEST(SkinChoice, FindsTheMinimumOfItsCostModel) {
  for (double target : {0.8e-4, 1e-4, 1.3e-4}) {
    const double s = choose_skin(constant_rebuild_cost(target), unbounded());
    // The trials are spaced by (2.25)^(1/32) = 1.026: the nearest is within 1.3 %.
    EXPECT_NEAR(s / target, 1.0, 0.015) << "target " << target;
  }
}

TEST(SkinChoice, StepsAtMostByItsFactorAndStaysInItsBounds) {
  // The optimum of a bed that hardly moves lies far below s0: one rebuild goes a factor 1.5.
  SkinObservation slow = constant_rebuild_cost(1e-5);
  EXPECT_DOUBLE_EQ(choose_skin(slow, unbounded()), 1e-4 / 1.5);
  SkinObservation fast = constant_rebuild_cost(1e-3);
  EXPECT_DOUBLE_EQ(choose_skin(fast, unbounded()), 1e-4 * 1.5);
  // Bounds: 0.1 d (the fixed default) and 0.5 d. Here d = 0.8 mm: the step down from 1e-4 stops
  // at 0.1 d = 8e-5; with d = 5 mm the skin is raised to 0.1 d = 5e-4 at once.
  SkinObservation near_lower = slow;
  near_lower.largest_diameter = 8e-4;
  EXPECT_DOUBLE_EQ(choose_skin(near_lower), 8e-5);
  near_lower.largest_diameter = 5e-3;
  EXPECT_DOUBLE_EQ(choose_skin(near_lower), 5e-4);
  // Unusable observations keep the skin.
  SkinObservation none = slow;
  none.steps = 0.0;
  EXPECT_EQ(choose_skin(none), 1e-4);
  none = slow;
  none.free_particles = 0.0;
  EXPECT_EQ(choose_skin(none), 1e-4);
}

namespace {
constexpr double kR = 0.25e-3, kRho = 2500.0;

// A dense granular gas in a closed 4 mm box under gravity (216 beads, 0.5 m/s or 0.02 m/s).
struct GasRun {
  std::vector<Eigen::Vector3d> position;
  double skin = 0.0;
  std::int64_t rebuilds = 0;
};
GasRun granular_gas(double skin, double speed, int steps) {
  DemSettings s;
  s.dt = 1e-6;
  s.domain_lo = {0, 0, 0};
  s.domain_hi = {0.004, 0.004, 0.004};
  s.threads = 1;
  s.skin = skin;
  s.sort_interval = 0;         // no sorts: the particle order, and so every sum, stays the same
  MaterialTable t;
  t.add(Material{});
  DemSolver dem(s, t);
  dem.set_gravity(constant_gravity({0, 0, -9.81}));
  add_side_walls(dem, {0, 0, 0}, {0.004, 0.004, 0.004});
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}));
  dem.add_wall(Wall({0, 0, 0.004}, {0, 0, -1}));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> rr(0.8 * kR, 1.2 * kR);
  std::normal_distribution<double> nd(0.0, speed);
  ParticleSet ps;  // 6 x 6 x 6 on a 0.62 mm lattice: no overlaps at the start
  for (int i = 0; i < 216; ++i) {
    const Eigen::Vector3d x(0.35e-3 + 0.62e-3 * (i % 6), 0.35e-3 + 0.62e-3 * (i / 6 % 6), 0.35e-3 + 0.62e-3 * (i / 36));
    add_sphere(ps, x, rr(rng), kRho, Eigen::Vector3d(nd(rng), nd(rng), nd(rng)));
  }
  dem.initialise(ps);
  dem.run(steps);
  dem.copy_to(ps);
  return {ps.position, dem.skin(), dem.stats().rebuilds};
}
}  // namespace

TEST(SkinChoice, SolverFollowsTheMotionWithoutChangingTheForces) {
  const double start = 0.2 * 1.2 * kR;  // the solver's first skin: a tenth of the largest diameter
  const GasRun fast = granular_gas(-1.0, 0.5, 3000);
  const GasRun slow = granular_gas(-1.0, 0.02, 3000);
  EXPECT_GT(fast.rebuilds, 5);
  // A fast gas wears its skin out in a few steps: a wider one pays; a slow one keeps the
  // default, the lower bound.
  EXPECT_GT(fast.skin, 1.2 * start);
  EXPECT_NEAR(slow.skin, start, 0.01 * start);  // 0.1 of the largest diameter drawn, a little under 1.2 kR
  // The lists hold every pair within the skin, whatever it is, and the contact loop sums the
  // touching ones in row order: the same forces, so bitwise the same trajectory as a fixed skin.
  const GasRun fixed = granular_gas(start, 0.5, 3000);
  EXPECT_NE(fixed.rebuilds, fast.rebuilds);
  ASSERT_EQ(fixed.position.size(), fast.position.size());
  for (std::size_t i = 0; i < fast.position.size(); ++i) ASSERT_EQ(fixed.position[i], fast.position[i]) << i;
}
