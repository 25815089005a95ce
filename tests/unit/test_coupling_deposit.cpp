// The void-fraction deposit's paths (components/coupling/void_fraction.cpp deposit_range): for a
// filter no wider than a cell, two cells per axis always (the second with fraction zero where the
// filter lies in one cell); for a wider one, the general loop over the filter's cells with its
// one-cell shortcut. Each adds bitwise what the plain loop over the filter's cells adds, for
// particles on the edges of the one-cell region, on cell faces, next to walls, across a periodic
// side and outside the domain.
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "components/coupling/kernels/interpolation.hpp"
#include "components/coupling/void_fraction.hpp"
#include "components/gas/gas_solver.hpp"
#include "coupling_test_grid.hpp"

using namespace vb::gas;

namespace {

// The deposit without the one-cell path: every cell the filter touches, wrapped through periodic
// sides and clamped elsewhere (void_fraction.cpp's fold_cell), in deposit_range's order.
void reference_deposit(const BoundaryLayout& layout, double width, const std::vector<Eigen::Vector3d>& x,
                       const std::vector<double>& r, vb::GridField& out) {
  const StaggeredGrid& g = layout.grid();
  for (std::size_t p = 0; p < x.size(); ++p) {
    const double vol = 4.0 / 3.0 * std::numbers::pi * r[p] * r[p] * r[p];
    double fr[3][16];
    int first[3], count[3], cell[3][16];
    for (int a = 0; a < 3; ++a) {
      count[a] = box_filter_fractions(x[p][a] - g.cells().origin[a], width, g.h(a), first[a], fr[a],
                                      std::min(box_filter_max_cells(width, g.h(a)), 16));
      for (int m = 0; m < count[a]; ++m) {
        const int n = first[a] + m, N = g.n(a);
        if (layout.kind(a) == AxisKind::periodic)
          cell[a][m] = (n % N + N) % N;
        else
          cell[a][m] = n < 0 ? 0 : (n >= N ? N - 1 : n);
      }
    }
    for (int c = 0; c < count[2]; ++c)
      for (int b = 0; b < count[1]; ++b) {
        const double wzy = vol * fr[2][c] * fr[1][b];
        for (int a = 0; a < count[0]; ++a) out(cell[0][a], cell[1][b], cell[2][c]) += wzy * fr[0][a];
      }
  }
}

}  // namespace

TEST(CouplingDeposit, FastPathsAreThePlainLoopBitwise) {
  GasConfig c = vb::test_support::skewed_coupling_grid();
  c.boundaries.x_walls = SideWall::no_slip;
  c.boundaries.y_walls = SideWall::periodic;
  GasSolver gas(c);
  const StaggeredGrid& g = gas.grid();
  const Eigen::Vector3d o = g.cells().origin, h = g.cells().spacing;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // 0, 0.5 and 1.2 mm: the two-cell path (the cells are 2 x 1.5 x 2 mm); 1.8 mm: the general one.
  for (double width : {0.0, 0.5e-3, 1.2e-3, 1.8e-3}) {
    std::vector<Eigen::Vector3d> x;
    std::vector<double> r;
    for (int p = 0; p < 6000; ++p) {
      Eigen::Vector3d y = o - h + (g.extent() + 2.0 * h).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      // Half of them with coordinates half a filter width from a face, to round-off, or on it.
      if (p % 2 == 1)
        for (int d = 0; d < 3; ++d) {
          if (u(rng) < 0.3) continue;
          const double face = std::round((y[d] - o[d]) / h[d]);
          const double tiny[5] = {0.0, 1e-13, -1e-13, 1e-9, -1e-9};
          const double off = u(rng) < 0.2 ? 0.0 : (u(rng) < 0.5 ? -0.5 : 0.5) * width / h[d] + tiny[p % 5];
          y[d] = o[d] + h[d] * (face + off);
        }
      x.push_back(y);
      r.push_back(2.5e-4 * (0.5 + u(rng)));
    }
    for (int threads : {1, 2}) {
      vb::GridField fast, ref;
      fast.allocate(g.cells(), 1, 0.0);
      ref.allocate(g.cells(), 1, 0.0);
      deposit_solid_volume(gas.layout(), VoidFractionMethod::divided_particle_volume, width, x, r, fast, threads);
      if (threads == 1) {
        reference_deposit(gas.layout(), width, x, r, ref);
        ASSERT_EQ(0, std::memcmp(fast.values.data(), ref.values.data(), ref.values.size() * sizeof(double))) << width;
      }
      // Two threads: each half into its own zeroed copy, then added in thread order.
      vb::GridField half[2];
      for (auto& f : half) f.allocate(g.cells(), 1, 0.0);
      const std::size_t mid = x.size() / 2;
      reference_deposit(gas.layout(), width, {x.begin(), x.begin() + std::ptrdiff_t(mid)}, {r.begin(), r.begin() + std::ptrdiff_t(mid)}, half[0]);
      reference_deposit(gas.layout(), width, {x.begin() + std::ptrdiff_t(mid), x.end()}, {r.begin() + std::ptrdiff_t(mid), r.end()}, half[1]);
      if (threads == 2) {
        for (std::size_t q = 0; q < ref.values.size(); ++q) ref.values[q] = 0.0 + half[0].values[q] + half[1].values[q];
        ASSERT_EQ(0, std::memcmp(fast.values.data(), ref.values.data(), ref.values.size() * sizeof(double))) << width;
      }
    }
  }
}
