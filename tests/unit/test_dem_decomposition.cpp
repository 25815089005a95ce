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
