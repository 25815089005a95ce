#pragma once
// Run-time checks of the particle state.
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>

#include "components/particles/particle_store.hpp"

namespace vb::dem {

struct NonFinite {
  std::size_t index;     // store index
  std::string quantity;  // "position", "velocity", "force", ...
};

// The first free particle with a NaN or Inf in its position, velocity, angular velocity, force
// or torque.
std::optional<NonFinite> find_non_finite(const ParticleStore& s);

// Throws vb::RunError naming the particle (ParticleSet index and global id) and the time.
[[noreturn]] void throw_non_finite(const ParticleStore& s, const NonFinite& bad, double time);

// Particles (free and prescribed) whose centre lies outside [lo, hi].
std::size_t count_outside(const ParticleStore& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

}  // namespace vb::dem
