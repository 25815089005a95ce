#pragma once
// Periodic spatial sorting for cache locality: particles are reordered by cell (z slowest), the
// free block and the prescribed block each on their own so the free particles stay first.
// A counting sort by cell, and by global id within a cell: the order depends on the positions
// and ids only, never on the order before, so a rank holding part of the particles orders them
// as the whole set would be ordered (issue 13: bitwise across rank counts).
#include <cstdint>
#include <vector>

#include "components/particles/dem/cell_grid.hpp"
#include "components/particles/dem/particle_store.hpp"

namespace vb::dem {

// order[k] = old index of the particle that moves to index k.
std::vector<std::uint32_t> spatial_order(const ParticleStore& store, const CellGrid& grid);

}  // namespace vb::dem
