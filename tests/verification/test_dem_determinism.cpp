// h. Determinism and history transfer; i. checkpoint/restart. Pattern of MFiX-Exa's restart
// tests: run to the middle, restart, compare with the uninterrupted run.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/scene.hpp"
#include "framework/core/errors.hpp"
#include "framework/core/state_archive.hpp"

using namespace vb;
using namespace vb::dem;

namespace {
constexpr double kR = 0.25e-3, kRho = 2500.0;
const Eigen::Vector3d kLo(0, 0, 0), kHi(0.006, 0.003, 0.01);

// A vibrated, frictional bed of 564 spheres: floor and side walls move (Method 4) at 25 Hz;
// with A = 1 mm (Gamma = 2.5) the bed takes off and collides, with A = 0.2 mm (Gamma = 0.5) it
// stays a dense packing of enduring, sheared contacts.
struct Bed {
  DemSettings settings;
  ParticleSet particles;
  double amplitude = 0.001;
};

Bed make_bed(int threads) {
  Bed b;
  b.settings.dt = 2e-6;
  b.settings.domain_lo = kLo - Eigen::Vector3d(0, 0, 0.002);
  b.settings.domain_hi = kHi;
  b.settings.threads = threads;
  b.settings.sort_interval = 3;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> j(-0.03 * kR, 0.03 * kR), v(-0.02, 0.02);
  // Square layers (spacing 1.05 d) stacked into each other's hollows (layer spacing 0.7 d, where
  // touching would be 0.67 d): each sphere rests on four below.
  const double gap = 2.1 * kR;
  for (int k = 0; k < 12; ++k) {
    const double off = (k % 2) * 0.5 * gap;
    for (int y = 0; y < 5 - k % 2; ++y)
      for (int x = 0; x < 11 - k % 2; ++x)
        add_sphere(b.particles, {(x + 0.6) * gap + off + j(rng), (y + 0.6) * gap + off + j(rng), kR + 1.4 * kR * k + j(rng)},
                   kR, kRho, {v(rng), v(rng), v(rng)});
  }
  return b;
}

std::unique_ptr<DemSolver> make_solver(const Bed& b) {
  MaterialTable t;
  t.add(Material{});
  auto dem = std::make_unique<DemSolver>(b.settings, std::move(t));
  auto law = std::make_shared<SinusoidalLaw>(b.amplitude, 25.0, 0.0);
  dem->add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor").moving(law, {0, 0, 1}));
  add_side_walls(*dem, kLo, kHi, law);
  return dem;
}

std::vector<Eigen::Vector3d> positions(const DemSolver& dem, ParticleSet ps) {
  dem.copy_to(ps);
  return ps.position;
}

double max_difference(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}
}  // namespace

TEST(DemVerification, TwoThreadRunsAreBitwiseIdentical) {
  const Bed bed = make_bed(2);
  std::vector<Eigen::Vector3d> result[2];
  for (int run = 0; run < 2; ++run) {
    auto dem = make_solver(bed);
    dem->initialise(bed.particles);
    dem->run(1000);
    ASSERT_GT(dem->stats().rebuilds, 3);
    ASSERT_GT(dem->stats().pair_contacts, 100u);
    result[run] = positions(*dem, bed.particles);
  }
  for (std::size_t i = 0; i < result[0].size(); ++i) ASSERT_EQ(result[0][i], result[1][i]) << i;
}

// In the dense bed (Gamma = 0.5), after 6000 steps of enduring, sheared contacts:
// a forced rebuild without sort leaves every sum in the same order (the contacts' order within a
// row and the row order do not depend on the candidate set): bitwise identical with one thread.
// A forced sort renumbers the particles, which changes the order of the floating-point sums of
// three or more terms, so that run agrees with the reference to round-off amplified by the
// bed's dynamics; the tolerance is 1e-12 m after 500 steps (measured: 1e-18 m), six orders of
// magnitude below the difference when the tangential history is dropped (measured: 2.5e-6 m).
TEST(DemVerification, ContactHistorySurvivesRebuildAndSort) {
  Bed bed = make_bed(1);
  bed.amplitude = 0.0002;
  bed.settings.sort_interval = 0;  // sorted once at set-up: the forced sort below does permute
  auto reference = make_solver(bed), rebuilt = make_solver(bed), sorted = make_solver(bed), lost = make_solver(bed);
  for (auto* d : {&reference, &rebuilt, &sorted, &lost}) {
    (*d)->initialise(bed.particles);
    (*d)->run(6000);  // a settled bed: contacts with built-up tangential springs
  }
  rebuilt->force_rebuild(false);
  sorted->force_rebuild(true);
  lost->clear_contact_history();
  for (auto* d : {&reference, &rebuilt, &sorted, &lost}) (*d)->run(500);
  const auto ref = positions(*reference, bed.particles);
  const double d_rebuilt = max_difference(ref, positions(*rebuilt, bed.particles));
  const double d_sorted = max_difference(ref, positions(*sorted, bed.particles));
  const double d_lost = max_difference(ref, positions(*lost, bed.particles));
  std::printf("[ figures  ] %zu contacts; after 500 steps: rebuild %.3e m, rebuild+sort %.3e m, history dropped "
              "%.3e m\n",
              reference->stats().pair_contacts, d_rebuilt, d_sorted, d_lost);
  EXPECT_EQ(d_rebuilt, 0.0);
  EXPECT_LT(d_sorted, 1e-12);
  EXPECT_GT(d_lost, 1e3 * 1e-12);
}

TEST(DemVerification, SaveLoadContinuesBitwise) {
  for (int threads : {1, 2}) {
    const Bed bed = make_bed(threads);
    auto a = make_solver(bed);
    a->initialise(bed.particles);
    a->run(600);
    StateArchive archive;
    a->save_state(archive);
    a->run(600);
    auto b = make_solver(bed);
    b->load_state(archive);
    EXPECT_EQ(b->time(), 600 * bed.settings.dt);
    b->run(600);
    const auto pa = positions(*a, bed.particles), pb = positions(*b, bed.particles);
    for (std::size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]) << "threads " << threads << " particle " << i;
    ParticleSet va = bed.particles, vb = bed.particles;
    a->copy_to(va);
    b->copy_to(vb);
    for (std::size_t i = 0; i < va.n_owned; ++i) {
      ASSERT_EQ(va.velocity[i], vb.velocity[i]);
      ASSERT_EQ(va.angular_velocity[i], vb.angular_velocity[i]);
      ASSERT_EQ(va.force[i], vb.force[i]);
    }
    EXPECT_EQ(a->stats().rebuilds, b->stats().rebuilds);
  }
}

// The SIMD contact kernel exists for several widths (chosen at run time, pair_batch.hpp); each
// lane performs the same IEEE operations in the same order, so every variant this CPU can run
// gives bitwise the trajectories of the 2-lane one.
TEST(DemVerification, SimdVariantsAreBitwiseIdentical) {
  std::vector<Eigen::Vector3d> reference;
  for (const char* isa : {"sse2", "avx2", "avx512"}) {
    Bed bed = make_bed(1);
    bed.settings.simd = isa;
    std::unique_ptr<DemSolver> dem;
    try {
      dem = make_solver(bed);
    } catch (const ConfigError&) {
      std::printf("[ figures  ] simd %s: not supported by this CPU, skipped\n", isa);
      continue;
    }
    dem->initialise(bed.particles);
    dem->run(800);
    const auto p = positions(*dem, bed.particles);
    std::printf("[ figures  ] simd %s (%s): %zu contacts\n", isa, dem->simd_isa().c_str(), dem->stats().pair_contacts);
    if (reference.empty()) {
      reference = p;
      continue;
    }
    for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(p[i], reference[i]) << isa << " particle " << i;
  }
}
