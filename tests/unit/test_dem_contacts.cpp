// The DEM's per-particle contact count (DemSolver::count_contacts, published by particles/dem as
// <writes>.contacts) against an arrangement whose contacts are known and against the force loop's
// own totals in a settling cloud.
#include <gtest/gtest.h>

#include <random>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/scene.hpp"

using namespace vb;

// Four beads of radius 0.25 mm in a row along x on the floor, neighbours overlapping by 1 um and
// each pressed 1 um into the floor, and one bead alone well away from everything. Listed out of
// their order along the row (the solver also sorts internally): index 3, 2, 4, 1 from left to
// right, so the counts are 2, 3, 3, 2 (neighbours + floor) and 0 for the lone bead.
TEST(DemContacts, CountsPerParticleMatchAKnownArrangement) {
  const double r = 0.25e-3, d = 2 * r - 1e-6, z = r - 1e-6;
  vb::dem::DemSettings s;
  s.dt = 1e-6;
  s.domain_lo = {0, 0, 0};
  s.domain_hi = {0.004, 0.004, 0.004};
  s.threads = 1;
  vb::dem::MaterialTable mats;
  mats.add(vb::dem::Material{});
  vb::dem::DemSolver dem(s, mats);
  dem.add_wall(vb::dem::Wall({0, 0, 0}, {0, 0, 1}));
  dem.set_gravity(vb::dem::constant_gravity({0, 0, 0}));
  ParticleSet ps;
  vb::dem::add_sphere(ps, {0.003, 0.003, 0.003}, r, 2500.0);
  vb::dem::add_sphere(ps, {0.001 + 3 * d, 0.002, z}, r, 2500.0);
  vb::dem::add_sphere(ps, {0.001 + d, 0.002, z}, r, 2500.0);
  vb::dem::add_sphere(ps, {0.001, 0.002, z}, r, 2500.0);
  vb::dem::add_sphere(ps, {0.001 + 2 * d, 0.002, z}, r, 2500.0);
  dem.initialise(ps);
  std::vector<std::uint16_t> n = {7};
  dem.count_contacts(n);
  EXPECT_EQ(n, (std::vector<std::uint16_t>{0, 2, 3, 2, 3}));
  const auto st = dem.stats();  // the force loop's own totals at set-up
  EXPECT_EQ(st.pair_contacts, 3u);
  EXPECT_EQ(st.wall_contacts, 4u);
}

// In a settling cloud the counts agree with the force loop's totals at every step:
// sum over particles = 2 x pair contacts + wall contacts.
TEST(DemContacts, CountsAgreeWithTheForceLoopInASettlingCloud) {
  vb::dem::DemSettings s;
  s.dt = 2e-6;
  s.domain_lo = {0, 0, 0};
  s.domain_hi = {0.004, 0.004, 0.008};
  s.threads = 1;
  vb::dem::MaterialTable mats;
  mats.add(vb::dem::Material{});
  vb::dem::DemSolver dem(s, mats);
  dem.add_wall(vb::dem::Wall({0, 0, 0}, {0, 0, 1}));
  dem.add_wall(vb::dem::Wall({0, 0, 0}, {1, 0, 0}));
  dem.add_wall(vb::dem::Wall({0.004, 0, 0}, {-1, 0, 0}));
  dem.add_wall(vb::dem::Wall({0, 0, 0}, {0, 1, 0}));
  dem.add_wall(vb::dem::Wall({0, 0.004, 0}, {0, -1, 0}));
  dem.set_gravity(vb::dem::constant_gravity({0, 0, -9.81}));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0004, 0.0036);
  ParticleSet ps;
  for (int k = 0; k < 150; ++k) {  // a loose column, no initial overlaps
    const int i = k % 5, j = (k / 5) % 5, l = k / 25;
    vb::dem::add_sphere(ps, {0.0005 + 0.00075 * i, 0.0005 + 0.00075 * j, 0.0003 + 0.00052 * l + 1e-6 * u(rng)}, 0.25e-3, 2500.0);
  }
  dem.initialise(ps);
  std::size_t checked_with_contacts = 0;
  for (int step = 0; step < 4000; ++step) {
    dem.step();
    if (step % 200 != 199) continue;
    std::vector<std::uint16_t> n;
    dem.count_contacts(n);
    std::size_t sum = 0;
    for (auto c : n) sum += c;
    const auto st = dem.stats();
    EXPECT_EQ(sum, 2 * st.pair_contacts + st.wall_contacts) << "step " << step;
    if (st.pair_contacts > 0) ++checked_with_contacts;
  }
  EXPECT_GT(checked_with_contacts, 5u);  // the column has collapsed into a bed
}
