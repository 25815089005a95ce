#pragma once
// Uniform cells over the domain box for the neighbour search. Positions outside the box are
// clamped into the edge cells, which keeps every pair closer than a cell width in the same or
// adjacent cells (clamping never separates two points further), so escaped particles still
// interact correctly, only less efficiently.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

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
  static int coord(double x, double o, double inv_w, int n) {
    const double c = std::floor((x - o) * inv_w);
    return c < 0.0 ? 0 : (c >= n ? n - 1 : int(c));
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

}  // namespace vb::dem
