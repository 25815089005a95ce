#include "components/particles/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <vector>

namespace vb::dem {

namespace {
// Runs body(i) for i in [lo, hi) on `threads` threads (static schedule), folding the results
// with `fold`; with one thread no OpenMP region is opened (a team costs microseconds per call,
// which dominates small scenes).
template <class Body, class Fold>
double for_each_particle(std::ptrdiff_t lo, std::ptrdiff_t hi, int threads, double init, Body body, Fold fold) {
  if (threads <= 1) {
    double acc = init;
    for (std::ptrdiff_t i = lo; i < hi; ++i) acc = fold(acc, body(i));
    return acc;
  }
  std::vector<double> part(threads, init);
#pragma omp parallel num_threads(threads)
  {
    double acc = init;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = lo; i < hi; ++i) acc = fold(acc, body(i));
    part[omp_get_thread_num()] = acc;
  }
  double acc = init;
  for (double p : part) acc = fold(acc, p);  // in thread order: deterministic
  return acc;
}
}  // namespace

double verlet_first_half(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt,
                         const Eigen::Vector3d& g, int threads) {
  const double h = 0.5 * dt;
  PosRad* pos = s.pos.data();
  VelSpin* vel = s.vel.data();
  ForceTorque* ft = s.ft.data();
  const double* im = s.inv_mass.data();
  const double* ii = s.inv_inertia.data();
  const Eigen::Vector3d* ext = s.external.data();
  const Eigen::Vector3d* ref = built_at.data();
  const double gx = g.x(), gy = g.y(), gz = g.z();
  return for_each_particle(
      0, std::ptrdiff_t(s.n_free), threads, 0.0,
      [=](std::ptrdiff_t i) {
        PosRad& p = pos[i];
        VelSpin& v = vel[i];
        ForceTorque& f = ft[i];
        const double a = h * im[i], b = h * ii[i];
        v.vx += a * f.fx, v.vy += a * f.fy, v.vz += a * f.fz;
        v.wx += b * f.tx, v.wy += b * f.ty, v.wz += b * f.tz;
        p.x += dt * v.vx, p.y += dt * v.vy, p.z += dt * v.vz;
        const double dx = p.x - ref[i].x(), dy = p.y - ref[i].y(), dz = p.z - ref[i].z();
        f.fx = v.mass * gx + ext[i].x(), f.fy = v.mass * gy + ext[i].y(), f.fz = v.mass * gz + ext[i].z();
        f.tx = 0.0, f.ty = 0.0, f.tz = 0.0;
        return dx * dx + dy * dy + dz * dz;
      },
      [](double a, double b) { return std::max(a, b); });
}

bool verlet_second_half(ParticleStore& s, double dt, int threads) {
  const double h = 0.5 * dt;
  const PosRad* pos = s.pos.data();
  VelSpin* vel = s.vel.data();
  const ForceTorque* ft = s.ft.data();
  const double* im = s.inv_mass.data();
  const double* ii = s.inv_inertia.data();
  // 0 * x is 0 for finite x and NaN for NaN/Inf: the sum stays 0 unless something is bad.
  const double sum = for_each_particle(
      0, std::ptrdiff_t(s.n_free), threads, 0.0,
      [=](std::ptrdiff_t i) {
        VelSpin& v = vel[i];
        const ForceTorque& f = ft[i];
        const double a = h * im[i], b = h * ii[i];
        v.vx += a * f.fx, v.vy += a * f.fy, v.vz += a * f.fz;
        v.wx += b * f.tx, v.wy += b * f.ty, v.wz += b * f.tz;
        return 0.0 * (f.fx + f.fy + f.fz + f.tx + f.ty + f.tz + pos[i].x + pos[i].y + pos[i].z + v.vx + v.vy + v.vz +
                      v.wx + v.wy + v.wz);
      },
      [](double a, double b) { return a + b; });
  return sum == 0.0;
}

void set_prescribed(ParticleStore& s, double displacement, double velocity, const Eigen::Vector3d& axis,
                    int threads) {
  const Eigen::Vector3d d = displacement * axis, u = velocity * axis;
  PosRad* pos = s.pos.data();
  VelSpin* vel = s.vel.data();
  const Eigen::Vector3d* ref = s.reference.data();
  for_each_particle(
      std::ptrdiff_t(s.n_free), std::ptrdiff_t(s.size()), threads, 0.0,
      [=](std::ptrdiff_t i) {
        PosRad& p = pos[i];
        VelSpin& v = vel[i];
        p.x = ref[i].x() + d.x(), p.y = ref[i].y() + d.y(), p.z = ref[i].z() + d.z();
        v.vx = u.x(), v.vy = u.y(), v.vz = u.z();
        v.wx = 0.0, v.wy = 0.0, v.wz = 0.0;
        return 0.0;
      },
      [](double a, double) { return a; });
}

void reset_forces(ParticleStore& s, const Eigen::Vector3d& g, int threads) {
  for_each_particle(
      0, std::ptrdiff_t(s.n_free), threads, 0.0,
      [&](std::ptrdiff_t i) {
        const double m = s.vel[i].mass;
        s.ft[i] = {m * g.x() + s.external[i].x(), m * g.y() + s.external[i].y(), m * g.z() + s.external[i].z(), 0, 0, 0};
        return 0.0;
      },
      [](double a, double) { return a; });
}

}  // namespace vb::dem
