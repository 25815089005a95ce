#pragma once
// Periodic spatial sorting for cache locality: particles are reordered by cell (z slowest), the
// free block and the prescribed block each on their own so the free particles stay first.
// A stable counting sort, so equal cells keep their previous relative order (deterministic).
#include <cstdint>
#include <vector>

#include "components/particles/dem/cell_grid.hpp"
#include "components/particles/dem/particle_store.hpp"

namespace vb::dem {

// order[k] = old index of the particle that moves to index k.
std::vector<std::uint32_t> spatial_order(const ParticleStore& store, const CellGrid& grid);

}  // namespace vb::dem
