#pragma once
// Velocity Verlet for translation and rotation (spheres: the inertia tensor is isotropic, so
// the angular velocity obeys I dw/dt = T exactly as the velocity obeys m dv/dt = F):
//   first half:  v += dt/2 F(t)/m;  x += dt v;  w += dt/2 T(t)/I       (then F(t+dt) is computed)
//   second half: v += dt/2 F(t+dt)/m;  w += dt/2 T(t+dt)/I
// The contact forces see the half-step velocities, as in LAMMPS/LIGGGHTS. Prescribed particles
// are never integrated: their position and velocity are set from the law at the step's time.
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

// Prescribed particles: x = reference + delta(t) axis, v = delta'(t) axis, w = 0, exactly.
void set_prescribed(ParticleStore& s, const Kinematics& k, const Eigen::Vector3d& axis, int threads);

// Body force only (F = m g + F_ext, T = 0), for the initial force evaluation.
void reset_forces(ParticleStore& s, const Eigen::Vector3d& gravity, int threads);

}  // namespace vb::dem
