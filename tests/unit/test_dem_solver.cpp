// Unit tests of the DEM solver's machinery: the time-step check, diagnostics, neighbour lists
// against a brute-force search, copy-in/copy-out order, wall bounds.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <random>
#include <set>
#include <sstream>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/kernels/effective_properties.hpp"
#include "components/particles/dem/kernels/time_scales.hpp"
#include "components/particles/dem/scene.hpp"
#include "framework/core/errors.hpp"

using namespace vb;
using namespace vb::dem;

namespace {
constexpr double kR = 0.25e-3, kRho = 2500.0;

DemSettings box(double dt = 1e-6) {
  DemSettings s;
  s.dt = dt;
  s.domain_lo = {0, 0, 0};
  s.domain_hi = {0.004, 0.004, 0.004};
  s.threads = 1;
  return s;
}

MaterialTable glass() {
  MaterialTable t;
  t.add(Material{});
  return t;
}

ParticleSet random_cloud(int n, unsigned seed, double lo = 0.0005, double hi = 0.0035) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi), rr(0.8 * kR, 1.2 * kR);
  ParticleSet ps;
  for (int i = 0; i < n; ++i) add_sphere(ps, {u(rng), u(rng), u(rng)}, rr(rng), kRho, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ParticleKind::free, 0, 1000 + 7 * i);
  return ps;
}
}  // namespace

TEST(DemSolver, TimeStepCheckWarnsAndRefuses) {
  const double g = shear_modulus(1e6, 0.22);
  const double tr = rayleigh_time(kR, kRho, g, 0.22);  // 6.7e-5 s
  ParticleSet ps;
  add_sphere(ps, {0.002, 0.002, 0.002}, kR, kRho);
  {
    DemSolver dem(box(1e-6), glass());
    dem.initialise(ps);
    EXPECT_NEAR(dem.time_step_report().rayleigh_time, tr, 1e-12);
    EXPECT_GT(dem.time_step_report().contact_duration, 1e-5);
  }
  {  // 0.2 T_R < dt < T_R: a warning naming the numbers
    std::ostringstream log;
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
    auto old = spdlog::default_logger();
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("t", sink));
    DemSolver dem(box(0.5 * tr), glass());
    dem.initialise(ps);
    spdlog::set_default_logger(old);
    EXPECT_NE(log.str().find("Rayleigh time"), std::string::npos) << log.str();
    EXPECT_NE(log.str().find("0.2 T_R"), std::string::npos) << log.str();
  }
  {  // dt > T_R: refused with the numbers, unless allowed
    DemSolver dem(box(2.0 * tr), glass());
    try {
      dem.initialise(ps);
      FAIL() << "dt > T_R accepted";
    } catch (const RunError& e) {
      EXPECT_NE(std::string(e.what()).find("T_R"), std::string::npos) << e.what();
    }
    // Allowed only while the contact keeps 2.5 steps (tests/hard, case 1): 1.2 T_R = 0.39 t_c at
    // 0.1 m/s.
    DemSettings s = box(1.2 * tr);
    s.allow_large_dt = true;
    s.characteristic_speed = 0.1;
    DemSolver ok(s, glass());
    EXPECT_NO_THROW(ok.initialise(ps));
  }
}

TEST(DemSolver, NonFiniteStateIsReportedWithParticleAndTime) {
  DemSolver dem(box(), glass());
  ParticleSet ps;
  add_sphere(ps, {0.001, 0.002, 0.002}, kR, kRho, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ParticleKind::free, 0, 11);
  add_sphere(ps, {0.003, 0.002, 0.002}, kR, kRho, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ParticleKind::free, 0, 42);
  dem.initialise(ps);
  dem.run(3);
  std::vector<Eigen::Vector3d> f(2, Eigen::Vector3d::Zero());
  f[1].x() = std::nan("");
  try {
    // Caught as it is handed over, before any step uses it (tests/hard, case 7).
    dem.set_external_forces(f);
    dem.run(2);
    FAIL() << "NaN not detected";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("non-finite external force"), std::string::npos) << m;
    EXPECT_NE(m.find("particle 1 (id 42)"), std::string::npos) << m;
    EXPECT_NE(m.find("t = 3e-06"), std::string::npos) << m;
  }
}

TEST(DemSolver, CountsParticlesOutsideTheDomain) {
  DemSettings s = box();
  s.stop_outside_domain = false;  // count only (by default the run stops: tests/hard, case 6)
  DemSolver dem(s, glass());
  dem.set_gravity(constant_gravity({0, 0, 0}));
  ParticleSet ps;
  add_sphere(ps, {0.002, 0.002, 0.002}, kR, kRho);
  add_sphere(ps, {0.002, 0.002, 0.0039}, kR, kRho, {0, 0, 1.0});  // leaves through the top
  dem.initialise(ps);
  EXPECT_EQ(dem.count_outside_domain(), 0u);
  dem.run(300);
  EXPECT_EQ(dem.count_outside_domain(), 1u);
}

// The lists must never miss a contact: the solver's contact counts must equal a brute-force
// count, through rebuilds, sorts and thread counts, with a vibrating floor, a sliding side wall
// and prescribed particles moving with their own law (the rebuild test's wall and prescribed
// parts).
TEST(DemSolver, NeighbourListsMatchBruteForce) {
  auto floor_law = std::make_shared<SinusoidalLaw>(0.0003, 50.0, 0.0);  // 0.09 m/s
  auto presc_law = std::make_shared<SinusoidalLaw>(0.0005, 40.0, 1.0);
  for (int threads : {1, 2}) {
    DemSettings s = box();
    s.threads = threads;
    s.sort_interval = 2;
    s.max_initial_overlap = 2.0;  // a random cloud: its overlaps are accepted on purpose
    s.stop_outside_domain = false;  // and the beads it launches may leave the box (no side walls)
    s.domain_lo = {0, 0, -0.001};
    DemSolver dem(s, glass());
    dem.set_gravity(constant_gravity({0, 0, -9.81}));
    dem.set_prescribed_motion({presc_law, Eigen::Vector3d(1, 0, 1).normalized()});
    dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}).moving(floor_law, {0, 0, 1}));
    dem.add_wall(Wall({0, 0, 0.004}, {0, 0, -1}));
    dem.add_wall(Wall({0, 0, 0}, {1, 0, 0}).moving(floor_law, {0, 0, 1}));  // sliding side wall
    dem.add_wall(Wall({0.004, 0, 0}, {-1, 0, 0}));
    dem.add_wall(Wall({0, 0, 0}, {0, 1, 0}));
    dem.add_wall(Wall({0, 0.004, 0}, {0, -1, 0}));
    ParticleSet ps = random_cloud(300, 5);
    for (int i = 0; i < 300; i += 10) ps.kind[i] = std::uint8_t(ParticleKind::prescribed);
    std::mt19937 rng(1);
    std::normal_distribution<double> nd(0.0, 0.5);  // a dense granular gas, 0.5 m/s
    for (auto& v : ps.velocity) v = Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
    dem.initialise(ps);
    std::size_t total_pairs = 0, total_walls = 0;
    for (int block = 0; block < 8; ++block) {
      dem.run(threads == 1 ? 150 : 40);
      dem.copy_to(ps);
      std::size_t pairs = 0, walls = 0;
      for (std::size_t i = 0; i < ps.n_owned; ++i) {
        const bool pi = ps.kind[i] == std::uint8_t(ParticleKind::prescribed);
        for (std::size_t j = i + 1; j < ps.n_owned; ++j) {
          const bool pj = ps.kind[j] == std::uint8_t(ParticleKind::prescribed);
          if (!(pi && pj)) pairs += (ps.position[i] - ps.position[j]).norm() < ps.radius[i] + ps.radius[j];
        }
        if (pi) continue;
        const double r = ps.radius[i];
        const double fz = floor_law->at(dem.time()).displacement;
        for (double d : {ps.position[i].z() - fz, 0.004 - ps.position[i].z(), ps.position[i].x(), 0.004 - ps.position[i].x(),
                         ps.position[i].y(), 0.004 - ps.position[i].y()})
          walls += d < r && d > -r;
      }
      // The stats count contacts at the last force evaluation, i.e. at the current positions.
      EXPECT_EQ(dem.stats().pair_contacts, pairs) << "threads " << threads << " block " << block;
      EXPECT_EQ(dem.stats().wall_contacts, walls) << "threads " << threads << " block " << block;
      total_pairs += pairs, total_walls += walls;
    }
    EXPECT_GT(total_pairs, 50u);
    EXPECT_GT(total_walls, 20u);
    EXPECT_GT(dem.stats().rebuilds, 2);
    EXPECT_GT(dem.stats().sorts, 1);
  }
}

TEST(DemSolver, CopyOutKeepsTheParticleSetOrder) {
  DemSettings s = box();
  s.max_initial_overlap = 2.0;  // a random cloud: its overlaps are accepted on purpose
  DemSolver dem(s, glass());
  ParticleSet ps = random_cloud(200, 9);
  ps.kind[3] = std::uint8_t(ParticleKind::prescribed);  // mixed kinds reorder internally
  ps.kind[150] = std::uint8_t(ParticleKind::prescribed);
  dem.set_prescribed_motion({std::make_shared<StationaryLaw>(), {0, 0, 1}});
  const ParticleSet before = ps;
  dem.initialise(ps);
  dem.force_rebuild(true);
  dem.copy_to(ps);
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    EXPECT_EQ(ps.id[i], before.id[i]);
    EXPECT_EQ(ps.position[i], before.position[i]) << i;  // nothing has moved yet
  }
}

TEST(DemSolver, BoundedWallActsOnlyWithinItsRectangle) {
  DemSettings s = box();
  s.domain_lo = {-0.004, -0.004, -0.004};
  DemSolver dem(s, glass());
  dem.set_gravity(constant_gravity({0, 0, -9.81}));
  // A 2 mm x 2 mm plate around the origin.
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}).bounded({1, 0, 0}, -0.001, 0.001, -0.001, 0.001));
  ParticleSet ps;
  add_sphere(ps, {0.0, 0.0, kR + 1e-6}, kR, kRho);    // on the plate
  add_sphere(ps, {0.002, 0.0, kR + 1e-6}, kR, kRho);  // beside it: falls
  dem.initialise(ps);
  dem.run(20000);
  dem.copy_to(ps);
  EXPECT_NEAR(ps.position[0].z(), kR, 1e-5);
  EXPECT_LT(ps.position[1].z(), -0.001);
}
