#pragma once
// Uniform cells over the domain box for the neighbour search. Positions outside the box are
// clamped into the edge cells, which keeps every pair closer than a cell width in the same or
// adjacent cells (clamping never separates two points further), so escaped particles still
// interact correctly, only less efficiently.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "components/particles/dem/particle_store.hpp"

namespace vb::dem {

struct CellGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d inv_width = Eigen::Vector3d::Ones();
  int nx = 1, ny = 1, nz = 1;

  CellGrid() = default;
  // Cells at least `min_width` wide along each axis, filling the box exactly.
  CellGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double min_width) : origin(lo) {
    const Eigen::Vector3d ext = (hi - lo).cwiseMax(min_width);
    double w = min_width;
    while ((ext.x() / w) * (ext.y() / w) * (ext.z() / w) > double(1 << 28)) w *= 1.26;
    nx = std::max(1, int(ext.x() / w));
    ny = std::max(1, int(ext.y() / w));
    nz = std::max(1, int(ext.z() / w));
    inv_width = Eigen::Vector3d(nx / ext.x(), ny / ext.y(), nz / ext.z());
  }
  std::size_t cells() const { return std::size_t(nx) * ny * nz; }
  // floor((x - o) / w) clamped into [0, n - 1]. For t >= 0 the truncation is the floor, and a
  // t < 0 clamps to 0 either way, so no std::floor is needed (without SSE4.1 it is a long
  // sequence, and the rebuild calls this three times per particle). A NaN lands in cell 0.
  static int coord(double x, double o, double inv_w, int n) {
    const double t = (x - o) * inv_w;
    return t >= double(n) ? n - 1 : (t >= 0.0 ? int(t) : 0);
  }
  void coords(double x, double y, double z, int& ix, int& iy, int& iz) const {
    ix = coord(x, origin.x(), inv_width.x(), nx);
    iy = coord(y, origin.y(), inv_width.y(), ny);
    iz = coord(z, origin.z(), inv_width.z(), nz);
  }
  // z slowest: the bed's layers are contiguous, so a thread's block of rows is a slab.
  std::uint32_t index(int ix, int iy, int iz) const {
    return std::uint32_t((std::size_t(iz) * ny + iy) * nx + ix);
  }
  std::uint32_t cell_of(double x, double y, double z) const {
    int ix, iy, iz;
    coords(x, y, z, ix, iy, iz);
    return index(ix, iy, iz);
  }
};

// Particles binned into the cells by a counting sort: the particles of cell c are
// items[cell_start[c] .. cell_start[c + 1]) in increasing index order, and position[m] is the
// position and radius of particle items[m], so a scan over neighbouring cells reads one
// contiguous run of memory per row of cells instead of gathering from the whole store.
struct CellBins {
  std::vector<std::uint32_t> cell_start, items;
  std::vector<PosRad> position;

  // Work space, kept between builds so a rebuild allocates nothing: the cell of each particle
  // and one count per cell and thread.
  std::vector<std::uint32_t> cell, count;
};

// Bins particles [0, n) of `pos` into `grid` on `threads` threads (OpenMP, static blocks of
// particles). Each thread counts its block, the per-thread counts are laid out cell by cell in
// thread order, and each thread places its block: the order within a cell is the index order
// whatever the thread count, so the result is the same for every thread count.
void bin_particles(const CellGrid& grid, const PosRad* pos, std::size_t n, int threads, CellBins& bins);

}  // namespace vb::dem
