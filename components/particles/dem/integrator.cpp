#include "components/particles/dem/integrator.hpp"

#include "components/particles/dem/kernels/vec3.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <vector>

namespace vb::dem {

namespace {
// Runs body(i) for i in [lo, hi) on `threads` threads (static schedule), folding the results
// with `fold`; with one thread no OpenMP region is opened (a team costs microseconds per call,
// which dominates small scenes).
template <class Acc, class Body, class Fold>
Acc for_each_particle(std::ptrdiff_t lo, std::ptrdiff_t hi, int threads, Acc init, Body body, Fold fold) {
  if (threads <= 1) {
    Acc acc = init;
    for (std::ptrdiff_t i = lo; i < hi; ++i) acc = fold(acc, body(i));
    return acc;
  }
  std::vector<Acc> part(threads, init);
#pragma omp parallel num_threads(threads)
  {
    Acc acc = init;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = lo; i < hi; ++i) acc = fold(acc, body(i));
    part[omp_get_thread_num()] = acc;
  }
  Acc acc = init;
  for (const Acc& p : part) acc = fold(acc, p);  // in thread order: deterministic
  return acc;
}
}  // namespace

namespace {
struct Box {
  double lo[3], hi[3], bad;  // bad: 0, or NaN once anything was not finite
  double far[2];             // the two largest squared distances from the centre, far[0] >= far[1]
};
// The two largest of {a0, a1, b0, b1} given a0 >= a1 and b0 >= b1 (exact: the fold's order
// cannot change them).
VB_DEM_INLINE void top_two(double a0, double a1, double b0, double b1, double out[2]) {
  const bool a_first = a0 > b0;
  out[0] = a_first ? a0 : b0;
  const double other = a_first ? b0 : a0, next = a_first ? a1 : b1;
  out[1] = other > next ? other : next;
}
VB_DEM_INLINE Box merge(const Box& a, const Box& b) {
  Box r;
  for (int c = 0; c < 3; ++c) r.lo[c] = a.lo[c] < b.lo[c] ? a.lo[c] : b.lo[c], r.hi[c] = a.hi[c] > b.hi[c] ? a.hi[c] : b.hi[c];
  r.bad = a.bad + b.bad;
  top_two(a.far[0], a.far[1], b.far[0], b.far[1], r.far);
  return r;
}

template <bool WholeStep, bool External>
Box kick_drift(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt, const Eigen::Vector3d& g,
               const PrescribedState& ps, const Eigen::Vector3d& centre, std::ptrdiff_t lo, std::ptrdiff_t hi,
               int threads) {
  const double cx = centre.x(), cy = centre.y(), cz = centre.z();
  const double h = 0.5 * dt;
  PosRad* pos = s.pos.data();
  VelSpin* vel = s.vel.data();
  ForceTorque* ft = s.ft.data();
  const double* mass = s.mass.data();
  const double* ii = s.inv_inertia.data();
  const Eigen::Vector3d* ext = s.external.data();
  const Eigen::Vector3d* ref = built_at.data();
  const double gx = g.x(), gy = g.y(), gz = g.z();
  const Box empty{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}, 0.0, {0.0, 0.0}};
  const std::ptrdiff_t n_free = std::ptrdiff_t(s.n_free);
  const Eigen::Vector3d pd = ps.displacement * ps.axis, pu = ps.velocity * ps.axis;
  const Eigen::Vector3d* pref = s.reference.data();
  const std::uint8_t* ghost = s.ghost.empty() ? nullptr : s.ghost.data();
  return for_each_particle(
      lo, hi, threads, empty,
      [=](std::ptrdiff_t i) {
        PosRad& p = pos[i];
        VelSpin& v = vel[i];
        if (i >= n_free) {  // prescribed (they follow the free ones): exactly their law
          p.x = pref[i].x() + pd.x(), p.y = pref[i].y() + pd.y(), p.z = pref[i].z() + pd.z();
          v.vx = pu.x(), v.vy = pu.y(), v.vz = pu.z();
          v.wx = 0.0, v.wy = 0.0, v.wz = 0.0;
          return empty;
        }
        if (ghost && ghost[i]) return empty;  // another rank's: its state arrives after the sweep
        ForceTorque& f = ft[i];
        const double a = h * v.inv_mass, b = h * ii[i];
        const double kx = a * f.fx, ky = a * f.fy, kz = a * f.fz;
        const double lx = b * f.tx, ly = b * f.ty, lz = b * f.tz;
        if constexpr (WholeStep) {
          v.vx += kx, v.vy += ky, v.vz += kz;
          v.wx += lx, v.wy += ly, v.wz += lz;
        } else {
          v.vx = (v.vx + kx) + kx, v.vy = (v.vy + ky) + ky, v.vz = (v.vz + kz) + kz;
          v.wx = (v.wx + lx) + lx, v.wy = (v.wy + ly) + ly, v.wz = (v.wz + lz) + lz;
        }
        p.x += dt * v.vx, p.y += dt * v.vy, p.z += dt * v.vz;
        const double dx = p.x - ref[i].x(), dy = p.y - ref[i].y(), dz = p.z - ref[i].z();
        const double m = mass[i];
        if constexpr (External) {
          f.fx = m * gx + ext[i].x(), f.fy = m * gy + ext[i].y(), f.fz = m * gz + ext[i].z();
        } else {
          f.fx = m * gx, f.fy = m * gy, f.fz = m * gz;
        }
        f.tx = 0.0, f.ty = 0.0, f.tz = 0.0;
        const double ex = dx - cx, ey = dy - cy, ez = dz - cz;
        // 0 * x is 0 for finite x and NaN for NaN/Inf (the kicks carry the old forces).
        return Box{{dx, dy, dz}, {dx, dy, dz}, 0.0 * (p.x + p.y + p.z + v.vx + v.vy + v.vz + v.wx + v.wy + v.wz),
                   {ex * ex + ey * ey + ez * ez, 0.0}};
      },
      merge);
}
}  // namespace

namespace {
Box sweep(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt, const Eigen::Vector3d& g,
          bool whole_step, const PrescribedState& p, const Eigen::Vector3d& c, std::ptrdiff_t lo, std::ptrdiff_t hi,
          int threads) {
  if (s.has_external)
    return whole_step ? kick_drift<true, true>(s, built_at, dt, g, p, c, lo, hi, threads)
                      : kick_drift<false, true>(s, built_at, dt, g, p, c, lo, hi, threads);
  return whole_step ? kick_drift<true, false>(s, built_at, dt, g, p, c, lo, hi, threads)
                    : kick_drift<false, false>(s, built_at, dt, g, p, c, lo, hi, threads);
}

DisplacementBox to_box(const Box& b) {
  DisplacementBox r;
  for (int c = 0; c < 3; ++c) r.lo[c] = b.lo[c], r.hi[c] = b.hi[c];
  r.reach[0] = std::sqrt(b.far[0]), r.reach[1] = std::sqrt(b.far[1]);
  r.finite = b.bad == 0.0;
  return r;
}
}  // namespace

DisplacementBox verlet_step(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt,
                            const Eigen::Vector3d& g, bool whole_step, const PrescribedState& prescribed,
                            const Eigen::Vector3d& centre, int threads) {
  const std::ptrdiff_t n = std::ptrdiff_t(s.size());
  DisplacementBox r = to_box(sweep(s, built_at, dt, g, whole_step, prescribed, centre, 0, n, threads));
  if (s.n_free == 0)
    for (int c = 0; c < 3; ++c) r.lo[c] = r.hi[c] = 0.0;
  return r;
}

DisplacementBox verlet_step_block(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt,
                                  const Eigen::Vector3d& g, bool whole_step, const PrescribedState& prescribed,
                                  const Eigen::Vector3d& centre, int t, int threads) {
  const std::ptrdiff_t n = std::ptrdiff_t(s.size());
  const std::ptrdiff_t lo = n * t / threads, hi = n * (t + 1) / threads;
  return to_box(sweep(s, built_at, dt, g, whole_step, prescribed, centre, lo, hi, 1));
}

DisplacementBox merge_boxes(const std::vector<DisplacementBox>& parts) {
  DisplacementBox r;
  for (int c = 0; c < 3; ++c) r.lo[c] = INFINITY, r.hi[c] = -INFINITY;
  for (const DisplacementBox& p : parts) {
    for (int c = 0; c < 3; ++c) r.lo[c] = std::min(r.lo[c], p.lo[c]), r.hi[c] = std::max(r.hi[c], p.hi[c]);
    double top[2];
    top_two(r.reach[0], r.reach[1], p.reach[0], p.reach[1], top);
    r.reach[0] = top[0], r.reach[1] = top[1];
    r.finite = r.finite && p.finite;
  }
  for (int c = 0; c < 3; ++c)
    if (!(r.lo[c] <= r.hi[c])) r.lo[c] = r.hi[c] = 0.0;  // no free particle
  return r;
}

DisplacementBox displacement_box(const ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at,
                                 const Eigen::Vector3d& centre) {
  Box b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}, 0.0, {0.0, 0.0}};
  for (std::size_t i = 0; i < s.n_free; ++i) {
    if (!s.ghost.empty() && s.ghost[i]) continue;
    // The sweep's arithmetic (kick_drift), so a loaded state gives the box its last step gave.
    const PosRad& p = s.pos[i];
    const double dx = p.x - built_at[i].x(), dy = p.y - built_at[i].y(), dz = p.z - built_at[i].z();
    const double ex = dx - centre.x(), ey = dy - centre.y(), ez = dz - centre.z();
    b = merge(b, Box{{dx, dy, dz}, {dx, dy, dz}, 0.0, {ex * ex + ey * ey + ez * ez, 0.0}});
  }
  DisplacementBox r = to_box(b);
  for (int c = 0; c < 3; ++c)
    if (!(r.lo[c] <= r.hi[c])) r.lo[c] = r.hi[c] = 0.0;
  return r;
}

void finish_half_kick(ParticleStore& s, double dt, int threads) {
  const double h = 0.5 * dt;
  VelSpin* vel = s.vel.data();
  const ForceTorque* ft = s.ft.data();
  const double* ii = s.inv_inertia.data();
  for_each_particle(
      0, std::ptrdiff_t(s.n_free), threads, 0.0,
      [=](std::ptrdiff_t i) {
        VelSpin& v = vel[i];
        const ForceTorque& f = ft[i];
        const double a = h * v.inv_mass, b = h * ii[i];
        v.vx += a * f.fx, v.vy += a * f.fy, v.vz += a * f.fz;
        v.wx += b * f.tx, v.wy += b * f.ty, v.wz += b * f.tz;
        return 0.0;
      },
      [](double a, double) { return a; });
}

void limit_drift_speeds(ParticleStore& s, double dt, double max_speed, bool whole_step) {
  const double h = 0.5 * dt;
  const double kicks = whole_step ? 1.0 : 2.0;
  for (std::size_t i = 0; i < s.n_free; ++i) {
    VelSpin& v = s.vel[i];
    const ForceTorque& f = s.ft[i];
    const double a = kicks * h * v.inv_mass;
    const double ux = v.vx + a * f.fx, uy = v.vy + a * f.fy, uz = v.vz + a * f.fz;  // the drift velocity
    const double speed = std::sqrt(ux * ux + uy * uy + uz * uz);
    if (speed > max_speed) {
      const double c = max_speed / speed;
      v.vx = c * ux - a * f.fx, v.vy = c * uy - a * f.fy, v.vz = c * uz - a * f.fz;
    }
  }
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
        const double m = s.mass[i];
        s.ft[i] = {m * g.x() + s.external[i].x(), m * g.y() + s.external[i].y(), m * g.z() + s.external[i].z(), 0, 0, 0};
        return 0.0;
      },
      [](double a, double) { return a; });
}

}  // namespace vb::dem
