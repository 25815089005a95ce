// Unit tests of the neighbour lists' building blocks (issue 15): the binning of particles into the
// cell grid, the carrying of contact histories from a row to its rebuilt row, and a rebuild's
// independence of the thread count and of the path its histories take.
#include <gtest/gtest.h>

#include <random>

#include "components/particles/dem/cell_grid.hpp"
#include "components/particles/dem/neighbour_list.hpp"

using namespace vb::dem;

namespace {

// n spheres of radius 0.2-0.3 mm at random in [lo, hi]^3, a few outside the grid's box [0, 4 mm]^3.
ParticleStore random_store(std::size_t n, unsigned seed, double lo = -0.0005, double hi = 0.0045) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi), r(0.2e-3, 0.3e-3);
  ParticleStore s;
  s.resize(n);
  s.n_free = n;
  for (auto& p : s.pos) p = {u(rng), u(rng), u(rng), r(rng)};
  return s;
}

const CellGrid kGrid({0, 0, 0}, {0.004, 0.004, 0.004}, 0.65e-3);

}  // namespace

TEST(DemNeighbourBuild, BinningPutsEachParticleInItsCellInIndexOrder) {
  const ParticleStore s = random_store(3000, 3);
  CellBins one;
  bin_particles(kGrid, s.pos.data(), s.size(), 1, one);
  ASSERT_EQ(one.cell_start.size(), kGrid.cells() + 1);
  EXPECT_EQ(one.cell_start.front(), 0u);
  EXPECT_EQ(one.cell_start.back(), s.size());
  std::vector<int> seen(s.size(), 0);
  for (std::size_t c = 0; c < kGrid.cells(); ++c) {
    ASSERT_LE(one.cell_start[c], one.cell_start[c + 1]);
    for (std::uint32_t m = one.cell_start[c]; m < one.cell_start[c + 1]; ++m) {
      const std::uint32_t i = one.items[m];
      ++seen[i];
      EXPECT_EQ(kGrid.cell_of(s.pos[i].x, s.pos[i].y, s.pos[i].z), c) << "particle " << i;
      EXPECT_EQ(one.position[m].x, s.pos[i].x);
      EXPECT_EQ(one.position[m].r, s.pos[i].r);
      if (m > one.cell_start[c]) {
        EXPECT_LT(one.items[m - 1], i) << "cell " << c;
      }
    }
  }
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(seen[i], 1) << "particle " << i;
  // The same bins for any thread count, also with fewer particles than threads.
  for (int threads : {2, 3, 7}) {
    CellBins more;
    bin_particles(kGrid, s.pos.data(), s.size(), threads, more);
    EXPECT_EQ(more.cell_start, one.cell_start) << threads << " threads";
    EXPECT_EQ(more.items, one.items) << threads << " threads";
    CellBins few;
    bin_particles(kGrid, s.pos.data(), 2, threads, few);
    EXPECT_EQ(few.cell_start.back(), 2u);
  }
}

TEST(DemNeighbourBuild, RowHistoriesFollowTheirNeighbours) {
  const std::vector<std::uint32_t> old_nbr = {2, 5, 9, 11};
  const std::vector<Vec3> old_hist = {{1, 0, 0}, {2, 0, 0}, {-0.0, 0.0, -0.0}, {4, 0, 0}};
  const std::vector<std::uint32_t> nbr = {1, 5, 7, 9, 12};
  std::vector<Vec3> hist(nbr.size(), Vec3{7, 7, 7});
  carry_row_histories(old_nbr.data(), old_hist.data(), old_nbr.size(), nbr.data(), hist.data(), nbr.size());
  const double expect_x[] = {0, 2, 0, 0, 0};
  for (std::size_t k = 0; k < nbr.size(); ++k) {
    EXPECT_EQ(hist[k].x, expect_x[k]) << k;
    EXPECT_EQ(hist[k].y, 0.0) << k;
  }
  // A zero history of either sign arrives as +0 (as through pair_histories() and restore()).
  EXPECT_FALSE(std::signbit(hist[3].x));
  EXPECT_FALSE(std::signbit(hist[3].z));
  // An empty old row clears the new one.
  carry_row_histories(nullptr, nullptr, 0, nbr.data(), hist.data(), nbr.size());
  for (const Vec3& h : hist) EXPECT_TRUE(is_zero(h));
}

// A rebuild gives the same lists on any thread count, and carries the same histories row by row
// (no renumbering) as through the ordered collect and restore() (an identity renumbering).
TEST(DemNeighbourBuild, RebuildIsTheSameForEveryThreadCountAndHistoryPath) {
  ParticleStore s = random_store(2500, 5, 0.0, 0.004);
  const std::vector<Wall> walls = {Wall({0, 0, 0}, {0, 0, 1}), Wall({0, 0, 0}, {1, 0, 0}),
                                   Wall({0.004, 0, 0}, {-1, 0, 0})};
  std::vector<WallState> states;
  for (const Wall& w : walls) states.push_back(w.state(0.0));
  const double skin = 0.05e-3;
  auto first_build = [&](int threads) {
    NeighbourList nl;
    nl.threads = threads;
    nl.rebuild(s, kGrid, skin, true, walls, states, {});
    // Give every third pair and wall entry a history.
    for (std::size_t k = 0; k < nl.history.size(); k += 3) nl.history[k] = Vec3{1e-6 * double(k), 1.0, -2.0};
    for (std::size_t k = 0; k < nl.wall_history.size(); k += 3) nl.wall_history[k] = Vec3{double(k), 0.5, 0.0};
    return nl;
  };
  const NeighbourList before = first_build(1);
  const std::vector<NeighbourList> before_on = {first_build(1), first_build(2), first_build(3)};
  ASSERT_GT(before.nbr.size(), 1000u);
  ASSERT_GT(before.wall_particle.size(), 100u);
  // Move the particles a little (some pairs leave the skin, some enter), then rebuild.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> kick(-0.03e-3, 0.03e-3);
  for (auto& p : s.pos) p.x += kick(rng), p.y += kick(rng), p.z += kick(rng);
  std::vector<std::uint32_t> identity(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) identity[i] = std::uint32_t(i);

  NeighbourList by_collect = before;
  by_collect.rebuild(s, kGrid, skin, true, walls, states, identity);
  std::size_t carried = 0;
  for (const Vec3& h : by_collect.history) carried += !is_zero(h);
  EXPECT_GT(carried, 300u);
  for (int threads : {1, 2, 3}) {
    NeighbourList nl = before_on[threads - 1];
    EXPECT_EQ(nl.nbr, before.nbr) << threads;
    nl.rebuild(s, kGrid, skin, true, walls, states, {});
    EXPECT_EQ(nl.row_start, by_collect.row_start) << threads;
    EXPECT_EQ(nl.nbr, by_collect.nbr) << threads;
    EXPECT_EQ(nl.row_work, by_collect.row_work) << threads;
    EXPECT_EQ(nl.wall_particle, by_collect.wall_particle) << threads;
    EXPECT_EQ(nl.wall_index, by_collect.wall_index) << threads;
    EXPECT_EQ(nl.wall_clearance, by_collect.wall_clearance) << threads;
    ASSERT_EQ(nl.history.size(), by_collect.history.size());
    for (std::size_t k = 0; k < nl.history.size(); ++k) {
      EXPECT_EQ(nl.history[k].x, by_collect.history[k].x) << threads << " threads, entry " << k;
      EXPECT_EQ(nl.history[k].z, by_collect.history[k].z) << threads << " threads, entry " << k;
    }
    ASSERT_EQ(nl.wall_history.size(), by_collect.wall_history.size());
    for (std::size_t k = 0; k < nl.wall_history.size(); ++k)
      EXPECT_EQ(nl.wall_history[k].x, by_collect.wall_history[k].x) << threads << " threads, wall entry " << k;
  }
}

// The lists hold exactly the pairs j > i closer than r_i + r_j + skin (a brute-force check over
// all pairs): radii from 0.05 to 0.3 mm, some beads in a thin layer, a few far outside the grid's
// box (clamped into its edge cells), free beads and prescribed ones.
TEST(DemNeighbourBuild, ListsAreEveryPairWithinTheSkinForMixedSizesAndOutliers) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 0.004), r(0.05e-3, 0.3e-3), thin(0.0, 0.0004);
  ParticleStore s;
  const std::size_t n = 1500, n_free = 1200;
  s.resize(n);
  s.n_free = n_free;
  for (std::size_t k = 0; k < n; ++k) s.pos[k] = {u(rng), k % 3 == 0 ? thin(rng) : u(rng), u(rng), r(rng)};
  s.pos[7] = {0.05, 0.0, 0.0, 0.2e-3};    // far away on its own
  s.pos[8] = {0.0502, 0.0, 0.0, 0.1e-3};  // and a partner of it
  s.pos[1300] = {-0.03, 0.001, 0.002, 0.25e-3};
  const double skin = 0.04e-3;
  for (bool prescribed : {true, false}) {
    NeighbourList nl;
    nl.threads = 2;
    nl.rebuild(s, kGrid, skin, prescribed, {}, {}, {});
    std::size_t expected = 0;
    for (std::size_t i = 0; i < n_free; ++i) {
      std::vector<std::uint32_t> want;
      for (std::size_t j = i + 1; j < (prescribed ? n : n_free); ++j) {
        const PosRad& a = s.pos[i];
        const PosRad& b = s.pos[j];
        const double d2 = (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z);
        const double cut = a.r + b.r + skin;
        if (d2 < cut * cut) want.push_back(std::uint32_t(j));
      }
      const std::vector<std::uint32_t> got(nl.nbr.begin() + nl.row_start[i], nl.nbr.begin() + nl.row_start[i + 1]);
      EXPECT_EQ(got, want) << "row " << i << (prescribed ? " with" : " without") << " prescribed";
      expected += want.size();
    }
    EXPECT_EQ(nl.nbr.size(), expected);
    EXPECT_GT(expected, 2000u);
  }
}
