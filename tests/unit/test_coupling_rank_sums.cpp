// The box pieces of the reaction's sum onto its owners (components/coupling/rank_sums.hpp), on
// one process; the sum over ranks itself runs in tests/cli/mpi_gas_slabs.sh (mini Method 4 on 2
// and 3 ranks within rtol 1e-6 of the whole gas, z- and x-slabs, and 2 x 2 boxes on 4).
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

TEST(CouplingRankSums, NonzeroBoxIsTheDepositsExtent) {
  GridField f = lattice(6, 3, 5);
  EXPECT_TRUE(nonzero_box(f).empty());
  f(2, 1, 4) = 1.0;
  f(4, 0, 1) = -2.0;
  f(-1, 2, 3) = 0.5;  // a halo node counts: the deposit may reach it
  const NodeBox b = nonzero_box(f);
  EXPECT_EQ(b.lo[0], -1);
  EXPECT_EQ(b.hi[0], 5);
  EXPECT_EQ(b.lo[1], 0);
  EXPECT_EQ(b.hi[1], 3);
  EXPECT_EQ(b.lo[2], 1);
  EXPECT_EQ(b.hi[2], 5);
}

TEST(CouplingRankSums, OwnedBoxStaysInTheField) {
  const GridField f = lattice(6, 3, 5);
  constexpr int U = 1 << 28;
  const NodeBox all = owned_box(f, {{{-U, U}, {-U, U}, {-U, U}}});  // a single rank: all, halo too
  EXPECT_EQ(all.lo[0], -2);
  EXPECT_EQ(all.hi[0], 8);
  EXPECT_EQ(all.hi[2], 7);
  const NodeBox mid = owned_box(f, {{{-U, 3}, {-U, U}, {2, 4}}});  // a low column's middle row
  EXPECT_EQ(mid.lo[0], -2);
  EXPECT_EQ(mid.hi[0], 3);
  EXPECT_EQ(mid.lo[2], 2);
  EXPECT_EQ(mid.hi[2], 4);
  EXPECT_TRUE(owned_box(f, {{{0, 0}, {-U, U}, {0, 0}}}).empty());  // a rank past the boxes
  EXPECT_TRUE(overlap(mid, owned_box(f, {{{3, U}, {-U, U}, {-U, U}}})).empty());  // beside it along x
}

TEST(CouplingRankSums, PackedBoxAddsIntoTheOwnersBoxInPlace) {
  // A box of one field added into the packed, larger box of another, then written back: each
  // node gets exactly its own value added, for a part cut along x, along z and along both.
  const NodeBox into{{-1, 0, 0}, {4, 2, 4}};
  for (const NodeBox& from : {NodeBox{{1, 0, 0}, {3, 2, 4}}, NodeBox{{-1, 0, 1}, {4, 2, 3}}, NodeBox{{0, 1, 2}, {4, 2, 4}}}) {
    GridField a = lattice(5, 2, 4), b = lattice(5, 2, 4);
    for (std::size_t q = 0; q < a.values.size(); ++q) a.values[q] = double(q % 97) + 0.25, b.values[q] = 1000.0 + double(q % 89);
    std::vector<double> acc = pack_box(b, into);
    const std::vector<double> part = pack_box(a, from);
    add_packed(a, from, part.data(), into, acc.data());
    GridField c = b;
    unpack_box(c, into, acc.data());
    for (int k = -2; k < 6; ++k)
      for (int j = -2; j < 4; ++j)
        for (int i = -2; i < 7; ++i) {
          const int n[3] = {i, j, k};
          bool in = true;
          for (int d = 0; d < 3; ++d) in = in && n[d] >= from.lo[d] && n[d] < from.hi[d];
          const double want = in ? b(i, j, k) + a(i, j, k) : b(i, j, k);
          EXPECT_EQ(c(i, j, k), want) << "node " << i << "," << j << "," << k;
        }
  }
}
