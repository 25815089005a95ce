#include "components/particles/dem/spatial_sort.hpp"

namespace vb::dem {

namespace {
void sort_block(const ParticleStore& s, const CellGrid& g, std::size_t lo, std::size_t hi,
                std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> cell(hi - lo);
  std::vector<std::uint32_t> count(g.cells() + 1, 0);
  for (std::size_t i = lo; i < hi; ++i) {
    cell[i - lo] = g.cell_of(s.pos[i].x, s.pos[i].y, s.pos[i].z);
    ++count[cell[i - lo] + 1];
  }
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  for (std::size_t i = lo; i < hi; ++i) order[lo + count[cell[i - lo]]++] = std::uint32_t(i);
  // Within a cell by global id (insertion sort: a cell holds a handful of particles), so the order
  // is a function of the positions and ids alone, not of the order before: any subset of the
  // particles (one rank's) sorts into the relative order that the whole set has.
  for (std::size_t c = 0; c + 1 < count.size(); ++c) {
    const std::size_t b = lo + (c == 0 ? 0 : count[c - 1]), e = lo + count[c];
    for (std::size_t a = b + 1; a < e; ++a) {
      const std::uint32_t v = order[a];
      std::size_t q = a;
      for (; q > b && s.id[order[q - 1]] > s.id[v]; --q) order[q] = order[q - 1];
      order[q] = v;
    }
  }
}
}  // namespace

std::vector<std::uint32_t> spatial_order(const ParticleStore& store, const CellGrid& grid) {
  std::vector<std::uint32_t> order(store.size());
  sort_block(store, grid, 0, store.n_free, order);
  sort_block(store, grid, store.n_free, store.size(), order);
  return order;
}

}  // namespace vb::dem
