#include "components/particles/dem/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace vb::dem {

void NeighbourList::forget() {
  row_start.clear();
  nbr.clear();
  history.clear();
  history_set.clear();
  pair_row.clear();
  wall_particle.clear();
  wall_index.clear();
  wall_history.clear();
}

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
  mark_histories();
}

void NeighbourList::mark_histories() {
  history_set.resize(history.size());
  for (std::size_t k = 0; k < history.size(); ++k) history_set[k] = !is_zero(history[k]);
}

namespace {

// Insertion sort of one row (a few to a few dozen entries, nearly sorted already: the cells are
// scanned in index order and the particles are sorted by cell every few rebuilds).
void sort_row(std::uint32_t* a, std::size_t n) {
  for (std::size_t k = 1; k < n; ++k) {
    const std::uint32_t v = a[k];
    std::size_t q = k;
    for (; q > 0 && a[q - 1] > v; --q) a[q] = a[q - 1];
    a[q] = v;
  }
}

}  // namespace

void carry_row_histories(const std::uint32_t* old_nbr, const Vec3* old_history, std::size_t old_n,
                         const std::uint32_t* nbr, Vec3* history, std::size_t n, std::uint8_t* history_set) {
  std::size_t q = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (q < old_n && old_nbr[q] < nbr[k]) ++q;
    // A zero history of either sign is carried as +0, as the collect-and-restore path does.
    const bool carried = q < old_n && old_nbr[q] == nbr[k] && !is_zero(old_history[q]);
    history[k] = carried ? old_history[q] : Vec3{};
    if (history_set) history_set[k] = carried;
  }
}

void NeighbourList::rebuild(const ParticleStore& s, const CellGrid& grid, double skin,
                            bool include_prescribed, const std::vector<Wall>& walls,
                            const std::vector<WallState>& wall_states,
                            const std::vector<std::uint32_t>& renumber) {
  using Clock = std::chrono::steady_clock;
  auto lap = [last = Clock::now()](double& into) mutable {
    const Clock::time_point now = Clock::now();
    into += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  // Without a renumbering the rows keep their particles, so each new row takes its histories
  // from the old row of the same particle by a merge of the two sorted rows, row by row on every
  // thread. After a sort (or on a first build) the histories go through the ordered collect and
  // restore() instead.
  const bool by_row = renumber.empty() && row_start.size() == s.n_free + 1;
  std::vector<PairHistory> old_pairs;
  std::vector<WallHistory> old_walls;
  if (!by_row) {
    old_pairs = pair_histories();
    old_walls = wall_histories();
    if (!renumber.empty()) {
      for (auto& p : old_pairs) p.i = renumber[p.i], p.j = renumber[p.j];
      for (auto& w : old_walls) w.particle = renumber[w.particle];
    }
  }
  old_.row_start.swap(row_start);
  old_.nbr.swap(nbr);
  old_.history.swap(history);
  old_.wall_particle.swap(wall_particle);
  old_.wall_index.swap(wall_index);
  old_.wall_history.swap(wall_history);
  lap(timings.histories);

  n_free = s.n_free;
  const std::size_t n = include_prescribed ? s.size() : s.n_free;
  // The solver's count (`threads`, set before each rebuild), not OpenMP's maximum: a one-thread
  // run must not wake idle threads that spin at every rebuild.
  const int nt = std::max(1, threads);
  bin_particles(grid, s.pos.data(), n, nt, bins_);
  lap(timings.binning);

  parts_.resize(nt);
  row_start.resize(n_free + 1);
  row_work.resize(n_free);
  built_at.resize(n_free);
  const std::uint32_t* cell_start = bins_.cell_start.data();
  const std::uint32_t* items = bins_.items.data();
  const PosRad* binned = bins_.position.data();
  const std::size_t nw = walls.size();
  RebuildTimings t0_times;  // thread 0's phases (the whole rebuild's with one thread)

  // Rows [lo, hi) of thread t: candidates, the row's work, its wall entries, then (after every
  // thread has counted its rows) its slice of the final arrays with the carried histories. Each
  // thread writes only its own rows and slices, so the lists are the same for every thread count.
  auto build_block = [&](int t) {
    Clock::time_point c = Clock::now();
    auto lapt = [&](double& into) {
      if (t != 0) return;
      const Clock::time_point now = Clock::now();
      into += std::chrono::duration<double>(now - c).count();
      c = now;
    };
    Part& p = parts_[t];
    const std::size_t lo = n_free * t / nt, hi = n_free * (t + 1) / nt;
    // p.nbr keeps its size from the last build (the room grows from there, so a rebuild rarely
    // value-initialises anything); `used` counts the entries of this build.
    p.len.clear();
    p.wall_particle.clear();
    p.wall_index.clear();
    p.clearance.assign(nw, INFINITY);
    p.len.reserve(hi - lo);
    std::size_t half = 0, own = 0, own_half = 0;
    std::size_t used = 0;  // entries of p.nbr in use; its size is the room reserved
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t half_before = half;
      const PosRad pi = s.pos[i];
      int ix, iy, iz;
      grid.coords(pi.x, pi.y, pi.z, ix, iy, iz);
      // The nine runs of the bins the 27 cells around the particle's cell make (x is the fastest
      // index, so each row of three cells is one run).
      const int x0 = std::max(ix - 1, 0), x1 = std::min(ix + 1, grid.nx - 1);
      const int run_cells = x1 - x0 + 1;
      CandidateRuns runs;
      std::uint32_t run_first_cell[9];
      std::uint32_t room = 0;
      for (int cz = std::max(iz - 1, 0); cz <= std::min(iz + 1, grid.nz - 1); ++cz)
        for (int cy = std::max(iy - 1, 0); cy <= std::min(iy + 1, grid.ny - 1); ++cy) {
          const std::uint32_t c0 = grid.index(x0, cy, cz);
          run_first_cell[runs.n] = c0;
          runs.begin[runs.n] = cell_start[c0];
          runs.end[runs.n] = cell_start[c0 + std::uint32_t(run_cells)];
          room += runs.end[runs.n] - runs.begin[runs.n];
          ++runs.n;
        }
      // Room for every particle of the 27 cells (and the SIMD scan's eight-entry stores), so
      // the scan can store branch-free.
      if (used + room + 8 > p.nbr.size()) p.nbr.resize(std::max(2 * p.nbr.size(), used + room + 8));
      std::uint32_t* out = p.nbr.data() + used;
      std::uint32_t count = 0, touching = 0;
      // Cells whose last (largest) index is <= i hold no j > i: skipped before any position is
      // read. Since the store is sorted by these cells every few rebuilds, that is most of the
      // layer below a particle and part of its own row of cells.
      // Branch-free (which cells go is in no pattern a predictor could follow): a leading cell
      // goes while every cell before it went and it is empty or its last index is <= i.
      for (int r = 0; r < runs.n; ++r) {
        std::uint32_t m0 = runs.begin[r];
        bool skipping = true;
        for (int cx = 0; cx + 1 < run_cells; ++cx) {
          const std::uint32_t e = cell_start[run_first_cell[r] + std::uint32_t(cx) + 1];
          skipping = skipping & ((e <= m0) | (items[std::max(e, 1u) - 1] <= i));
          m0 = skipping ? e : m0;
        }
        runs.begin[r] = m0;
      }
      if (scan) {
        count = scan(pi, std::uint32_t(i), skin, items, binned, runs, out, half, touching);
      } else {
        for (int r = 0; r < runs.n; ++r)
          for (std::uint32_t m = runs.begin[r]; m < runs.end[r]; ++m) {
            const std::uint32_t j = items[m];
            const PosRad pj = binned[m];
            const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
            const double d2 = dx * dx + dy * dy + dz * dz;
            const double cut = pi.r + pj.r + skin, rs = pi.r + pj.r, cut_half = rs + 0.5 * skin;
            const bool keep = (j > i) & (d2 < cut * cut);
            out[count] = j;
            count += keep;
            half += keep & (d2 < cut_half * cut_half);  // for the skin's choice (kernels/skin_choice.hpp)
            // 1 + candidates + 6 x contacts at the build (row_work in neighbour_list.hpp).
            touching += keep & (d2 < rs * rs);
          }
      }
      sort_row(out, count);
      if (s.ghost.empty() || !s.ghost[i]) own += count, own_half += half - half_before;
      used += count;
      p.len.push_back(count);
      row_work[i] = 1 + count + 6 * touching;
      built_at[i] = Eigen::Vector3d(pi.x, pi.y, pi.z);
    }
    p.nbr.resize(used);
    p.half_skin = half, p.own = own, p.own_half_skin = own_half;
    lapt(t0_times.pairs);
    for (std::size_t i = lo; i < hi; ++i) {
      const Eigen::Vector3d x(s.pos[i].x, s.pos[i].y, s.pos[i].z);
      const double reach = s.pos[i].r + skin;
      for (std::size_t w = 0; w < nw; ++w) {
        const double d = walls[w].distance(x, wall_states[w]);
        if (d < reach && d > -reach && walls[w].covers(x, wall_states[w], reach)) {
          p.wall_particle.push_back(std::uint32_t(i));
          p.wall_index.push_back(std::uint16_t(w));
        } else {
          p.clearance[w] = std::min(p.clearance[w], std::max(skin, walls[w].gap(x, s.pos[i].r, wall_states[w])));
        }
      }
    }
    lapt(t0_times.walls);
  };
  auto offsets = [&] {
    std::size_t pairs = 0, wall_entries = 0;
    for (Part& p : parts_) {
      p.pair_offset = pairs, p.wall_offset = wall_entries;
      pairs += p.nbr.size(), wall_entries += p.wall_particle.size();
    }
    nbr.resize(pairs);
    pair_row.resize(pairs);
    history.resize(pairs);
    history_set.resize(pairs);  // set with the carried histories (fill_block) or by restore()
    wall_particle.resize(wall_entries);
    wall_index.resize(wall_entries);
    wall_history.resize(wall_entries);
    wall_clearance.assign(nw, INFINITY);
    candidates_half_skin = own_candidates = own_candidates_half_skin = 0;
    for (const Part& p : parts_)
      candidates_half_skin += p.half_skin, own_candidates += p.own, own_candidates_half_skin += p.own_half_skin;
    for (const Part& p : parts_)
      for (std::size_t w = 0; w < nw; ++w) wall_clearance[w] = std::min(wall_clearance[w], p.clearance[w]);
  };
  auto fill_block = [&](int t) {
    Clock::time_point c = Clock::now();
    const Part& p = parts_[t];
    const std::size_t lo = n_free * t / nt, hi = n_free * (t + 1) / nt;
    std::uint32_t k = std::uint32_t(p.pair_offset);
    for (std::size_t i = lo; i < hi; ++i) {
      row_start[i] = k;
      std::fill(pair_row.begin() + k, pair_row.begin() + k + p.len[i - lo], std::uint32_t(i));
      k += p.len[i - lo];
    }
    if (t == nt - 1) row_start[n_free] = k;
    std::copy(p.nbr.begin(), p.nbr.end(), nbr.begin() + std::ptrdiff_t(p.pair_offset));
    std::copy(p.wall_particle.begin(), p.wall_particle.end(), wall_particle.begin() + std::ptrdiff_t(p.wall_offset));
    std::copy(p.wall_index.begin(), p.wall_index.end(), wall_index.begin() + std::ptrdiff_t(p.wall_offset));
    Vec3* hist = history.data();
    Vec3* whist = wall_history.data();
    if (!by_row) {
      std::fill(hist + p.pair_offset, hist + p.pair_offset + p.nbr.size(), Vec3{});
      std::fill(whist + p.wall_offset, whist + p.wall_offset + p.wall_particle.size(), Vec3{});
    } else {
      const std::uint32_t* ors = old_.row_start.data();
      for (std::size_t i = lo; i < hi; ++i) {
        const std::uint32_t a = row_start[i], b = a + p.len[i - lo];
        carry_row_histories(old_.nbr.data() + ors[i], old_.history.data() + ors[i], ors[i + 1] - ors[i],
                            nbr.data() + a, hist + a, b - a, history_set.data() + a);
      }
      // Wall entries, ordered by (particle, wall) in both lists: one merge from the first old
      // entry of this block's particles.
      std::size_t q = std::size_t(std::lower_bound(old_.wall_particle.begin(), old_.wall_particle.end(),
                                                   std::uint32_t(lo)) - old_.wall_particle.begin());
      const std::size_t oe = old_.wall_particle.size();
      for (std::size_t e = 0; e < p.wall_particle.size(); ++e) {
        const std::uint32_t i = p.wall_particle[e];
        const std::uint16_t w = p.wall_index[e];
        while (q < oe && (old_.wall_particle[q] < i || (old_.wall_particle[q] == i && old_.wall_index[q] < w))) ++q;
        const bool same = q < oe && old_.wall_particle[q] == i && old_.wall_index[q] == w;
        whist[p.wall_offset + e] = same && !is_zero(old_.wall_history[q]) ? old_.wall_history[q] : Vec3{};
      }
    }
    if (t == 0) t0_times.carry += std::chrono::duration<double>(Clock::now() - c).count();
  };

  if (nt == 1) {
    build_block(0);
    offsets();
    fill_block(0);
  } else {
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      build_block(t);
#pragma omp barrier
#pragma omp single
      offsets();
      fill_block(t);
    }
  }
  timings.pairs += t0_times.pairs;
  timings.walls += t0_times.walls;
  lap(timings.carry);  // all of the above, less what it put under pairs and walls
  timings.carry -= t0_times.pairs + t0_times.walls;

  if (!by_row) restore(std::move(old_pairs), std::move(old_walls));  // marks history_set too
  partition(threads);
  lap(timings.carry);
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
    if (hi == n_free) continue;  // nothing beyond the last block's rows can take a scatter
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
