// The drag coupling's paired storage (components/coupling/drag_coupling.cpp: the gas read as
// (u_c, dp/dx_c) and (eps, rho) pairs, the reaction deposited as (K, S) pairs) gives bitwise the
// forces and the reaction of the scalar sums on the separate fields: for each particle the
// stencils of lattice_weights(), the gathers of apply_stencil(), the drag law, and the reaction
// added to each field node by node in the order c, then the stencil's nodes. Reference: that
// scalar loop, written out here. Trilinear and square-filter weights, an exchange that already
// holds a reaction (the sub-step accumulation adds to it), one and two threads.
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "components/coupling/drag_coupling.hpp"
#include "components/coupling/interpolation.hpp"
#include "components/gas/gas_solver.hpp"
#include "coupling_test_grid.hpp"

using namespace vb::gas;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The scalar loop over the particles p in [begin, end), all of them away from the walls (every
// stencil node a momentum unknown), reaction into `ex`.
void reference(const GasSolver& gas, const DragSettings& s, const std::vector<Eigen::Vector3d>& x,
               const std::vector<Eigen::Vector3d>& v, const std::vector<double>& r, double weight,
               std::size_t begin, std::size_t end, std::vector<Eigen::Vector3d>& force, InterphaseExchange& ex) {
  const StaggeredGrid& g = gas.grid();
  const GasFields& f = gas.fields();
  const double inv_vf = 1.0 / g.cell_volume();
  constexpr double four_thirds_pi = 4.0 / 3.0 * std::numbers::pi;
  const std::array<bool, 3> interior[3] = {{false, true, false}, {true, false, false}, {true, true, false}};
  for (std::size_t p = begin; p < end; ++p) {
    FlatStencil face[3];
    Eigen::Vector3d ug, gp;
    for (int c = 0; c < 3; ++c) {
      face[c] = flat_stencil(f.velocity[c], lattice_weights(g, c, x[p], interior[c], s.interpolation_filter_width));
      ug[c] = apply_stencil(f.velocity[c].values.data(), face[c]);
      gp[c] = apply_stencil(f.pressure_gradient[c].values.data(), face[c]);
    }
    const FlatStencil cell = flat_stencil(f.void_fraction, lattice_weights(g, -1, x[p], {false, false, false}, s.interpolation_filter_width));
    const double eps = apply_stencil(f.void_fraction.values.data(), cell);
    const double rho = apply_stencil(f.density.values.data(), cell);
    const double vp = four_thirds_pi * r[p] * r[p] * r[p];
    const Eigen::Vector3d slip = ug - v[p];
    const double bv = drag_beta(s.law, eps, rho, 2.0 * r[p], slip.norm(), gas.config().gas.viscosity) * vp;
    force[p] = bv * slip + Eigen::Vector3d(-vp * gp);
    for (int c = 0; c < 3; ++c) {
      const double kk = weight * bv * inv_vf;
      const double ss = kk * v[p][c];
      for (std::size_t q = 0; q < 8; ++q) {
        const std::size_t n = std::size_t(std::ptrdiff_t(face[c].base) + face[c].offset[q]);
        ex.coefficient[c].values[n] += kk * face[c].weight[q];
        ex.source[c].values[n] += ss * face[c].weight[q];
      }
    }
  }
}

}  // namespace

TEST(CouplingDrag, PairedStorageIsTheScalarSumsBitwise) {
  GasConfig c = vb::test_support::skewed_coupling_grid();
  c.boundaries.x_walls = SideWall::no_slip;
  c.boundaries.y_walls = SideWall::no_slip;
  GasSolver gas(c);
  const StaggeredGrid& g = gas.grid();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A gas with every field different, so a swapped pair or lane shows.
  GasFields& f = gas.fields();
  for (int a = 0; a < 3; ++a) {
    for (double& w : f.velocity[a].values) w = u(rng) - 0.5;
    for (double& w : f.pressure_gradient[a].values) w = 3e3 * (u(rng) - 0.5);
  }
  for (double& w : f.void_fraction.values) w = 0.4 + 0.55 * u(rng);  // both branches of Gidaspow
  for (double& w : f.density.values) w = 1.1 + 0.2 * u(rng);
  // Particles at least 1.5 cells from every side: every stencil node is a momentum unknown.
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
  const Eigen::Vector3d lo = g.cells().origin + 1.5 * g.cells().spacing;
  const Eigen::Vector3d span = g.extent() - 3.0 * g.cells().spacing;
  for (int p = 0; p < 3000; ++p) {
    x.push_back(lo + span.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
    v.emplace_back(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    r.push_back(2.5e-4 * (0.6 + 0.8 * u(rng)));
  }
  const DragCoupling coupling(gas.layout());
  InterphaseExchange before;  // what an earlier sub-step left
  before.allocate(g);
  for (int a = 0; a < 3; ++a) {
    for (double& w : before.coefficient[a].values) w = u(rng);
    for (double& w : before.source[a].values) w = u(rng) - 0.5;
  }
  const double weight = 3e-6;
  for (double width : {0.0, 0.5e-3}) {
    DragSettings s;
    s.interpolation_filter_width = width;
    for (int threads : {1, 2}) {
      s.threads = threads;
      InterphaseExchange ex = before;
      std::vector<Eigen::Vector3d> force(x.size());
      const CouplingTotals tot =
          coupling.apply(f, gas.config().gas, 0.0, s, ParticleView{x, v, r}, force, &ex, weight);
      ASSERT_EQ(tot.to_boundaries, Eigen::Vector3d::Zero());  // no particle near a wall, as meant

      std::vector<Eigen::Vector3d> ref_force(x.size());
      InterphaseExchange ref = before;
      if (threads == 1) {
        reference(gas, s, x, v, r, weight, 0, x.size(), ref_force, ref);
      } else {
        // Each thread's half into zeroed pairs, added to the exchange in thread order.
        InterphaseExchange half[2];
        for (int t = 0; t < 2; ++t) {
          half[t].allocate(g);
          reference(gas, s, x, v, r, weight, x.size() * std::size_t(t) / 2, x.size() * std::size_t(t + 1) / 2, ref_force, half[t]);
        }
        for (int a = 0; a < 3; ++a)
          for (std::size_t q = 0; q < ref.coefficient[a].values.size(); ++q) {
            ref.coefficient[a].values[q] = ref.coefficient[a].values[q] + half[0].coefficient[a].values[q] + half[1].coefficient[a].values[q];
            ref.source[a].values[q] = ref.source[a].values[q] + half[0].source[a].values[q] + half[1].source[a].values[q];
          }
      }
      for (std::size_t p = 0; p < x.size(); ++p)
        for (int a = 0; a < 3; ++a) ASSERT_EQ(force[p][a], ref_force[p][a]) << "particle " << p << " width " << width;
      for (int a = 0; a < 3; ++a) {
        EXPECT_TRUE(same_bits(ex.coefficient[a].values, ref.coefficient[a].values)) << a << " width " << width << " threads " << threads;
        EXPECT_TRUE(same_bits(ex.source[a].values, ref.source[a].values)) << a << " width " << width << " threads " << threads;
      }
    }
  }
}
