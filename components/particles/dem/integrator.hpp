#pragma once
// Velocity Verlet for translation and rotation (spheres: the inertia tensor is isotropic, so
// the angular velocity obeys I dw/dt = T exactly as the velocity obeys m dv/dt = F):
//   first half:  v += dt/2 F(t)/m;  x += dt v;  w += dt/2 T(t)/I     (then F(t+dt) is computed)
//   second half: v += dt/2 F(t+dt)/m;  w += dt/2 T(t+dt)/I
// As in LAMMPS/LIGGGHTS the contacts see positions at t + dt and the half-step velocities
// v(t + dt/2): the tangential history then integrates the sliding velocity by the midpoint rule
// (second order), while the velocity-dependent damping is first order in dt (the realised
// restitution at dt = 1e-6 differs from the target by 1e-4, see test_dem_impacts.cpp).
// Walls and prescribed particles enter the contacts at the same time levels: position at t + dt,
// velocity at t + dt/2 (both from their law at those exact times). Mixing levels (wall velocity
// at t + dt against particle velocity at t + dt/2) would give a wall accelerating at a the false
// relative velocity a dt/2 in the lab frame that the shaker's frame does not have; with matched
// levels the two frames agree to O(dt^2). Prescribed particles are never integrated.
#include <Eigen/Core>
#include <vector>

#include "components/particles/dem/particle_store.hpp"
#include "framework/motion/motion_law.hpp"

namespace vb::dem {

// One sweep per step over the free particles: the second half-kick of the previous step and the
// first of this one, then the drift, then F = m g + F_ext and T = 0 ready for the contacts:
//   k = (dt/2) F/m;  v = (v + k) + k  (v + k for `whole_step` velocities, i.e. right after
//   set-up);  x += dt v;  the same for w with T/I.
// Bitwise the two separate half-kicks of velocity Verlet, in half the memory traffic. Between
// steps the stored velocities are therefore the half-step ones; whole_step_velocity() gives the
// whole-step value with the same arithmetic. Returns the bounding box of the displacements since
// `built_at` (for the neighbour lists' rebuild test), with `finite` false if a position,
// velocity, force or torque was not finite.
// Also returns the two largest distances of a displacement from `centre` (any point: the
// solver passes the previous step's box centre), reach[0] >= reach[1]: two particles can have
// approached each other by at most reach[0] + reach[1] since the build, since no particle moved
// further from the centre than reach[0] and at most one as far.
struct DisplacementBox {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  double reach[2] = {0, 0};
  bool finite = true;
};
// The same sweep also places the prescribed particles (set_prescribed below) at `prescribed`.
struct PrescribedState {
  double displacement = 0.0, velocity = 0.0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};
DisplacementBox verlet_step(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt,
                            const Eigen::Vector3d& gravity, bool whole_step, const PrescribedState& prescribed,
                            const Eigen::Vector3d& centre, int threads);
// The same sweep for block t of `threads` (static split of all particles), from inside an
// OpenMP region; merge the blocks' boxes in thread order with merge_boxes.
DisplacementBox verlet_step_block(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt,
                                  const Eigen::Vector3d& gravity, bool whole_step, const PrescribedState& prescribed,
                                  const Eigen::Vector3d& centre, int t, int threads);
DisplacementBox merge_boxes(const std::vector<DisplacementBox>& parts);
// The box of the free particles' displacements since `built_at` and their reach from `centre`,
// without moving anything: what the last sweep returned, recomputed for a loaded state.
DisplacementBox displacement_box(const ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at,
                                 const Eigen::Vector3d& centre);
// The centre of a box (the point the next step measures its reach from).
inline Eigen::Vector3d box_centre(const DisplacementBox& b) {
  return {0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1]), 0.5 * (b.lo[2] + b.hi[2])};
}

// v + (dt/2) F/m and w + (dt/2) T/I for free particle i: the whole-step velocities.
inline void whole_step_velocity(const ParticleStore& s, std::size_t i, double dt, Eigen::Vector3d& v, Eigen::Vector3d& w) {
  const VelSpin& u = s.vel[i];
  const ForceTorque& f = s.ft[i];
  const double a = 0.5 * dt * u.inv_mass, b = 0.5 * dt * s.inv_inertia[i];
  v = {u.vx + a * f.fx, u.vy + a * f.fy, u.vz + a * f.fz};
  w = {u.wx + b * f.tx, u.wy + b * f.ty, u.wz + b * f.tz};
}

// Completes the pending half-kick: the stored velocities become whole-step ones.
void finish_half_kick(ParticleStore& s, double dt, int threads);

// Start-up relaxation of overlapping particles (DemSettings::relax_time): adjusts the stored
// velocities before a sweep so that the sweep's kicked velocity, the one each particle drifts
// with, has a speed of at most `max_speed` (direction kept); spins are left alone. The sweep's
// kick is (v + k) + k, or v + k for `whole_step` velocities, with k = (dt/2) F/m.
void limit_drift_speeds(ParticleStore& s, double dt, double max_speed, bool whole_step);

// Prescribed particles: x = reference + delta(t) axis exactly, with the contact velocity
// `velocity` (the law's at the contacts' velocity time level) and w = 0.
void set_prescribed(ParticleStore& s, double displacement, double velocity, const Eigen::Vector3d& axis, int threads);

// Body force only (F = m g + F_ext, T = 0), for a force evaluation outside a step.
void reset_forces(ParticleStore& s, const Eigen::Vector3d& gravity, int threads);

}  // namespace vb::dem
