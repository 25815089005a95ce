#pragma once
// The contact loops: every pair force is computed once (half list) and applied to both
// particles (Newton's third law holds bitwise). Threads own blocks of rows; a thread adds its
// forces on particles of its own block directly and spills those on later blocks into a private
// buffer, which is added afterwards in thread order. Every sum is therefore taken in an order
// fixed by the list and the thread count alone: results are bitwise reproducible for a fixed
// thread count, without atomics.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "components/particles/dem/kernels/hertz_mindlin.hpp"
#include "components/particles/dem/neighbour_list.hpp"
#include "components/particles/dem/particle_store.hpp"
#include "components/particles/dem/wall.hpp"

namespace vb::dem {

struct Batch;
struct PairLoop;

// The pair loop's candidate test W entries at a time (its contract: pair_batch.hpp).
using PairFilter = std::size_t (*)(Batch& b, const PairLoop& L, const std::uint32_t* row_of, const std::uint32_t* nbr,
                                   std::uint8_t* history_set, std::uint32_t k0, std::uint32_t k1, bool rolling,
                                   bool uniform);

struct ContactContext {
  const PairCoefficients* table = nullptr;  // n_materials x n_materials
  int n_materials = 0;
  double dt = 0.0;  // history increment; 0 evaluates without advancing the history
  bool rolling = false;
  // The SIMD pair-batch kernel (pair_batch.hpp).
  void (*kernel)(Batch&, const PairLoop&, bool rolling, bool uniform) = nullptr;
  // Its candidate test W entries at a time (pair_batch.hpp), or nullptr for the scalar test;
  // both queue the same contacts in the same order.
  PairFilter filter = nullptr;
};

struct ContactCounts {
  std::size_t pairs = 0, walls = 0;     // contacts
  double pair_seconds = 0.0, wall_seconds = 0.0;
};

// Adds the particle-particle and particle-wall forces and torques to s.ft.
ContactCounts add_contact_forces(ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                                 const std::vector<WallState>& states, const ContactContext& c,
                                 std::vector<std::vector<ForceTorque>>& spill);

// The same from inside an OpenMP region of nl.threads threads, each calling it with its number t
// (spill must hold nl.threads buffers): block t's pairs, a barrier, the spills landing in block
// t, a barrier, block t's wall entries. Returns thread t's counts; thread 0's times are the
// phases' ends, measured after the barriers. nl.history_set must match nl.history (as rebuild()
// and restore() leave it; add_contact_forces re-marks edited lists).
ContactCounts contact_forces_in_region(int t, ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                                       const std::vector<WallState>& states, const ContactContext& c,
                                       std::vector<std::vector<ForceTorque>>& spill);

}  // namespace vb::dem
