#pragma once
// The contact loops: every pair force is computed once (half list) and applied to both
// particles (Newton's third law holds bitwise). Threads own blocks of rows; a thread adds its
// forces on particles of its own block directly and spills those on later blocks into a private
// buffer, which is added afterwards in thread order. Every sum is therefore taken in an order
// fixed by the list and the thread count alone: results are bitwise reproducible for a fixed
// thread count, without atomics.
#include <cstddef>
#include <vector>

#include "components/particles/kernels/hertz_mindlin.hpp"
#include "components/particles/neighbour_list.hpp"
#include "components/particles/particle_store.hpp"
#include "components/particles/wall.hpp"

namespace vb::dem {

struct ContactContext {
  const PairCoefficients* table = nullptr;  // n_materials x n_materials
  int n_materials = 0;
  double dt = 0.0;  // history increment; 0 evaluates without advancing the history
  bool rolling = false;
};

// Adds the particle-particle forces and torques to s.ft; returns the number of contacts.
std::size_t add_pair_forces(ParticleStore& s, NeighbourList& nl, const ContactContext& c,
                            std::vector<std::vector<ForceTorque>>& spill);

// Adds the particle-wall forces and torques to s.ft; returns the number of contacts.
std::size_t add_wall_forces(ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                            const std::vector<WallState>& states, const ContactContext& c);

}  // namespace vb::dem
