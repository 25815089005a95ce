// The coupling's per-particle stencils (components/coupling/interpolation.hpp StencilMaker): the
// four lattices' stencils computed together are bitwise the ones lattice_weights() and
// flat_stencil() give one lattice at a time, for trilinear and square-filter weights, with and
// without the interior-only axes, for particles anywhere (walls, corners, outside the domain).
#include <gtest/gtest.h>

#include <random>

#include "components/coupling/interpolation.hpp"
#include "components/gas/gas_solver.hpp"
#include "coupling_test_grid.hpp"

using namespace vb::gas;

namespace {

void expect_same(const Stencil8& a, LatticeStrides d, const FlatStencil& b) {
  ASSERT_EQ(a.base, b.base);
  const std::array<std::ptrdiff_t, 8> offset = {0, 1, d.y, d.y + 1, d.z, d.z + 1, d.z + d.y, d.z + d.y + 1};
  ASSERT_EQ(offset, b.offset);
  for (int q = 0; q < 8; ++q) ASSERT_EQ(a.weight[q], b.weight[std::size_t(q)]);  // bitwise: same products, same order
}

}  // namespace

TEST(CouplingStencils, StencilMakerIsLatticeWeightsBitwise) {
  GasConfig c = vb::test_support::skewed_coupling_grid();
  GasSolver gas(c);
  const StaggeredGrid& g = gas.grid();
  const GasFields& f = gas.fields();
  std::mt19937 rng(11);
  // A margin of two cells beyond the domain on every side: the clamps take part.
  const Eigen::Vector3d lo = g.cells().origin - 2.0 * g.cells().spacing;
  const Eigen::Vector3d span = g.extent() + 4.0 * g.cells().spacing;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::array<std::array<bool, 3>, 3> interior{};
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 2; ++d) interior[std::size_t(a)][std::size_t(d)] = d != a;  // as near_walls: nearest_interior
  for (const auto& io : {std::array<std::array<bool, 3>, 3>{}, interior})
    for (double width : {0.0, 0.5e-3, 1.2e-3}) {
      const StencilMaker make(g, io, width);
      ParticleStencils st;
      for (int p = 0; p < 4000; ++p) {
        Eigen::Vector3d x = lo + span.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
        // Every tenth particle exactly on a node or a face, where floor() decides the side.
        if (p % 10 == 0)
          for (int d = 0; d < 3; ++d)
            x[d] = g.cells().origin[d] + 0.5 * g.cells().spacing[d] * std::round(2.0 * (x[d] - g.cells().origin[d]) / g.cells().spacing[d]);
        make(x, st);
        for (int a = 0; a < 3; ++a) {
          const TrilinearWeights w = lattice_weights(g, a, x, io[std::size_t(a)], width);
          for (int d = 0; d < 3; ++d) ASSERT_EQ(st.face_first[a][d], w.first[std::size_t(d)]);
          const FlatStencil ref = flat_stencil(f.velocity[a], w);
          expect_same(st.face[a], make.strides(a), ref);
          // And the gathered value: the same sum in the same order.
          ASSERT_EQ(apply_stencil(f.pressure.values.data(), st.cell, make.strides(3)),
                    apply_stencil(f.pressure.values.data(), flat_stencil(f.pressure, lattice_weights(g, -1, x, {false, false, false}, width))));
        }
        expect_same(st.cell, make.strides(3), flat_stencil(f.void_fraction, lattice_weights(g, -1, x, {false, false, false}, width)));
      }
    }
}

// The square filter's sparse gather (apply_stencil_nonzero) visits exactly the nodes of nonzero
// weight, and its sum is bitwise the dense one (apply_stencil): the drag coupling's sparse path
// must give the same forces and reaction as the dense path it replaced.
TEST(CouplingStencils, SparseGatherIsTheDenseSumBitwise) {
  GasConfig c = vb::test_support::skewed_coupling_grid();
  GasSolver gas(c);
  const StaggeredGrid& g = gas.grid();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0), value(-3.0, 3.0);
  const Eigen::Vector3d lo = g.cells().origin - 2.0 * g.cells().spacing;
  const Eigen::Vector3d span = g.extent() + 4.0 * g.cells().spacing;
  for (double width : {0.5e-3, 1.2e-3}) {
    const StencilMaker make(g, {}, width);
    ASSERT_TRUE(make.sparse());
    std::vector<std::vector<double>> field(4);
    for (int l = 0; l < 4; ++l) {
      const vb::GridSpec& spec = l < 3 ? g.faces(l) : g.cells();
      std::size_t n = 1;
      for (int d = 0; d < 3; ++d) n *= std::size_t(spec.cells[d] + 2 * spec.halo);
      field[std::size_t(l)].resize(n);
      for (double& v : field[std::size_t(l)]) v = value(rng);
    }
    ParticleStencils st;
    int single_node = 0, stencils = 0;
    for (int p = 0; p < 4000; ++p) {
      Eigen::Vector3d x = lo + span.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      if (p % 10 == 0)  // on a node or a face
        for (int d = 0; d < 3; ++d)
          x[d] = g.cells().origin[d] + 0.5 * g.cells().spacing[d] * std::round(2.0 * (x[d] - g.cells().origin[d]) / g.cells().spacing[d]);
      make(x, st);
      for (int l = 0; l < 4; ++l) {
        const Stencil8& s = l < 3 ? st.face[l] : st.cell;
        for (int q = 0; q < 8; ++q) ASSERT_EQ((s.nonzero >> q & 1u) != 0, s.weight[q] != 0.0) << "node " << q;
        const LatticeStrides d = make.strides(l);
        const double* v = field[std::size_t(l)].data();
        ASSERT_EQ(apply_stencil_nonzero(v, s, StencilOffsets(d)), apply_stencil(v, s, d));
        single_node += __builtin_popcount(s.nonzero) == 1;
        ++stencils;
      }
    }
    // The point of the sparse path: with a filter a quarter of a cell wide most stencils hold one
    // node (0.75^3 = 42 % of them away from the clamps).
    if (width == 0.5e-3) {
      EXPECT_GT(double(single_node) / stencils, 0.3);
    }
  }
}

// floor_small (kernels/interpolation.hpp) is std::floor exactly, integers, halves, negative zero
// and the neighbours of integers included, over the range lattice coordinates take.
TEST(CouplingStencils, FloorSmallIsStdFloor) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-300.0, 300.0);
  std::vector<double> xs = {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1e-300, -1e-300, 2.0 - 1e-15, -2.0 + 1e-15};
  for (int n = -40; n <= 40; ++n) {
    xs.push_back(std::nextafter(double(n), -1e9));
    xs.push_back(double(n));
    xs.push_back(std::nextafter(double(n), 1e9));
  }
  for (int i = 0; i < 100000; ++i) xs.push_back(u(rng));
  for (double x : xs) ASSERT_EQ(floor_small(x), std::floor(x)) << x;
}
