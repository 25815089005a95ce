// g. Prescribed particles and moving walls in the contact, against the law itself and against
// forces computed by hand from Hertz theory (Johnson 1985, eq. 4.23) and the Tsuji-form damping
// (viscous_damping.hpp). docs/CASE.md traps: "prescribed motion that drifts" and "plate velocity in
// the contact".
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "components/particles/dem/damping_calibration.hpp"
#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/kernels/viscous_damping.hpp"
#include "components/particles/dem/scene.hpp"
#include "framework/core/errors.hpp"

using namespace vb;
using namespace vb::dem;

namespace {

constexpr double kR = 0.25e-3, kRho = 2500.0, kE = 1e6, kNu = 0.22;

DemSettings settings() {
  DemSettings s;
  s.dt = 1e-6;
  s.domain_lo = {-0.005, -0.005, -0.005};
  s.domain_hi = {0.005, 0.005, 0.01};
  s.threads = 1;
  s.max_initial_overlap = 0.2;  // the layers below are laid at 0.9 d on purpose (10 % overlaps)
  return s;
}

MaterialTable glass() {
  MaterialTable t;
  t.add(Material{});
  return t;
}

// A 4 x 4 layer of prescribed spheres, overlapping their neighbours (spacing 0.9 d), with free
// spheres dropped on top.
ParticleSet distributor_and_bed() {
  ParticleSet ps;
  const double s = 0.9 * 2 * kR;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      add_sphere(ps, {i * s, j * s, kR}, kR, kRho, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ParticleKind::prescribed);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) add_sphere(ps, {(i + 0.5) * s, (j + 0.5) * s, 2.6 * kR}, kR, kRho);
  return ps;
}

}  // namespace

TEST(DemVerification, PrescribedParticlesFollowTheirLawExactly) {
  auto law = std::make_shared<SinusoidalLaw>(0.0045, 5.0, 0.0);
  const Eigen::Vector3d axis(0, 0, 1);
  DemSolver dem(settings(), glass());
  dem.set_prescribed_motion({law, axis});
  dem.add_wall(Wall({0, 0, -0.004}, {0, 0, 1}, 0, "floor"));  // far below: the free ones land on the layer
  ParticleSet ps = distributor_and_bed();
  const ParticleSet start = ps;
  dem.initialise(ps, 0.0);
  // Prescribed-prescribed overlaps are never contacts: only the 9 free spheres' contacts count
  // (each rests on up to 4 prescribed ones).
  std::size_t max_contacts = 0, loaded = 0;
  for (int s = 0; s < 3000; ++s) {
    dem.step();
    dem.copy_to(ps);
    const Kinematics k = law->at(dem.time());
    for (std::size_t i = 0; i < 16; ++i) {
      // Bitwise: x = x0 + delta(t) axis (delta(0) = 0), v = delta'(t) axis, w = 0.
      const Eigen::Vector3d x = start.position[i] + k.displacement * axis;
      const Eigen::Vector3d v = k.velocity * axis;
      ASSERT_EQ(ps.position[i], x) << "prescribed " << i << " at step " << s;
      ASSERT_EQ(ps.velocity[i], v) << "prescribed " << i << " at step " << s;
      ASSERT_EQ(ps.angular_velocity[i].norm(), 0.0);
    }
    max_contacts = std::max(max_contacts, dem.stats().pair_contacts);
    if (dem.stats().pair_contacts > 0) ++loaded;
  }
  EXPECT_GT(loaded, 0u);                  // the free spheres did push on the layer
  EXPECT_LE(max_contacts, 9u * 4u + 12u);  // at most free-prescribed (4 each) + free-free (12)
  // Without free spheres nothing touches: the 24 overlapping prescribed pairs are skipped.
  ParticleSet only = start;
  only.n_owned = 16;
  for (auto* v : {&only.position, &only.velocity, &only.angular_velocity, &only.force, &only.torque}) v->resize(16);
  only.radius.resize(16), only.mass.resize(16), only.kind.resize(16), only.material.resize(16), only.id.resize(16);
  DemSolver alone(settings(), glass());
  alone.set_prescribed_motion({law, axis});
  alone.initialise(only, 0.0);
  alone.run(10);
  EXPECT_EQ(alone.stats().pair_contacts, 0u);
  EXPECT_EQ(alone.stats().pair_candidates, 0u);
}

TEST(DemVerification, PrescribedExcludedFromSearchBelowPlate) {
  auto law = std::make_shared<SinusoidalLaw>(0.0045, 5.0, 0.0);
  DemSettings set = settings();
  set.exclude_prescribed_from_search = true;
  set.separating_wall = 0;
  {
    DemSolver dem(set, glass());
    dem.set_prescribed_motion({law, {0, 0, 1}});
    dem.add_wall(Wall({0, 0, 2 * kR}, {0, 0, 1}, 0, "plate").moving(law, {0, 0, 1}));
    ParticleSet ps = distributor_and_bed();
    for (std::size_t i = 16; i < ps.n_owned; ++i) ps.position[i].z() = 3.0 * kR;  // rest on the plate
    dem.initialise(ps, 0.0);
    // Only the 12 free-free neighbour pairs of the 3 x 3 layer (spacing 0.9 d) are candidates
    // and contacts; the prescribed layer right under the plate is not searched.
    EXPECT_EQ(dem.stats().pair_candidates, 12u);
    EXPECT_EQ(dem.stats().pair_contacts, 12u);
    dem.run(100);
    EXPECT_GT(dem.stats().wall_contacts, 0u);      // the plate carries the free ones
  }
  {
    DemSolver dem(set, glass());  // a prescribed particle pokes through the plate: refused
    dem.set_prescribed_motion({law, {0, 0, 1}});
    dem.add_wall(Wall({0, 0, 1.5 * kR}, {0, 0, 1}, 0, "plate"));
    ParticleSet ps = distributor_and_bed();
    EXPECT_THROW(dem.initialise(ps, 0.0), ConfigError);
  }
}

// The damping must see the wall's own velocity (and a prescribed neighbour's): a sphere at rest
// overlapping a floor that moves up at V feels F_n = 4/3 E* sqrt(R delta) delta + gamma_n V.
// A side wall sliding at V past a sphere at rest pulls it along with F_t = gamma_t V.
TEST(DemVerification, WallAndPrescribedVelocitiesEnterContactDamping) {
  const double es = kE / (2.0 * (1.0 - kNu * kNu));            // particle on the same material
  const double gs = kE / (2.0 * (1.0 + kNu)) / (2.0 * (2.0 - kNu));
  const double bn = calibrated_damping_ratio(0.9), bt = damping_ratio_from_restitution(0.9);
  const double m = sphere_mass(kR, kRho), delta = 2e-6;
  auto gamma_n = [&](double r_eff, double m_eff) {
    return -2.0 * std::sqrt(5.0 / 6.0) * bn * std::sqrt(2.0 * es * std::sqrt(r_eff * delta) * m_eff);
  };
  auto gamma_t = [&](double r_eff, double m_eff) {
    return -2.0 * std::sqrt(5.0 / 6.0) * bt * std::sqrt(8.0 * gs * std::sqrt(r_eff * delta) * m_eff);
  };
  auto elastic = [&](double r_eff) { return 4.0 / 3.0 * es * std::sqrt(r_eff * delta) * delta; };
  auto law = std::make_shared<SinusoidalLaw>(0.001, 5.0, 0.0);  // V = 2 pi f A = 0.0314 m/s at t = 0
  const double v_wall = 2.0 * std::numbers::pi * 5.0 * 0.001;

  {  // floor moving up along its normal
    DemSolver dem(settings(), glass());
    dem.set_gravity(constant_gravity({0, 0, 0}));
    dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "plate").moving(law, {0, 0, 1}));
    ParticleSet ps;
    add_sphere(ps, {0, 0, kR - delta}, kR, kRho);
    dem.initialise(ps, 0.0);
    dem.copy_to(ps);
    const double expected = elastic(kR) + gamma_n(kR, m) * v_wall;
    EXPECT_NEAR(ps.force[0].z(), expected, 1e-12 * expected);
    EXPECT_GT(gamma_n(kR, m) * v_wall, 0.05 * expected);  // the damping part is not negligible
  }
  {  // side wall sliding along z past a sphere pressed against it
    DemSolver dem(settings(), glass());
    dem.set_gravity(constant_gravity({0, 0, 0}));
    dem.add_wall(Wall({0, 0, 0}, {1, 0, 0}, 0, "side").moving(law, {0, 0, 1}));
    ParticleSet ps;
    add_sphere(ps, {kR - delta, 0, 0}, kR, kRho);
    dem.initialise(ps, 0.0);
    dem.copy_to(ps);
    EXPECT_NEAR(ps.force[0].x(), elastic(kR), 1e-12 * elastic(kR));
    const double ft = gamma_t(kR, m) * v_wall;  // below mu F_n = 0.35 * 3.1e-5 N
    ASSERT_LT(ft, 0.35 * elastic(kR));
    EXPECT_NEAR(ps.force[0].z(), ft, 1e-12 * ft);
    // Its torque: T = -R n x F_t = -R (x x z) F_t = +R F_t y.
    EXPECT_NEAR(ps.torque[0].y(), kR * ft, 1e-12 * kR * ft);
  }
  {  // a prescribed sphere moving up into a free one at rest: m* = m (the driven one is infinitely heavy)
    DemSolver dem(settings(), glass());
    dem.set_gravity(constant_gravity({0, 0, 0}));
    dem.set_prescribed_motion({law, {0, 0, 1}});
    ParticleSet ps;
    add_sphere(ps, {0, 0, 0}, kR, kRho, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ParticleKind::prescribed);
    add_sphere(ps, {0, 0, 2 * kR - delta}, kR, kRho);
    dem.initialise(ps, 0.0);
    dem.copy_to(ps);
    const double expected = elastic(kR / 2) + gamma_n(kR / 2, m) * v_wall;
    EXPECT_NEAR(ps.force[1].z(), expected, 1e-12 * expected);
    EXPECT_EQ(ps.force[0].norm(), 0.0);  // prescribed: not accumulated
  }
}
