// Verification of the moving walls against independent references:
//  d. one particle bouncing on a vibrating plate against the impact map of a point mass with a
//     coefficient of restitution (Holmes 1982, J. Sound Vib. 84:173; Luck & Mehta 1993,
//     Phys. Rev. E 48:3988), with exact parabola/plate intersections found by root finding;
//  e. frame equivalence: a bed shaken in the lab frame (floor and side walls moving) against the
//     same bed at rest in the shaker's frame with gravity g - delta''(t); Method-3-like walls
//     (only the floor moves) then differ.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/kernels/effective_properties.hpp"
#include "components/particles/dem/kernels/time_scales.hpp"
#include "components/particles/dem/scene.hpp"
#include "framework/core/state_archive.hpp"

using namespace vb;
using namespace vb::dem;

namespace {

constexpr double kR = 0.25e-3, kRho = 2500.0;

// Impact map of a point mass bouncing on a plate s(t) = A sin(omega t): between impacts the
// particle's bottom follows a parabola; the next impact is the first root of
// z(t) - s(t) = 0 after the last one, bracketed on a fine grid and refined by bisection; at an
// impact the relative velocity reverses with the factor e: v+ = s' - e (v- - s').
std::vector<double> impact_map_times(double t_start, double z0, double v0, double a, double omega, double g, double e,
                                     int count) {
  std::vector<double> times;
  double t0 = t_start, z = z0, v = v0;
  for (int k = 0; k < count; ++k) {
    auto gap = [&](double t) { return z + v * (t - t0) - 0.5 * g * (t - t0) * (t - t0) - a * std::sin(omega * t); };
    const double h = 1e-6;
    double lo = t0 + 1e-9, hi = lo + h;
    while (gap(hi) > 0.0) lo = hi, hi += h;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (gap(mid) > 0.0 ? lo : hi) = mid;
    }
    const double ti = 0.5 * (lo + hi);
    const double vs = a * omega * std::cos(omega * ti);
    const double vi = v - g * (ti - t0);
    times.push_back(ti);
    z = a * std::sin(omega * ti);
    v = vs - e * (vi - vs);
    t0 = ti;
  }
  return times;
}

}  // namespace

// d. e = 0.5 at Gamma = 1.3 and f = 10 Hz, where the period-1 orbit is stable (Holmes 1982:
// Gamma^2 < (pi (1-e)/(1+e))^2 + (2 (1+e^2)/(1+e)^2)^2, here Gamma < 1.53), so the comparison
// is not swamped by sensitive dependence; the run starts 5 % off the orbit to follow a transient.
// Tolerance: the first impact has seen no contact yet and must agree to 2 dt (wall motion at each
// step's own time). Later ones differ because the map's impacts are instantaneous while a DEM
// contact lasts t_c (Hertz, 163 us here), during which the plate moves and accelerates; with a
// stable orbit these differences stay of order t_c: the tolerance is 1.5 t_c (measured: at most
// 0.96 t_c).
TEST(DemVerification, BouncingOnVibratingPlateFollowsImpactMap) {
  const double f = 10.0, omega = 2.0 * std::numbers::pi * f, g = 9.81, e = 0.5, gamma = 1.3;
  const double a = gamma * g / (omega * omega);
  MaterialTable mats;
  Material glass;  // the paper's glass, with e = 0.5
  glass.restitution_normal = e;
  mats.add(glass);
  DemSettings set;
  set.dt = 1e-6;
  set.domain_lo = {-0.002, -0.002, -0.01};
  set.domain_hi = {0.002, 0.002, 0.05};
  set.threads = 1;
  DemSolver dem(set, std::move(mats));
  auto plate = std::make_shared<SinusoidalLaw>(a, f, 0.0);
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "plate").moving(plate, {0, 0, 1}));
  dem.set_gravity(constant_gravity({0, 0, -g}));
  // Start just after an impact near the period-1 orbit: phase cos(phi) = pi (1-e) / ((1+e) Gamma),
  // take-off speed g T / 2 (T = 1/f), here 5 % slower.
  const double phi = std::acos(std::numbers::pi * (1.0 - e) / ((1.0 + e) * gamma));
  const double t0 = phi / omega, z0 = a * std::sin(phi), v0 = 0.95 * 0.5 * g / f;
  ParticleSet ps;
  add_sphere(ps, {0, 0, kR + z0}, kR, kRho, {0, 0, v0});
  dem.initialise(ps, t0);

  const int impacts = 8;
  const std::vector<double> ref = impact_map_times(t0, z0, v0, a, omega, g, e, impacts);
  std::vector<double> dem_times;
  bool in_contact = false;
  while (int(dem_times.size()) < impacts && dem.time() < t0 + 2.0) {
    dem.step();
    const bool c = dem.stats().wall_contacts > 0;
    if (c && !in_contact) dem_times.push_back(dem.time());  // first touch, as in the map
    in_contact = c;
  }
  ASSERT_EQ(int(dem_times.size()), impacts);
  // Relative impact speed on the orbit: v- - s' = -(g T/2 + s'(phi)).
  const double v_impact = 0.5 * g / f + a * omega * std::cos(phi);
  const double m = sphere_mass(kR, kRho);
  const double tc = hertz_contact_duration(m, kR, effective_young(1e6, 0.22, 1e6, 0.22), v_impact);
  for (int k = 0; k < impacts; ++k) {
    std::printf("[ figures  ] impact %d: map %.6f s, DEM %.6f s, diff %+.1f us (t_c = %.0f us)\n", k, ref[k],
                dem_times[k], 1e6 * (dem_times[k] - ref[k]), 1e6 * tc);
    EXPECT_NEAR(dem_times[k], ref[k], k == 0 ? 2.0 * set.dt : 1.5 * tc) << "impact " << k;
  }
}

namespace {

struct FrameBed {
  ParticleSet particles;  // container for copy_to
  StateArchive state;     // settled, at rest, lists just rebuilt
  double t_start = 0.0;
  Eigen::Vector3d lo, hi;
};

DemSettings bed_settings(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double dt) {
  DemSettings s;
  s.dt = dt;
  s.domain_lo = lo - Eigen::Vector3d(0, 0, 0.005);
  s.domain_hi = hi;
  s.threads = 1;
  return s;
}

MaterialTable glass_table() {
  MaterialTable t;
  t.add(Material{});
  return t;
}

// Paper spheres poured from a jittered lattice onto a fixed floor and settled with friction and
// strong damping (e = 0.3); the state, tangential springs included, is kept as a checkpoint.
FrameBed settled_bed(int nx, int ny, int nz, double dt, double settle_time) {
  const double d = 2.0 * kR, gap = 1.05 * d;
  FrameBed bed;
  bed.lo = {0, 0, 0};
  bed.hi = {nx * gap, ny * gap, 0.02};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.02 * d, 0.02 * d);
  ParticleSet ps;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        add_sphere(ps, {(i + 0.5) * gap + jitter(rng), (j + 0.5) * gap + jitter(rng), (k + 0.5) * gap + kR}, kR, kRho);
  MaterialTable settle;
  Material m;
  m.restitution_normal = m.restitution_tangential = 0.3;
  settle.add(m);
  DemSolver dem(bed_settings(bed.lo, bed.hi, dt), std::move(settle));
  dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor"));
  add_side_walls(dem, bed.lo, bed.hi);
  dem.initialise(ps, 0.0);
  dem.run(std::lround(settle_time / dt));
  dem.force_rebuild(false);  // the shaking runs rebuild at load with the walls of this moment
  dem.save_state(bed.state);
  dem.copy_to(ps);
  double vmax = 0.0;
  for (const auto& v : ps.velocity) vmax = std::max(vmax, v.norm());
  std::printf("[ figures  ] settled %zu particles: max speed %.3e m/s\n", ps.n_owned, vmax);
  bed.particles = ps;
  bed.t_start = dem.time();
  return bed;
}

enum class Frame { lab_method4, moving, lab_method3 };

// One vibration period from the settled state. The shaker is delta(t) = A cos(omega (t - t0)),
// so at t0 the floor is at rest; in the lab the floor plane is placed at -A, so that it passes
// through z = 0 at t0 like the fixed floor of the settled state. Returns the positions relative
// to the floor and the velocities relative to the shaker.
std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> shake(const FrameBed& bed, Frame frame,
                                                                             double a, double f, double dt) {
  const double omega = 2.0 * std::numbers::pi * f;
  auto law = std::make_shared<SinusoidalLaw>(a, f, 0.5 * std::numbers::pi - omega * bed.t_start);
  DemSolver dem(bed_settings(bed.lo, bed.hi, dt), glass_table());
  if (frame == Frame::moving) {
    dem.add_wall(Wall({0, 0, 0}, {0, 0, 1}, 0, "floor"));
    add_side_walls(dem, bed.lo, bed.hi);
    dem.set_gravity(moving_frame_gravity({0, 0, -9.81}, law, {0, 0, 1}));
  } else {
    dem.add_wall(Wall({0, 0, -a}, {0, 0, 1}, 0, "floor").moving(law, {0, 0, 1}));
    add_side_walls(dem, bed.lo, bed.hi, frame == Frame::lab_method4 ? law : nullptr);
    dem.set_gravity(constant_gravity({0, 0, -9.81}));
  }
  dem.load_state(bed.state);
  dem.recompute_forces();  // the settled forces knew nothing of the shaker's frame
  dem.run(std::lround(1.0 / (f * dt)));
  ParticleSet ps = bed.particles;
  dem.copy_to(ps);
  if (frame != Frame::moving) {
    const Kinematics k = law->at(dem.time());
    for (std::size_t i = 0; i < ps.n_owned; ++i) {
      ps.position[i].z() -= k.displacement - a;
      ps.velocity[i].z() -= k.velocity;
    }
  }
  return {ps.position, ps.velocity};
}

double max_difference(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}

}  // namespace

// e. Frame equivalence at the paper's Gamma = A omega^2 / g = 0.45 (A = 4.5 mm at 5 Hz), here at
// 20 Hz to keep one period short. Lab frame, Method 4: floor and side walls move with the
// shaker; shaker frame: walls fixed, gravity g - delta''(t). Both runs start from one settled
// checkpoint. The two are the same equations; the discrete runs differ only by velocity Verlet's
// O(dt^2) representation of the shaker's motion (about A (omega dt)^2 / 12 = 1e-11 m here) and by
// round-off, which the bed's contact network then amplifies (stick-slip events are sensitive).
// Tolerance: 1e-6 m = d/500 on positions relative to the floor (measured: 6e-8 m) and 1e-3 m/s on
// velocities relative to the shaker. Method 3 (side walls fixed) drags the bed along the walls
// and must differ by more than 100 times the tolerance (measured: 4e-4 m).
TEST(DemVerification, FrameEquivalenceMovingWallsVersusMovingFrame) {
  const double f = 20.0, omega = 2.0 * std::numbers::pi * f, gamma = 0.45, dt = 5e-6;
  const double a = gamma * 9.81 / (omega * omega);
  const FrameBed bed = settled_bed(8, 4, 10, dt, 0.05);
  const auto lab = shake(bed, Frame::lab_method4, a, f, dt);
  const auto mov = shake(bed, Frame::moving, a, f, dt);
  const auto m3 = shake(bed, Frame::lab_method3, a, f, dt);
  const double dx4 = max_difference(lab.first, mov.first), dv4 = max_difference(lab.second, mov.second);
  const double dx3 = max_difference(m3.first, mov.first), dv3 = max_difference(m3.second, mov.second);
  std::printf("[ figures  ] one period at Gamma %.2f: |x_lab4 - x_moving| = %.3e m, |v| %.3e m/s; "
              "|x_lab3 - x_moving| = %.3e m, |v| %.3e m/s\n",
              gamma, dx4, dv4, dx3, dv3);
  EXPECT_LT(dx4, 1e-6);
  EXPECT_LT(dv4, 1e-3);
  EXPECT_GT(dx3, 100 * 1e-6);
  EXPECT_GT(dv3, 10 * 1e-3);
}
