// The layer pieces of the reaction's sum onto its owners (components/coupling/rank_sums.hpp), on
// one process; the sum over ranks itself runs in tests/cli/mpi_gas_slabs.sh (mini Method 4 on 2
// and 3 ranks within rtol 1e-6 of the whole gas, z- and x-slabs).
#include <gtest/gtest.h>

#include <vector>

#include "components/coupling/rank_sums.hpp"

using namespace vb;
using namespace vb::gas;

namespace {

GridField lattice(int nx, int ny, int nz) {
  GridSpec g;
  g.cells = {nx, ny, nz};
  g.spacing = {1.0, 1.0, 1.0};
  g.halo = 2;
  GridField f;
  f.allocate(g, 1, 0.0);
  return f;
}

}  // namespace

TEST(CouplingRankSums, NonzeroLayersAreTheDepositsExtent) {
  GridField f = lattice(6, 3, 5);
  EXPECT_TRUE(nonzero_layers(f, 0).empty());
  f(2, 1, 4) = 1.0;
  f(4, 0, 1) = -2.0;
  f(-1, 2, 3) = 0.5;  // a halo node counts: the deposit may reach it
  const LayerRange x = nonzero_layers(f, 0), z = nonzero_layers(f, 2);
  EXPECT_EQ(x.lo, -1);
  EXPECT_EQ(x.hi, 5);
  EXPECT_EQ(z.lo, 1);
  EXPECT_EQ(z.hi, 5);
}

TEST(CouplingRankSums, OwnedLayersStayInTheField) {
  const GridField f = lattice(6, 3, 5);
  const LayerRange all = owned_layers(f, 0, {-(1 << 28), 1 << 28});  // a single rank: all, halo too
  EXPECT_EQ(all.lo, -2);
  EXPECT_EQ(all.hi, 8);
  const LayerRange mid = owned_layers(f, 2, {2, 4});
  EXPECT_EQ(mid.lo, 2);
  EXPECT_EQ(mid.hi, 4);
  EXPECT_TRUE(owned_layers(f, 2, {0, 0}).empty());  // a rank past the slabs
}

TEST(CouplingRankSums, PackedLayersAddIntoTheOwnersLayersInPlace) {
  // Layers 1..2 along x of one field added into the packed layers 0..3 of another, then written
  // back: each node gets exactly its own value added, for x (strided layers) and z (blocks).
  for (int axis : {0, 2}) {
    GridField a = lattice(5, 2, 4), b = lattice(5, 2, 4);
    for (std::size_t q = 0; q < a.values.size(); ++q) a.values[q] = double(q % 97) + 0.25, b.values[q] = 1000.0 + double(q % 89);
    const LayerRange into{0, 4}, from{1, 3};
    std::vector<double> acc = pack_layers(b, axis, into);
    const std::vector<double> part = pack_layers(a, axis, from);
    add_packed(a, axis, from, part.data(), into, acc.data());
    GridField c = b;
    unpack_layers(c, axis, into, acc.data());
    for (int k = -2; k < 6; ++k)
      for (int j = -2; j < 4; ++j)
        for (int i = -2; i < 7; ++i) {
          const int n = axis == 0 ? i : k;
          const double want = n >= from.lo && n < from.hi ? b(i, j, k) + a(i, j, k) : b(i, j, k);
          EXPECT_EQ(c(i, j, k), want) << "axis " << axis << " node " << i << "," << j << "," << k;
        }
  }
}
