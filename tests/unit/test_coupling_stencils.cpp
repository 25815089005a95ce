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

// The paired kernels (interpolation.hpp ValuePair): the gather of two interleaved fields is, lane
// by lane, apply_stencil() of each field, and the deposit of an amount pair adds to each node what
// the scalar "v[n] += a w" adds, in the same order; with trilinear and square-filter stencils
// (whose zero weights must add nothing). The drag coupling's forces and reaction rest on this.
TEST(CouplingStencils, PairedGatherAndDepositAreTheScalarOnesBitwise) {
  GasConfig c = vb::test_support::skewed_coupling_grid();
  GasSolver gas(c);
  const StaggeredGrid& g = gas.grid();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0), value(-3.0, 3.0);
  const Eigen::Vector3d lo = g.cells().origin - 2.0 * g.cells().spacing;
  const Eigen::Vector3d span = g.extent() + 4.0 * g.cells().spacing;
  for (double width : {0.0, 0.5e-3, 1.2e-3}) {
    const StencilMaker make(g, {}, width);
    ASSERT_EQ(make.square_filter(), width > 0.0);
    std::vector<std::vector<double>> a(4), b(4);
    std::vector<std::vector<ValuePair>> pairs(4), deposit(4);
    for (int l = 0; l < 4; ++l) {
      const vb::GridSpec& spec = l < 3 ? g.faces(l) : g.cells();
      std::size_t n = 1;
      for (int d = 0; d < 3; ++d) n *= std::size_t(spec.cells[d] + 2 * spec.halo);
      for (auto* f : {&a[std::size_t(l)], &b[std::size_t(l)]}) {
        f->resize(n);
        for (double& v : *f) v = value(rng);
      }
      interleave(a[std::size_t(l)], b[std::size_t(l)], pairs[std::size_t(l)]);
      deposit[std::size_t(l)] = pairs[std::size_t(l)];
    }
    std::vector<std::vector<double>> da = a, db = b;  // the scalar deposits' fields
    ParticleStencils st;
    int zero_weights = 0;
    for (int p = 0; p < 4000; ++p) {
      Eigen::Vector3d x = lo + span.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      if (p % 10 == 0)  // on a node or a face
        for (int d = 0; d < 3; ++d)
          x[d] = g.cells().origin[d] + 0.5 * g.cells().spacing[d] * std::round(2.0 * (x[d] - g.cells().origin[d]) / g.cells().spacing[d]);
      make(x, st);
      const double amount[2] = {value(rng), value(rng)};
      for (int l = 0; l < 4; ++l) {
        const Stencil8& s = l < 3 ? st.face[l] : st.cell;
        const LatticeStrides d = make.strides(l);
        const ValuePair r = apply_stencil(pairs[std::size_t(l)].data(), s, d);
        ASSERT_EQ(r[0], apply_stencil(a[std::size_t(l)].data(), s, d));
        ASSERT_EQ(r[1], apply_stencil(b[std::size_t(l)].data(), s, d));
        deposit_stencil(deposit[std::size_t(l)].data(), s, d, ValuePair{amount[0], amount[1]});
        const std::ptrdiff_t offset[8] = {0, 1, d.y, d.y + 1, d.z, d.z + 1, d.z + d.y, d.z + d.y + 1};
        for (int q = 0; q < 8; ++q) {
          da[std::size_t(l)][std::size_t(std::ptrdiff_t(s.base) + offset[q])] += amount[0] * s.weight[q];
          db[std::size_t(l)][std::size_t(std::ptrdiff_t(s.base) + offset[q])] += amount[1] * s.weight[q];
          zero_weights += s.weight[q] == 0.0;
        }
      }
    }
    for (int l = 0; l < 4; ++l)
      for (std::size_t q = 0; q < a[std::size_t(l)].size(); ++q) {
        ASSERT_EQ(deposit[std::size_t(l)][q][0], da[std::size_t(l)][q]);
        ASSERT_EQ(deposit[std::size_t(l)][q][1], db[std::size_t(l)][q]);
      }
    // The paper's square filter (0.5 mm) gives mostly zero weights: the case the dense loops must
    // survive.
    if (width == 0.5e-3) {
      EXPECT_GT(zero_weights, 4000 * 4 * 4);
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
