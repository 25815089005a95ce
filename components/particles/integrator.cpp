#include "components/particles/integrator.hpp"

#include <algorithm>
#include <cmath>

namespace vb::dem {

double verlet_first_half(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt,
                         const Eigen::Vector3d& g, int threads) {
  const double h = 0.5 * dt;
  const std::ptrdiff_t n = std::ptrdiff_t(s.n_free);
  PosRad* pos = s.pos.data();
  VelSpin* vel = s.vel.data();
  ForceTorque* ft = s.ft.data();
  const double* im = s.inv_mass.data();
  const double* ii = s.inv_inertia.data();
  const Eigen::Vector3d* ext = s.external.data();
  const Eigen::Vector3d* ref = built_at.data();
  double max_d2 = 0.0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : max_d2)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    PosRad& p = pos[i];
    VelSpin& v = vel[i];
    ForceTorque& f = ft[i];
    const double a = h * im[i], b = h * ii[i];
    v.vx += a * f.fx, v.vy += a * f.fy, v.vz += a * f.fz;
    v.wx += b * f.tx, v.wy += b * f.ty, v.wz += b * f.tz;
    p.x += dt * v.vx, p.y += dt * v.vy, p.z += dt * v.vz;
    const double dx = p.x - ref[i].x(), dy = p.y - ref[i].y(), dz = p.z - ref[i].z();
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
    f.fx = v.mass * g.x() + ext[i].x(), f.fy = v.mass * g.y() + ext[i].y(), f.fz = v.mass * g.z() + ext[i].z();
    f.tx = 0.0, f.ty = 0.0, f.tz = 0.0;
  }
  return max_d2;
}

bool verlet_second_half(ParticleStore& s, double dt, int threads) {
  const double h = 0.5 * dt;
  const std::ptrdiff_t n = std::ptrdiff_t(s.n_free);
  const PosRad* pos = s.pos.data();
  VelSpin* vel = s.vel.data();
  const ForceTorque* ft = s.ft.data();
  const double* im = s.inv_mass.data();
  const double* ii = s.inv_inertia.data();
  double sum = 0.0;  // NaN or Inf anywhere makes it non-finite
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : sum)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    VelSpin& v = vel[i];
    const ForceTorque& f = ft[i];
    const double a = h * im[i], b = h * ii[i];
    v.vx += a * f.fx, v.vy += a * f.fy, v.vz += a * f.fz;
    v.wx += b * f.tx, v.wy += b * f.ty, v.wz += b * f.tz;
    // 0 * x is 0 for finite x and NaN for NaN/Inf: the sum stays 0 unless something is bad.
    sum += 0.0 * (f.fx + f.fy + f.fz + f.tx + f.ty + f.tz + pos[i].x + pos[i].y + pos[i].z + v.vx + v.vy + v.vz);
  }
  return sum == 0.0;
}

void set_prescribed(ParticleStore& s, const Kinematics& k, const Eigen::Vector3d& axis, int threads) {
  const std::ptrdiff_t lo = std::ptrdiff_t(s.n_free), n = std::ptrdiff_t(s.size());
  const Eigen::Vector3d d = k.displacement * axis, u = k.velocity * axis;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::ptrdiff_t i = lo; i < n; ++i) {
    PosRad& p = s.pos[i];
    VelSpin& v = s.vel[i];
    p.x = s.reference[i].x() + d.x(), p.y = s.reference[i].y() + d.y(), p.z = s.reference[i].z() + d.z();
    v.vx = u.x(), v.vy = u.y(), v.vz = u.z();
    v.wx = 0.0, v.wy = 0.0, v.wz = 0.0;
  }
}

void reset_forces(ParticleStore& s, const Eigen::Vector3d& g, int threads) {
  const std::ptrdiff_t n = std::ptrdiff_t(s.n_free);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double m = s.vel[i].mass;
    s.ft[i] = {m * g.x() + s.external[i].x(), m * g.y() + s.external[i].y(), m * g.z() + s.external[i].z(), 0, 0, 0};
  }
}

}  // namespace vb::dem
