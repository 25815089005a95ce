#include "components/particles/dem/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace vb::dem {

std::vector<PairHistory> NeighbourList::pair_histories() const {
  std::vector<PairHistory> out;
  for (std::uint32_t i = 0; i + 1 < row_start.size(); ++i)
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k)
      if (!is_zero(history[k])) out.push_back({i, nbr[k], history[k]});
  return out;
}

std::vector<WallHistory> NeighbourList::wall_histories() const {
  std::vector<WallHistory> out;
  for (std::size_t k = 0; k < wall_particle.size(); ++k)
    if (!is_zero(wall_history[k])) out.push_back({wall_particle[k], wall_index[k], wall_history[k]});
  return out;
}

void NeighbourList::restore(std::vector<PairHistory> pairs, std::vector<WallHistory> walls) {
  // Orient each pair from its lower index and order by (i, j): already so after a rebuild
  // without renumbering; otherwise a counting sort by i and a small sort within each i (O(P)).
  auto less = [](const PairHistory& a, const PairHistory& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; };
  for (auto& p : pairs)
    if (p.i > p.j) std::swap(p.i, p.j), p.xi = -p.xi;
  if (!std::is_sorted(pairs.begin(), pairs.end(), less)) {
    std::vector<std::uint32_t> start(n_free + 1, 0);
    std::size_t kept = 0;
    for (const auto& p : pairs)
      if (p.i < n_free) ++start[p.i + 1], ++kept;
    for (std::size_t r = 0; r < n_free; ++r) start[r + 1] += start[r];
    std::vector<PairHistory> sorted(kept);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& p : pairs)
      if (p.i < n_free) sorted[fill[p.i]++] = p;
    for (std::size_t r = 0; r < n_free; ++r)
      if (start[r + 1] - start[r] > 1) std::sort(sorted.begin() + start[r], sorted.begin() + start[r + 1], less);
    pairs.swap(sorted);
  }
  std::fill(history.begin(), history.end(), Vec3{});
  // Linear merge of the ordered histories with the rows (each sorted by j).
  std::size_t k = 0;
  std::uint32_t row = 0;
  for (const auto& p : pairs) {
    if (p.i >= n_free) continue;
    if (p.i != row || k < row_start[row]) row = p.i, k = row_start[row];
    const std::size_t end = row_start[row + 1];
    while (k < end && nbr[k] < p.j) ++k;
    if (k < end && nbr[k] == p.j) history[k] = p.xi;
  }
  auto wless = [](const WallHistory& a, const WallHistory& b) {
    return a.particle != b.particle ? a.particle < b.particle : a.wall < b.wall;
  };
  if (!std::is_sorted(walls.begin(), walls.end(), wless)) std::sort(walls.begin(), walls.end(), wless);
  std::fill(wall_history.begin(), wall_history.end(), Vec3{});
  std::size_t w = 0;
  for (const auto& h : walls) {
    while (w < wall_particle.size() &&
           (wall_particle[w] < h.particle || (wall_particle[w] == h.particle && wall_index[w] < h.wall)))
      ++w;
    if (w < wall_particle.size() && wall_particle[w] == h.particle && wall_index[w] == h.wall) wall_history[w] = h.xi;
  }
}

void NeighbourList::rebuild(const ParticleStore& s, const CellGrid& grid, double skin,
                            bool include_prescribed, const std::vector<Wall>& walls,
                            const std::vector<WallState>& wall_states,
                            const std::vector<std::uint32_t>& renumber) {
  std::vector<PairHistory> old_pairs = pair_histories();
  std::vector<WallHistory> old_walls = wall_histories();
  if (!renumber.empty()) {
    for (auto& p : old_pairs) p.i = renumber[p.i], p.j = renumber[p.j];
    for (auto& w : old_walls) w.particle = renumber[w.particle];
  }

  n_free = s.n_free;
  const std::size_t n = include_prescribed ? s.size() : s.n_free;

  // Cell lists (counting sort of particle indices by cell).
  const std::size_t ncell = grid.cells();
  std::vector<std::uint32_t> cell(n), cell_start(ncell + 1, 0), items(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell[i] = grid.cell_of(s.pos[i].x, s.pos[i].y, s.pos[i].z);
    ++cell_start[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items[fill[cell[i]]++] = std::uint32_t(i);
  }

  // Rows, built in thread chunks and concatenated in order: the result does not depend on the
  // thread count. The solver's count (`threads`, set before each rebuild), not OpenMP's maximum:
  // a one-thread run must not wake idle threads that spin at every rebuild.
  const int nt = std::max(1, threads);
  std::vector<std::vector<std::uint32_t>> part_nbr(nt), part_len(nt);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = n_free * t / nt, hi = n_free * (t + 1) / nt;
    auto& out = part_nbr[t];
    auto& len = part_len[t];
    len.reserve(hi - lo);
    out.reserve((hi - lo) * 8);
    for (std::size_t i = lo; i < hi; ++i) {
      const PosRad pi = s.pos[i];
      int ix, iy, iz;
      grid.coords(pi.x, pi.y, pi.z, ix, iy, iz);
      const std::size_t first = out.size();
      for (int cz = std::max(iz - 1, 0); cz <= std::min(iz + 1, grid.nz - 1); ++cz)
        for (int cy = std::max(iy - 1, 0); cy <= std::min(iy + 1, grid.ny - 1); ++cy) {
          const std::uint32_t c0 = grid.index(std::max(ix - 1, 0), cy, cz);
          const std::uint32_t c1 = grid.index(std::min(ix + 1, grid.nx - 1), cy, cz);
          for (std::uint32_t m = cell_start[c0]; m < cell_start[c1 + 1]; ++m) {
            const std::uint32_t j = items[m];
            if (j <= i) continue;
            const PosRad pj = s.pos[j];
            const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
            const double cut = pi.r + pj.r + skin;
            if (dx * dx + dy * dy + dz * dz < cut * cut) out.push_back(j);
          }
        }
      std::sort(out.begin() + first, out.end());
      len.push_back(std::uint32_t(out.size() - first));
    }
  }
  row_start.assign(n_free + 1, 0);
  nbr.clear();
  {
    std::size_t total = 0;
    for (int t = 0; t < nt; ++t) total += part_nbr[t].size();
    nbr.reserve(total);
    std::size_t i = 0;
    for (int t = 0; t < nt; ++t) {
      for (std::uint32_t l : part_len[t]) row_start[i + 1] = row_start[i] + l, ++i;
      nbr.insert(nbr.end(), part_nbr[t].begin(), part_nbr[t].end());
    }
  }
  history.assign(nbr.size(), Vec3{});
  row_work.assign(n_free, 0);
  for (std::uint32_t i = 0; i < n_free; ++i) {
    std::uint32_t w = 1 + (row_start[i + 1] - row_start[i]);
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
      const PosRad &a = s.pos[i], &b = s.pos[nbr[k]];
      const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z, rs = a.r + b.r;
      w += 6 * (dx * dx + dy * dy + dz * dz < rs * rs);
    }
    row_work[i] = w;
  }

  // Wall candidates.
  wall_particle.clear();
  wall_index.clear();
  wall_clearance.assign(walls.size(), INFINITY);
  for (std::uint32_t i = 0; i < n_free; ++i) {
    const Eigen::Vector3d x(s.pos[i].x, s.pos[i].y, s.pos[i].z);
    const double reach = s.pos[i].r + skin;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const double d = walls[w].distance(x, wall_states[w]);
      if (d < reach && d > -reach && walls[w].covers(x, wall_states[w], reach)) {
        wall_particle.push_back(i);
        wall_index.push_back(std::uint16_t(w));
      } else {
        wall_clearance[w] = std::min(wall_clearance[w], std::max(skin, walls[w].gap(x, s.pos[i].r, wall_states[w])));
      }
    }
  }
  wall_history.assign(wall_particle.size(), Vec3{});

  built_at.resize(n_free);
  for (std::size_t i = 0; i < n_free; ++i) built_at[i] = Eigen::Vector3d(s.pos[i].x, s.pos[i].y, s.pos[i].z);

  restore(std::move(old_pairs), std::move(old_walls));
  partition(threads);
}

void NeighbourList::partition(int nt) {
  threads = std::max(nt, 1);
  row_block.assign(threads + 1, std::uint32_t(n_free));
  spill_extent.assign(threads, 0);
  row_block[0] = 0;
  double total = 0.0;
  for (std::uint32_t w : row_work) total += w;
  std::uint32_t i = 0;
  double acc = 0.0;
  for (int t = 1; t < threads; ++t) {
    const double target = total * t / threads;
    while (i < n_free && acc < target) acc += row_work[i++];
    row_block[t] = i;
  }
  for (int t = 0; t < threads; ++t) {
    const std::uint32_t hi = row_block[t + 1];
    std::uint32_t maxj = 0;
    bool any = false;
    for (std::uint32_t k = row_start[row_block[t]]; k < row_start[hi]; ++k)
      if (nbr[k] >= hi && nbr[k] < n_free) maxj = std::max(maxj, nbr[k]), any = true;
    spill_extent[t] = any ? maxj - hi + 1 : 0;
  }
  // Wall entries: equal counts, moved forward to a particle boundary.
  const std::size_t ne = wall_particle.size();
  wall_block.assign(threads + 1, std::uint32_t(ne));
  wall_block[0] = 0;
  for (int t = 1; t < threads; ++t) {
    std::size_t k = std::max<std::size_t>(ne * t / threads, wall_block[t - 1]);
    while (k > 0 && k < ne && wall_particle[k] == wall_particle[k - 1]) ++k;
    wall_block[t] = std::uint32_t(k);
  }
}

}  // namespace vb::dem
