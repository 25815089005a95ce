#include "components/particles/dem/cell_grid.hpp"

#include <omp.h>

#include <algorithm>

namespace vb::dem {

void bin_particles(const CellGrid& grid, const PosRad* pos, std::size_t n, int threads, CellBins& bins) {
  const std::size_t ncell = grid.cells();
  const int nt = std::max(1, threads);
  bins.cell.resize(n);
  bins.items.resize(n);
  bins.position.resize(n);
  bins.cell_start.resize(ncell + 1);
  bins.count.assign(ncell * std::size_t(nt), 0);
  std::uint32_t* cell = bins.cell.data();
  std::uint32_t* count = bins.count.data();
  std::uint32_t* start = bins.cell_start.data();
  auto block = [&](int t, std::size_t& lo, std::size_t& hi) { lo = n * t / nt, hi = n * (t + 1) / nt; };
  // Counts: thread t's of cell c at count[c * nt + t], so the prefix sum over the whole array
  // gives each thread its first slot in each cell, the threads in order within a cell.
  auto count_block = [&](int t) {
    std::size_t lo, hi;
    block(t, lo, hi);
    for (std::size_t i = lo; i < hi; ++i) {
      cell[i] = grid.cell_of(pos[i].x, pos[i].y, pos[i].z);
      ++count[std::size_t(cell[i]) * nt + t];
    }
  };
  auto place_block = [&](int t) {
    std::size_t lo, hi;
    block(t, lo, hi);
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t m = count[std::size_t(cell[i]) * nt + t]++;
      bins.items[m] = std::uint32_t(i);
      bins.position[m] = pos[i];
    }
  };
  auto prefix = [&] {
    std::uint32_t sum = 0;
    for (std::size_t c = 0; c < ncell; ++c) {
      start[c] = sum;
      for (int t = 0; t < nt; ++t) {
        const std::uint32_t k = count[c * nt + t];
        count[c * nt + t] = sum;
        sum += k;
      }
    }
    start[ncell] = sum;
  };
  if (nt == 1) {  // no OpenMP region: a team costs microseconds per call
    count_block(0);
    prefix();
    place_block(0);
    return;
  }
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    count_block(t);
#pragma omp barrier
#pragma omp single
    prefix();
    place_block(t);
  }
}

}  // namespace vb::dem
