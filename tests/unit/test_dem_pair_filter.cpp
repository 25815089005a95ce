// The pair loop's candidate tests (issue 15): the AVX-512 and AVX2 ones, which test eight or four
// list entries at a time across row boundaries, and the scalar one must queue the same contacts
// in the same order. Checked on a random cloud with stored histories, some of them on pairs that no longer
// touch (contacts that have just ended), for 1, 2 and 3 thread blocks: forces, torques and
// histories bitwise (signs of zero included), the touching flags, and the contact counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "components/particles/dem/contact_forces.hpp"
#include "components/particles/dem/material.hpp"
#include "components/particles/dem/neighbour_list.hpp"
#include "components/particles/dem/pair_batch.hpp"
#include "framework/core/errors.hpp"

using namespace vb;
using namespace vb::dem;

namespace {

// n free beads of radius 0.2-0.3 mm at random in a 4 mm box, dense enough that about a third of
// them touch a neighbour, with random velocities and spins; the last `prescribed` are prescribed.
ParticleStore random_store(std::size_t n, std::size_t prescribed, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 0.004), r(0.2e-3, 0.3e-3), v(-0.1, 0.1), w(-50.0, 50.0);
  ParticleStore s;
  s.resize(n);
  s.n_free = n - prescribed;
  for (std::size_t i = 0; i < n; ++i) {
    s.pos[i] = {u(rng), u(rng), u(rng), r(rng)};
    const double m = 2500.0 * 4.0 / 3.0 * M_PI * std::pow(s.pos[i].r, 3);
    s.mass[i] = m;
    s.inv_inertia[i] = 1.0 / (0.4 * m * s.pos[i].r * s.pos[i].r);
    s.vel[i] = {v(rng), v(rng), v(rng), w(rng), w(rng), w(rng), i < s.n_free ? 1.0 / m : 0.0, 0, 0};
    s.ft[i] = {0, 0, 0, 0, 0, 0};
  }
  return s;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(DemPairFilter, WideTestsQueueTheScalarTestsContacts) {
  int tested = 0;
  for (const char* isa : {"avx2", "avx512"}) {
  BatchKernel wide;
  try {
    wide = batch_kernel(isa);
  } catch (const ConfigError&) {
    std::printf("[ figures  ] %s: not supported by this CPU, skipped\n", isa);
    continue;
  }
  ++tested;
  ASSERT_NE(wide.filter, nullptr) << isa;
  MaterialTable materials;
  materials.add(Material{});
  materials.finalise();
  const CellGrid grid({0, 0, 0}, {0.004, 0.004, 0.004}, 0.65e-3);
  for (int threads : {1, 2, 3}) {
    ParticleStore s = random_store(2500, 200, 21);
    NeighbourList nl;
    nl.threads = threads;
    nl.rebuild(s, grid, 0.05e-3, true, {}, {}, {});
    // Histories on every third entry, touching or not; a few of them -0 (a zero of either sign).
    std::size_t stale = 0;
    for (std::size_t k = 0; k < nl.history.size(); k += 3) {
      nl.history[k] = k % 15 == 0 ? Vec3{-0.0, 0.0, -0.0} : Vec3{1e-7 * double(k % 97), -2e-6, 3e-7};
      const PosRad a = s.pos[nl.pair_row[k]], b = s.pos[nl.nbr[k]];
      const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z, rs = a.r + b.r;
      stale += !(dx * dx + dy * dy + dz * dz < rs * rs);
    }
    nl.mark_histories();
    ASSERT_GT(nl.nbr.size(), 3000u);
    ASSERT_GT(stale, 300u) << "the cloud should hold histories of pairs that no longer touch";

    ContactContext ctx{materials.pair_table(), 1, 1e-6, false, wide.evaluate, nullptr};
    ParticleStore s_scalar = s, s_wide = s;
    NeighbourList nl_scalar = nl, nl_wide = nl;
    std::vector<std::vector<ForceTorque>> spill;
    const ContactCounts scalar = add_contact_forces(s_scalar, nl_scalar, {}, {}, ctx, spill);
    ctx.filter = wide.filter;
    const ContactCounts eight = add_contact_forces(s_wide, nl_wide, {}, {}, ctx, spill);

    EXPECT_EQ(eight.pairs, scalar.pairs) << threads << " threads";
    EXPECT_GT(scalar.pairs, 500u);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const ForceTorque &a = s_scalar.ft[i], &b = s_wide.ft[i];
      ASSERT_TRUE(same_bits(a.fx, b.fx) && same_bits(a.fy, b.fy) && same_bits(a.fz, b.fz) && same_bits(a.tx, b.tx) &&
                  same_bits(a.ty, b.ty) && same_bits(a.tz, b.tz))
          << threads << " threads, particle " << i;
    }
    std::size_t ended = 0;
    for (std::size_t k = 0; k < nl.nbr.size(); ++k) {
      const Vec3 &a = nl_scalar.history[k], &b = nl_wide.history[k];
      ASSERT_TRUE(same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z)) << threads << " threads, entry " << k;
      // The flags are the touching test's outcome, on both paths.
      const PosRad p = s.pos[nl.pair_row[k]], q = s.pos[nl.nbr[k]];
      const double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z, rs = p.r + q.r;
      const bool touching = dx * dx + dy * dy + dz * dz < rs * rs;
      ASSERT_EQ(nl_wide.history_set[k], std::uint8_t(touching)) << threads << " threads, entry " << k;
      ASSERT_EQ(nl_scalar.history_set[k], std::uint8_t(touching)) << threads << " threads, entry " << k;
      if (!touching) {
        EXPECT_TRUE(is_zero(b)) << "a pair that does not touch keeps no history, entry " << k;
        ended += !is_zero(nl.history[k]);
      }
    }
    EXPECT_GT(ended, 300u);
  }
  }
  if (tested == 0) GTEST_SKIP() << "this CPU has neither AVX2 nor AVX-512; the scalar test is the only one it runs";
}

// The rebuild's AVX-512 candidate scan (eight binned records at a time, one chunk per run of
// cells) builds the scalar scan's lists entry for entry, with the same counts for the skin's
// choice and the row work: mixed radii, a few beads far outside the grid's box (clamped into its
// edge cells), prescribed beads, sorted and unsorted stores, 1 to 3 threads.
TEST(DemPairFilter, EightWideScanBuildsTheScalarScansLists) {
  BatchKernel wide;
  try {
    wide = batch_kernel("avx512");
  } catch (const ConfigError&) {
    GTEST_SKIP() << "this CPU has no AVX-512; the scalar scan is the only one it runs";
  }
  ASSERT_NE(wide.scan, nullptr);
  const CellGrid grid({0, 0, 0}, {0.004, 0.004, 0.004}, 0.65e-3);
  for (bool sorted : {false, true}) {
    ParticleStore s = random_store(3000, 150, 5);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> far(-0.01, 0.014), small(0.05e-3, 0.3e-3);
    for (std::size_t i = 0; i < s.size(); i += 7) s.pos[i].r = small(rng);
    for (std::size_t i = 3; i < s.size(); i += 211) s.pos[i].x = far(rng), s.pos[i].z = far(rng);
    if (sorted) {  // index order = cell order, as after the solver's spatial sort
      std::vector<std::uint32_t> order(s.n_free);
      for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return grid.cell_of(s.pos[a].x, s.pos[a].y, s.pos[a].z) < grid.cell_of(s.pos[b].x, s.pos[b].y, s.pos[b].z);
      });
      for (std::uint32_t i = std::uint32_t(s.n_free); i < s.size(); ++i) order.push_back(i);
      s.permute(order);
    }
    for (int threads : {1, 2, 3}) {
      NeighbourList scalar, eight;
      scalar.threads = eight.threads = threads;
      eight.scan = wide.scan;
      scalar.rebuild(s, grid, 0.06e-3, true, {}, {}, {});
      eight.rebuild(s, grid, 0.06e-3, true, {}, {}, {});
      ASSERT_GT(scalar.nbr.size(), 3000u);
      EXPECT_EQ(eight.row_start, scalar.row_start) << threads << " threads, sorted " << sorted;
      EXPECT_EQ(eight.nbr, scalar.nbr) << threads << " threads, sorted " << sorted;
      EXPECT_EQ(eight.pair_row, scalar.pair_row) << threads << " threads, sorted " << sorted;
      EXPECT_EQ(eight.row_work, scalar.row_work) << threads << " threads, sorted " << sorted;
      EXPECT_EQ(eight.candidates_half_skin, scalar.candidates_half_skin) << threads << " threads";
      EXPECT_EQ(eight.own_candidates, scalar.own_candidates) << threads << " threads";
      EXPECT_GT(scalar.candidates_half_skin, 0u);
    }
  }
}
