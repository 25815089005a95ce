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
}
}  // namespace

std::vector<std::uint32_t> spatial_order(const ParticleStore& store, const CellGrid& grid) {
  std::vector<std::uint32_t> order(store.size());
  sort_block(store, grid, 0, store.n_free, order);
  sort_block(store, grid, store.n_free, store.size(), order);
  return order;
}

}  // namespace vb::dem
