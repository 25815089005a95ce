// The coupling loops under OpenMP (deposition, interpolation, force and reaction): one thread and
// two threads agree to round-off (the reductions only regroup sums), two-thread runs repeat
// bitwise (contiguous particle ranges per thread, per-thread buffers added in thread order), and
// the deposition stays conservative. Reference: the one-thread result, which is the serial loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/interpolation.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"

using namespace vb::gas;

namespace {

struct Scene {
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
};

GasConfig box_config() {
  GasConfig c;
  c.grid.cells = {6, 3, 8};
  c.grid.spacing = Eigen::Vector3d(2e-3, 2e-3, 2e-3);
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  c.boundaries.wall_velocity_z = [](double) { return 0.05; };
  c.gravity = [](double) { return Eigen::Vector3d(0, 0, -9.81); };
  return c;
}

// Particles everywhere, walls and corners included (so the boundary branch of the reaction runs).
Scene cloud(const StaggeredGrid& g, int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  const Eigen::Vector3d L = g.extent();
  for (int p = 0; p < n; ++p) {
    s.x.emplace_back(L.x() * u(rng), L.y() * u(rng), L.z() * u(rng));
    s.v.emplace_back(u(rng) - 0.5, u(rng) - 0.5, u(rng));
    s.r.push_back(2e-4 + 1e-4 * u(rng));
  }
  return s;
}

void randomise(GasSolver& s) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto& L = s.layout();
  for (int c = 0; c < 3; ++c)
    for (int k = L.core_lo(c, 2); k <= L.core_hi(c, 2); ++k)
      for (int j = L.core_lo(c, 1); j <= L.core_hi(c, 1); ++j)
        for (int i = L.core_lo(c, 0); i <= L.core_hi(c, 0); ++i) s.fields().velocity[c](i, j, k) = u(rng);
  for (int k = 0; k < s.grid().n(2); ++k)
    for (int j = 0; j < s.grid().n(1); ++j)
      for (int i = 0; i < s.grid().n(0); ++i) {
        s.fields().pressure(i, j, k) = 101325.0 + 30.0 * u(rng);
        s.void_fraction()(i, j, k) = 0.6 + 0.3 * u(rng);
      }
  s.refresh(0.0);
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double a : v) m = std::max(m, std::fabs(a));
  return m;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(GasCouplingThreads, DepositionOneVersusTwoThreads) {
  GasSolver s(box_config());
  const Scene sc = cloud(s.grid(), 5000);
  double total = 0.0;
  for (double r : sc.r) total += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  auto deposit = [&](int threads) {
    vb::GridField f;
    f.allocate(s.grid().cells(), 1, 0.0);
    deposit_solid_volume(s.layout(), VoidFractionMethod::divided_particle_volume, 0.5e-3, sc.x, sc.r, f,
                         threads);
    return f;
  };
  const vb::GridField one = deposit(1), two = deposit(2), again = deposit(2);
  const double diff = max_diff(one.values, two.values) / max_abs(one.values);
  std::printf("[gas] deposition 1 vs 2 threads: max relative difference %.2e; sums %.17g %.17g (particles %.17g)\n",
              diff, owned_sum(s.grid(), one), owned_sum(s.grid(), two), total);
  EXPECT_LT(diff, 1e-13);
  EXPECT_TRUE(bitwise_equal(two.values, again.values));
  EXPECT_NEAR(owned_sum(s.grid(), two) / total, 1.0, 1e-13);
  EXPECT_NEAR(owned_sum(s.grid(), one) / total, 1.0, 1e-13);
}

TEST(GasCouplingThreads, InterpolationAndForcesOneVersusTwoThreads) {
  GasSolver s(box_config());
  randomise(s);
  const Scene sc = cloud(s.grid(), 5000);
  // Interpolation: each particle writes only its own sample, so any thread count is bitwise equal.
  std::vector<GasSample> a(sc.x.size()), b(sc.x.size());
  sample_gas(s.grid(), s.fields(), sc.x, a, 1);
  sample_gas(s.grid(), s.fields(), sc.x, b, 2);
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_EQ(a[p].velocity, b[p].velocity);
    ASSERT_EQ(a[p].pressure_gradient, b[p].pressure_gradient);
    ASSERT_EQ(a[p].void_fraction, b[p].void_fraction);
  }
  // Forces and the implicit reaction, accumulated over two sub-steps as the DragAccumulator does.
  DragCoupling coupling(s.layout());
  struct Result {
    std::vector<Eigen::Vector3d> force;
    InterphaseExchange ex;
    CouplingTotals tot;
  };
  auto run = [&](int threads) {
    Result r;
    r.force.resize(sc.x.size());
    r.ex.allocate(s.grid());
    DragSettings ds;
    ds.threads = threads;
    for (double w : {0.4e-6, 0.6e-6}) {
      const CouplingTotals t =
          coupling.apply(s.fields(), s.config().gas, 0.05, ds, ParticleView{sc.x, sc.v, sc.r}, r.force, &r.ex, w);
      r.tot.drag += w * t.drag;  // impulses, as the reaction is weighted
      r.tot.to_boundaries += w * t.to_boundaries;
    }
    return r;
  };
  const Result one = run(1), two = run(2), again = run(2);
  for (std::size_t p = 0; p < sc.x.size(); ++p) ASSERT_EQ(one.force[p], two.force[p]);
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    worst = std::max(worst, max_diff(one.ex.coefficient[c].values, two.ex.coefficient[c].values) /
                                max_abs(one.ex.coefficient[c].values));
    worst = std::max(worst, max_diff(one.ex.source[c].values, two.ex.source[c].values) /
                                max_abs(one.ex.source[c].values));
    EXPECT_TRUE(bitwise_equal(two.ex.coefficient[c].values, again.ex.coefficient[c].values));
    EXPECT_TRUE(bitwise_equal(two.ex.source[c].values, again.ex.source[c].values));
  }
  const double dtot = (one.tot.drag - two.tot.drag).norm() / one.tot.drag.norm();
  std::printf("[gas] reaction 1 vs 2 threads: max relative difference %.2e, totals %.2e; boundary share %.2e\n",
              worst, dtot, one.tot.to_boundaries.norm() / one.tot.drag.norm());
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(dtot, 1e-13);
  EXPECT_EQ(two.tot.drag, again.tot.drag);
  EXPECT_GT(one.tot.to_boundaries.norm(), 0.0);  // the wall branch took part
  // The exchange still balances the drag (as the serial momentum-balance test shows for 1 thread).
  const Eigen::Vector3d gas_side = gas_momentum_from_exchange(s.layout(), two.ex, s.fields());
  EXPECT_LT((two.tot.drag + two.tot.to_boundaries + gas_side).norm() / two.tot.drag.norm(), 1e-12);
}
