// The slabs of a run over ranks (components/particles/dem/decomposition.hpp): who owns a point,
// who needs its ghost, cuts that even out the counts, and when they are moved.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "components/particles/dem/decomposition.hpp"

using namespace vb::dem;

TEST(DemDecomposition, SlabsAreClosedBelowAndOpenAbove) {
  const SlabCuts c({0.1, 0.2});
  EXPECT_EQ(c.ranks(), 3);
  EXPECT_EQ(c.owner_of(-1.0), 0);
  EXPECT_EQ(c.owner_of(0.0999), 0);
  EXPECT_EQ(c.owner_of(0.1), 1);  // a point on a cut belongs to the slab above it
  EXPECT_EQ(c.owner_of(0.1999), 1);
  EXPECT_EQ(c.owner_of(0.2), 2);
  EXPECT_EQ(c.owner_of(5.0), 2);
  EXPECT_EQ(c.lo(0), -INFINITY);
  EXPECT_EQ(c.hi(2), INFINITY);
  EXPECT_EQ(c.hi(0), 0.1);
  EXPECT_EQ(c.lo(2), 0.2);
}

TEST(DemDecomposition, GhostsGoToEverySlabWithinReach) {
  // Slabs narrower than the reach: a point's ghost goes two slabs away.
  const SlabCuts c({0.1, 0.2, 0.3});
  std::vector<int> near;
  c.ranks_within(0.15, 0.01, 1, near);
  EXPECT_TRUE(near.empty());  // deep inside its slab
  c.ranks_within(0.195, 0.01, 1, near);
  EXPECT_EQ(near, std::vector<int>({2}));
  near.clear();
  c.ranks_within(0.15, 0.16, 1, near);
  EXPECT_EQ(near, std::vector<int>({0, 2, 3}));
  // Brute force over random points: rank r needs x exactly when x lies in [lo_r - w, hi_r + w].
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.5);
  for (int t = 0; t < 2000; ++t) {
    const double x = u(rng), w = 0.05 * u(rng) + 0.01;
    const int self = c.owner_of(x);
    near.clear();
    c.ranks_within(x, w, self, near);
    for (int r = 0; r < c.ranks(); ++r) {
      const bool needs = r != self && x >= c.lo(r) - w && x < c.hi(r) + w;
      const bool sent = std::find(near.begin(), near.end(), r) != near.end();
      EXPECT_EQ(needs, sent) << "x " << x << " w " << w << " rank " << r;
    }
  }
}

TEST(DemDecomposition, BalancedCutsEvenOutABedThatFillsPartOfTheBox) {
  // A bed crowded into the left third of the box (as a bed fills the lower part of a box when
  // cut along z): equal counts per slab, not equal widths.
  std::mt19937 rng(11);
  std::exponential_distribution<double> e(30.0);
  std::vector<double> x;
  for (int i = 0; i < 20000; ++i) x.push_back(std::min(0.2, e(rng)));
  for (int ranks : {2, 3, 6}) {
    const SlabCuts c = balanced_cuts(x_histogram(x, 0.0, 0.2, 4096), 0.0, 0.2, ranks);
    std::vector<std::int64_t> count(std::size_t(ranks), 0);
    for (double v : x) ++count[std::size_t(c.owner_of(v))];
    // One bin (0.2 / 4096 m) holds at most a few dozen particles here: within 2 % of equal.
    for (std::int64_t n : count) EXPECT_NEAR(double(n), 20000.0 / ranks, 0.02 * 20000.0 / ranks) << ranks;
    EXPECT_FALSE(imbalanced(count));
  }
}

TEST(DemDecomposition, HistogramsOfPartsAddUpToTheWhole) {
  // The ranks' histograms are summed exactly, so every rank derives the same cuts.
  std::vector<double> a{0.0, 0.05, 0.19, -1.0}, b{0.1, 0.3, 0.2}, all = a;
  all.insert(all.end(), b.begin(), b.end());
  std::vector<std::int64_t> ha = x_histogram(a, 0.0, 0.2, 8), hb = x_histogram(b, 0.0, 0.2, 8);
  for (std::size_t k = 0; k < ha.size(); ++k) ha[k] += hb[k];
  EXPECT_EQ(ha, x_histogram(all, 0.0, 0.2, 8));
  EXPECT_EQ(ha.front(), 2);  // -1 clamps into the first bin
  EXPECT_EQ(ha.back(), 3);   // 0.19, 0.2 and 0.3 into the last
}

TEST(DemDecomposition, CutsMoveWhenTheBusiestRankPassesTenPercentOverTheMean) {
  EXPECT_FALSE(imbalanced({100, 100, 100}));
  EXPECT_FALSE(imbalanced({110, 95, 95}));   // 110 / 100 = 1.10: at the limit, kept
  EXPECT_TRUE(imbalanced({112, 94, 94}));    // 1.12
  EXPECT_TRUE(imbalanced({200, 0}));
}

TEST(DemDecomposition, AGridOfBoxesOwnsEveryPointOnceAndSendsGhostsToEveryBoxWithinReach) {
  // 3 columns, each cut along z at its own heights (as a bed's columns differ).
  const RankGrid g(SlabCuts({0.1, 0.2}), {SlabCuts({0.05}), SlabCuts({0.07}), SlabCuts({0.03})});
  EXPECT_EQ(g.ranks(), 6);
  EXPECT_EQ(g.owner_of(0.05, 0.01), 0);
  EXPECT_EQ(g.owner_of(0.05, 0.06), 1);
  EXPECT_EQ(g.owner_of(0.15, 0.06), 2);  // column 1 cuts at 0.07
  EXPECT_EQ(g.owner_of(0.25, 0.06), 5);  // column 2 cuts at 0.03
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-0.05, 0.35), uz(-0.02, 0.12);
  auto box_of = [&](int rank, double& xl, double& xh, double& zl, double& zh) {
    const int c = rank / 2, r = rank % 2;
    xl = g.column_cuts().lo(c), xh = g.column_cuts().hi(c);
    zl = g.row_cuts(c).lo(r), zh = g.row_cuts(c).hi(r);
  };
  std::vector<int> near;
  for (int t = 0; t < 3000; ++t) {
    const double x = ux(rng), z = uz(rng), w = 0.02;
    const int self = g.owner_of(x, z);
    double xl, xh, zl, zh;
    box_of(self, xl, xh, zl, zh);
    EXPECT_TRUE(x >= xl && x < xh && z >= zl && z < zh);
    near.clear();
    g.ranks_within(x, z, w, self, near);
    for (int r = 0; r < g.ranks(); ++r) {
      box_of(r, xl, xh, zl, zh);
      const bool needs = r != self && x >= xl - w && x < xh + w && z >= zl - w && z < zh + w;
      EXPECT_EQ(needs, std::find(near.begin(), near.end(), r) != near.end()) << x << " " << z << " rank " << r;
    }
  }
}

TEST(DemDecomposition, GridShapeFollowsTheBed) {
  // The full case's bed: 200 mm wide, about 60 mm high, cutoff 0.66 mm. Two ranks: slabs (a cut
  // along z would cross 200 mm, one along x 60 mm); 24: 8 x 3 boxes (ghosts 0.12 per owned
  // against 0.16 for slabs); 384: boxes, since slabs 0.52 mm wide would hold 2.5 per owned.
  EXPECT_EQ(choose_grid_shape(2, 0.2, 0.06, 0.00066).columns, 2);
  EXPECT_EQ(choose_grid_shape(24, 0.2, 0.06, 0.00066).columns, 8);
  const GridShape s = choose_grid_shape(384, 0.2, 0.06, 0.00066);
  EXPECT_EQ(s.columns * s.rows, 384);
  EXPECT_GT(s.rows, 1);
  const double slabs = 2.0 * 0.00066 * 384 / 0.2;
  const double boxes = 2.0 * 0.00066 * s.columns / 0.2 + 2.0 * 0.00066 * s.rows / 0.06;
  EXPECT_LT(boxes, 0.5 * slabs);
  EXPECT_EQ(choose_grid_shape(7, 0.2, 0.06, 0.00066).columns, 7);  // a prime: slabs
}

TEST(DemDecomposition, BalancedGridEvensOutCountsInEveryColumnAndRow) {
  std::mt19937 rng(2);
  std::exponential_distribution<double> e(30.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x, z;
  for (int i = 0; i < 40000; ++i) {
    x.push_back(std::min(0.2, e(rng)));
    z.push_back(0.06 * u(rng) * u(rng));  // denser at the bottom
  }
  const SlabCuts cols = balanced_cuts(x_histogram(x, 0.0, 0.2, 4096), 0.0, 0.2, 4);
  std::vector<std::int64_t> hz;
  for (int c = 0; c < 4; ++c) {
    std::vector<double> zc;
    for (std::size_t q = 0; q < x.size(); ++q)
      if (cols.owner_of(x[q]) == c) zc.push_back(z[q]);
    const auto h = x_histogram(zc, 0.0, 0.1, 1024);
    hz.insert(hz.end(), h.begin(), h.end());
  }
  const RankGrid g = balanced_grid(x_histogram(x, 0.0, 0.2, 4096), 0.0, 0.2, 4, hz, 0.0, 0.1, 3);
  std::vector<std::int64_t> count(12, 0);
  for (std::size_t q = 0; q < x.size(); ++q) ++count[std::size_t(g.owner_of(x[q], z[q]))];
  for (std::int64_t n : count) EXPECT_NEAR(double(n), 40000.0 / 12, 0.05 * 40000.0 / 12);
  EXPECT_FALSE(imbalanced(count));
}
