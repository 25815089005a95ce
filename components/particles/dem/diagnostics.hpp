#pragma once
// Run-time checks of the particle state: non-finite values, particles outside the domain box,
// overlaps too deep for the contact law. Each finder returns what it found; the solver decides
// whether that stops the run and words the message (what, where, when, what to change).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "components/particles/dem/neighbour_list.hpp"
#include "components/particles/dem/particle_store.hpp"
#include "components/particles/dem/wall.hpp"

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

// A free particle whose centre lies outside the domain box, and the face it crossed (the one it
// is furthest beyond: "x-", "x+", "y-", "y+", "z-", "z+").
struct OutsideParticle {
  std::size_t index;  // store index
  std::string face;
  double beyond;      // m past that face
};
// Every free particle outside [lo, hi] (a NaN position counts as outside, face "?").
std::vector<OutsideParticle> find_outside(const ParticleStore& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
// Per axis, the smallest distance of a free particle's centre to the low and the high face
// (negative if outside): a particle can have left only if it moved further than this.
struct DomainClearance {
  double lo[3], hi[3];
};
DomainClearance domain_clearance(const ParticleStore& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// Overlaps deeper than `threshold` x the smaller diameter (pairs) or the diameter (walls) among
// the listed candidates: how many, and the deepest.
struct OverlapSummary {
  std::size_t count = 0;       // pairs and wall contacts over the threshold
  double worst_fraction = 0.0; // deepest overlap / diameter (smaller of the pair)
  std::size_t i = 0, j = 0;    // store indices of the deepest pair (j unused for a wall)
  int wall = -1;               // >= 0: the deepest is against this wall
};
OverlapSummary find_deep_overlaps(const ParticleStore& s, const NeighbourList& nl, const std::vector<Wall>& walls,
                                  const std::vector<WallState>& states, double threshold);

}  // namespace vb::dem
