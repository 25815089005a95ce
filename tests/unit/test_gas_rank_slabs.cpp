// The pieces of the gas over ranks (components/gas/rank_slabs.hpp) on one process: the slab
// split, the grid of boxes, row sets, the halo lists a rank works out for a split matrix, and the row-split BiCGSTAB.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <vector>

#include "components/gas/rank_slabs.hpp"

using namespace vb::gas;

namespace {

// A 7-point convection-diffusion matrix on an n0 x n1 x n2 lattice (i fastest), periodic along x:
// diagonally dominant and not symmetric (upwinded convection along z), as the momentum systems.
SparseMatrix convection_diffusion(int n0, int n1, int n2) {
  std::vector<Eigen::Triplet<double, int>> t;
  auto row = [&](int i, int j, int k) { return (k * n1 + j) * n0 + i; };
  for (int k = 0; k < n2; ++k)
    for (int j = 0; j < n1; ++j)
      for (int i = 0; i < n0; ++i) {
        const int r = row(i, j, k);
        double diag = 2.0;  // the time term
        auto link = [&](int c, double a) {
          t.emplace_back(r, c, -a);
          diag += a;
        };
        link(row((i + n0 - 1) % n0, j, k), 1.0);
        link(row((i + 1) % n0, j, k), 1.0);
        if (j > 0) link(row(i, j - 1, k), 1.0);
        if (j + 1 < n1) link(row(i, j + 1, k), 1.0);
        if (k > 0) link(row(i, j, k - 1), 1.0 + 3.0);  // upwind: the flow comes from below
        if (k + 1 < n2) link(row(i, j, k + 1), 1.0);
        t.emplace_back(r, r, diag);
      }
  SparseMatrix a(n0 * n1 * n2, n0 * n1 * n2);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

}  // namespace

TEST(GasRankSlabs, ZSlabsCoverTheCellsInOrder) {
  // 80 cells over 3 ranks: 26, 27, 27; over 80 ranks one each.
  EXPECT_EQ(z_slab(80, 0, 3).k0, 0);
  EXPECT_EQ(z_slab(80, 0, 3).k1, 26);
  EXPECT_EQ(z_slab(80, 1, 3).k1, 53);
  EXPECT_EQ(z_slab(80, 2, 3).k1, 80);
  for (int r = 0; r < 80; ++r) EXPECT_EQ(z_slab(80, r, 80).k1 - z_slab(80, r, 80).k0, 1);
  EXPECT_EQ(z_slab(5, 0, 1).k1, 5);
}

TEST(GasRankSlabs, RankGridIsTheMostBoxesWithTheLeastHalo) {
  // The paper's 100 x 80 cells (x by z). The busiest box's halo: a z-cut face is as long as the
  // box is wide, an x-cut face as tall, times kXCutWeight (1.5); two faces a box past two boxes.
  // 2 ranks: one z-cut face of 100 against one x-cut of 1.5 x 80 = 120: slabs along z.
  EXPECT_EQ(gas_rank_grid(100, 80, 2, true), (std::array<int, 2>{1, 2}));
  // 24 ranks: 4 x 6 has 2 x 1.5 x 14 + 2 x 25 = 92 (6 x 4: 94, 3 x 8: 98, 8 x 3: 107, 1 x 24: 200).
  EXPECT_EQ(gas_rank_grid(100, 80, 24, true), (std::array<int, 2>{4, 6}));
  // 96 ranks: 8 x 12 (boxes 13 x 7 cells) has 2 x 1.5 x 7 + 2 x 13 = 47 (12 x 8: 48, 6 x 16: 49);
  // 384: 24 x 16 (5 x 5 cells) 2 x 1.5 x 5 + 2 x 5 = 25 (16 x 24: 26, 12 x 32: 27, 32 x 12: 29).
  EXPECT_EQ(gas_rank_grid(100, 80, 96, true), (std::array<int, 2>{8, 12}));
  EXPECT_EQ(gas_rank_grid(100, 80, 384, true), (std::array<int, 2>{24, 16}));
  // A periodic x is never cut: one column, as many rows as there are ranks (up to the 80 layers).
  EXPECT_EQ(gas_rank_grid(100, 80, 24, false), (std::array<int, 2>{1, 24}));
  EXPECT_EQ(gas_rank_grid(100, 80, 96, false), (std::array<int, 2>{1, 80}));
  // Every rank a box where the cells allow it, even when no shape with one cut axis fits: 384
  // ranks over 100 x 80; 7 ranks over 10 x 2 (7 is prime and more than the 2 rows).
  for (auto [nx, nz, p] : {std::array<int, 3>{100, 80, 384}, std::array<int, 3>{10, 2, 7}, std::array<int, 3>{10, 20, 6}}) {
    const std::array<int, 2> g = gas_rank_grid(nx, nz, p, true);
    EXPECT_EQ(g[0] * g[1], p) << nx << " x " << nz << " on " << p;
    EXPECT_LE(g[0], nx);
    EXPECT_LE(g[1], nz);
  }
  // More ranks than cells: one box a cell, the other ranks idle.
  EXPECT_EQ(gas_rank_grid(2, 3, 10, true), (std::array<int, 2>{2, 3}));
  EXPECT_EQ(gas_rank_grid(5, 5, 1, true), (std::array<int, 2>{1, 1}));
}

TEST(GasRankSlabs, HaloIsTheNeighbouringLayers) {
  // 4 x 3 x 6 lattice, rows split in three slabs of two z-layers (12 rows a layer): the middle
  // rank reads the top layer of the rank below and the bottom layer of the rank above, and they
  // read its two edge layers; nothing else.
  const SparseMatrix a = convection_diffusion(4, 3, 6);
  const std::vector<RowSet> ranges = {{0, 24}, {24, 48}, {48, 72}};
  RowHalo middle, bottom;
  middle.build(a, ranges, 1);
  bottom.build(a, ranges, 0);
  EXPECT_EQ(middle.halo_size(), 24u);
  EXPECT_EQ(bottom.halo_size(), 12u);
}

TEST(GasRankSlabs, RowSetsMergeAndIntersect) {
  RowSet s;
  s.add(0, 4);
  s.add(4, 6);  // adjacent: merged
  s.add(8, 8);  // empty: ignored
  s.add(10, 12);
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[0].end, 6u);
  EXPECT_EQ(s.size(), 8u);
  RowSet t;
  t.add(5, 11);
  const RowSet u = intersect(s, t);  // {5} and {10}
  ASSERT_EQ(u.parts.size(), 2u);
  EXPECT_EQ(u.parts[0].begin, 5u);
  EXPECT_EQ(u.parts[0].end, 6u);
  EXPECT_EQ(u.parts[1].begin, 10u);
  EXPECT_EQ(u.parts[1].end, 11u);
  EXPECT_TRUE(intersect(s, RowSet(6, 10)).empty());
}

TEST(GasRankSlabs, XSlabHaloIsTheNeighbouringPlanes) {
  // 6 x 3 x 4 lattice (i fastest), periodic along x as the test matrix is, split along x into
  // three slabs of two i-planes: each rank's rows are one short range per (j, k) line. The middle
  // rank reads one i-plane (12 rows) of each neighbour; an end rank one plane of its neighbour
  // and, through the periodic wrap, one of the rank at the other end.
  const int n0 = 6, n1 = 3, n2 = 4;
  const SparseMatrix a = convection_diffusion(n0, n1, n2);
  std::vector<RowSet> slabs(3);
  for (int k = 0; k < n2; ++k)
    for (int j = 0; j < n1; ++j)
      for (int r = 0; r < 3; ++r) {
        const std::size_t line = std::size_t((k * n1 + j) * n0);
        slabs[std::size_t(r)].add(line + std::size_t(2 * r), line + std::size_t(2 * r + 2));
      }
  EXPECT_EQ(slabs[1].parts.size(), std::size_t(n1 * n2));
  RowHalo middle, first;
  middle.build(a, slabs, 1);
  first.build(a, slabs, 0);
  EXPECT_EQ(middle.halo_size(), std::size_t(2 * n1 * n2));
  EXPECT_EQ(first.halo_size(), std::size_t(2 * n1 * n2));
}

TEST(GasRankSlabs, RowBicgstabOnManyRangesIsTheOneRangeToTheBit) {
  // The rows of one process as one range or as one range per lattice line (an x-slab's shape):
  // the same rows in the same order, so the same sums and the same iterates, bit for bit.
  const SparseMatrix a = convection_diffusion(6, 3, 8);
  const Eigen::Index n = a.rows();
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = std::cos(0.21 * double(i)) - 0.3;
  RowSet lines;
  for (std::size_t q = 0; q < std::size_t(n); q += 6) lines.parts.push_back({q, q + 6});  // not merged
  RowHalo halo;
  halo.build(a, {RowSet(0, std::size_t(n))}, 0);
  RowKrylovWork w1, w2;
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(n), x2 = Eigen::VectorXd::Zero(n);
  const LinearSolveResult r1 = bicgstab_rows(a, b, x1, RowSet(0, std::size_t(n)), halo, GasRanks{}, 1e-10, 200, w1);
  const LinearSolveResult r2 = bicgstab_rows(a, b, x2, lines, halo, GasRanks{}, 1e-10, 200, w2);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_GT(r1.iterations, 1);
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_EQ(x1[i], x2[i]) << "row " << i;
}

TEST(GasRankSlabs, RowBicgstabSolvesTheSystem) {
  // Reference: the sparse LU solution of the same system (Eigen's direct solver). One process
  // owns every row: the split solver must reach the tolerance it was given.
  const SparseMatrix a = convection_diffusion(6, 3, 8);
  const Eigen::Index n = a.rows();
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = std::sin(0.37 * double(i)) + 0.5;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  const Eigen::SparseMatrix<double> ac = a;
  lu.compute(ac);
  const Eigen::VectorXd exact = lu.solve(b);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  RowHalo halo;
  halo.build(a, {RowSet(0, std::size_t(n))}, 0);
  RowKrylovWork w;
  const LinearSolveResult r = bicgstab_rows(a, b, x, RowSet(0, std::size_t(n)), halo, GasRanks{}, 1e-10, 200, w);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 1);
  EXPECT_LE((a * x - b).norm(), 1e-10 * b.norm() * 1.0001);
  EXPECT_LT((x - exact).cwiseAbs().maxCoeff(), 1e-9 * exact.cwiseAbs().maxCoeff());
  // A zero right-hand side gives zero at once.
  Eigen::VectorXd x0 = Eigen::VectorXd::Ones(n);
  const LinearSolveResult z = bicgstab_rows(a, Eigen::VectorXd::Zero(n), x0, RowSet(0, std::size_t(n)), halo, GasRanks{}, 1e-10, 200, w);
  EXPECT_EQ(z.iterations, 0);
  EXPECT_EQ(x0.cwiseAbs().maxCoeff(), 0.0);
}
