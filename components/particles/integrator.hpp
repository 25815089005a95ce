#pragma once
// Velocity Verlet for translation and rotation (spheres: the inertia tensor is isotropic, so
// the angular velocity obeys I dw/dt = T exactly as the velocity obeys m dv/dt = F):
//   first half:  v += dt/2 F(t)/m;  x += dt v;  w += dt/2 T(t)/I       (then F(t+dt) is computed)
//   second half: v += dt/2 F(t+dt)/m;  w += dt/2 T(t+dt)/I
// As in LAMMPS/LIGGGHTS the contacts see positions at t + dt and the half-step velocities
// v(t + dt/2): the tangential history then integrates the sliding velocity by the midpoint rule
// (second order), while the velocity-dependent damping is first order in dt (the realised
// restitution at dt = 1e-6 differs from the target by 1e-4, see test_dem_impacts.cpp).
// Walls and prescribed particles enter the contacts at the same time levels: position at t + dt,
// velocity at t + dt/2 (both from their law at those exact times). Mixing levels (wall velocity
// at t + dt against particle velocity at t + dt/2) would give a wall accelerating at a a false
// relative velocity a dt/2 in the lab frame that the shaker's frame does not have; with matched
// levels the two frames agree to O(dt^2). Prescribed particles are never integrated.
#include <Eigen/Core>
#include <vector>

#include "components/particles/particle_store.hpp"
#include "framework/motion/motion_law.hpp"

namespace vb::dem {

// First half for the free particles, then F = m g + F_ext and T = 0 ready for the contacts.
// Returns the largest squared displacement since `built_at` (the neighbour list's build).
double verlet_first_half(ParticleStore& s, const std::vector<Eigen::Vector3d>& built_at, double dt,
                         const Eigen::Vector3d& gravity, int threads);

// Second half for the free particles. Returns false if a position, velocity, force or torque is
// not finite (the caller names the particle).
bool verlet_second_half(ParticleStore& s, double dt, int threads);

// Prescribed particles: x = reference + delta(t) axis exactly, with the contact velocity
// `velocity` (the law's at the contacts' velocity time level) and w = 0.
void set_prescribed(ParticleStore& s, double displacement, double velocity, const Eigen::Vector3d& axis, int threads);

// Body force only (F = m g + F_ext, T = 0), for the initial force evaluation.
void reset_forces(ParticleStore& s, const Eigen::Vector3d& gravity, int threads);

}  // namespace vb::dem
