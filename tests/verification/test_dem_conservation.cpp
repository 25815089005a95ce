// f. Energy conservation of an elastic, frictionless system (e = 1: no damping; mu = 0): the
// Hertz force derives from the potential U = 8/15 E* sqrt(R*) delta^{5/2} (Johnson 1985,
// eq. 4.23 integrated), and velocity Verlet is symplectic, so the total energy
// sum(1/2 m v^2 + 1/2 I w^2 - m g.x) + sum U shows no drift, only an O((dt/t_c)^2) wobble while
// contacts are open (Hairer, Lubich & Wanner 2006, "Geometric Numerical Integration", IX.8).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/kernels/effective_properties.hpp"
#include "components/particles/dem/scene.hpp"

using namespace vb;
using namespace vb::dem;

namespace {
constexpr double kR = 0.25e-3, kRho = 2500.0;
const Eigen::Vector3d kG(0, 0, -9.81);

double total_energy(const ParticleSet& ps, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double es) {
  double e = 0.0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    const double m = ps.mass[i], r = ps.radius[i];
    e += 0.5 * m * ps.velocity[i].squaredNorm() + 0.5 * 0.4 * m * r * r * ps.angular_velocity[i].squaredNorm() -
         m * kG.dot(ps.position[i]);
    for (int a = 0; a < 3; ++a) {  // the six box walls
      for (double d : {ps.position[i][a] - lo[a], hi[a] - ps.position[i][a]})
        if (d < r) e += 8.0 / 15.0 * es * std::sqrt(r) * std::pow(r - d, 2.5);
    }
    for (std::size_t j = i + 1; j < ps.n_owned; ++j) {
      const double ov = ps.radius[i] + ps.radius[j] - (ps.position[i] - ps.position[j]).norm();
      if (ov > 0.0) e += 8.0 / 15.0 * es * std::sqrt(effective_radius(r, ps.radius[j])) * std::pow(ov, 2.5);
    }
  }
  return e;
}
}  // namespace

TEST(DemVerification, ElasticFrictionlessSystemConservesEnergy) {
  Material m;
  m.restitution_normal = m.restitution_tangential = 1.0;
  m.friction = 0.0;
  MaterialTable mats;
  mats.add(m);
  const Eigen::Vector3d lo(0, 0, 0), hi(0.005, 0.005, 0.005);
  DemSettings set;
  set.dt = 1e-6;
  set.domain_lo = lo;
  set.domain_hi = hi;
  set.threads = 1;
  DemSolver dem(set, std::move(mats));
  dem.set_gravity(constant_gravity(kG));
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[a] = 1.0;
    dem.add_wall(Wall(lo, n));
    dem.add_wall(Wall(hi, -n));
  }
  // 343 spheres on a 7^3 lattice (spacing 0.7 mm) with random velocities of 0.2 m/s and spins.
  std::mt19937 rng(3);
  std::normal_distribution<double> nd(0.0, 1.0);
  ParticleSet ps;
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 7; ++i) {
        const Eigen::Vector3d v(nd(rng), nd(rng), nd(rng)), w(nd(rng), nd(rng), nd(rng));
        add_sphere(ps, {0.35e-3 + 0.7e-3 * i, 0.35e-3 + 0.7e-3 * j, 0.35e-3 + 0.7e-3 * k}, kR, kRho,
                   0.2 * v.normalized(), 100.0 * w);
      }
  const double es = effective_young(1e6, 0.22, 1e6, 0.22);
  const double e0 = total_energy(ps, lo, hi, es);
  dem.initialise(ps, 0.0);
  double worst = 0.0;
  long contact_steps = 0;
  for (int block = 0; block < 30; ++block) {
    for (int s = 0; s < 1000; ++s) {
      dem.step();
      contact_steps += long(dem.stats().pair_contacts + dem.stats().wall_contacts);
    }
    dem.copy_to(ps);
    worst = std::max(worst, std::abs(total_energy(ps, lo, hi, es) - e0) / e0);
  }
  // A 0.2 m/s contact lasts ~180 steps: the number of collisions is about contact_steps / 180.
  const double collisions = double(contact_steps) / 180.0;
  std::printf("[ figures  ] %zu spheres, 30000 steps, ~%.0f collisions: max |dE|/E = %.2e\n", ps.n_owned,
              collisions, worst);
  EXPECT_GT(collisions, 1000.0);
  EXPECT_LT(worst, 1e-5);  // measured 9e-7
}
