#pragma once
// Cell-centred fields on a uniform structured grid, with halo layers so a distributed run can
// exchange ghost cells later. Owned cells are (0..nx-1, 0..ny-1, 0..nz-1); halo cells have
// indices -halo..-1 and n..n+halo-1.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace vb {

struct GridSpec {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // m, lower corner of cell (0,0,0)
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();  // m
  std::array<int, 3> cells{1, 1, 1};                  // owned cells per axis
  int halo = 1;

  std::size_t owned_count() const {
    return std::size_t(cells[0]) * std::size_t(cells[1]) * std::size_t(cells[2]);
  }
  Eigen::Vector3d cell_centre(int i, int j, int k) const {
    return origin + Eigen::Vector3d((i + 0.5) * spacing.x(), (j + 0.5) * spacing.y(),
                                    (k + 0.5) * spacing.z());
  }
};

struct GridField {
  GridSpec grid;
  int components = 1;  // 1 for a scalar field, 3 for a vector field
  std::string units;
  std::vector<double> values;  // (i, j, k, component), i fastest, halo included

  void allocate(const GridSpec& g, int n_components, double fill = 0.0) {
    grid = g;
    components = n_components;
    values.assign(std::size_t(stride(0)) * stride(1) * stride(2) * components, fill);
  }
  int stride(int axis) const { return grid.cells[axis] + 2 * grid.halo; }
  std::size_t index(int i, int j, int k, int c = 0) const {
    const int h = grid.halo;
    return ((std::size_t(k + h) * stride(1) + std::size_t(j + h)) * stride(0) + std::size_t(i + h)) *
               components + c;
  }
  double& operator()(int i, int j, int k, int c = 0) { return values[index(i, j, k, c)]; }
  double operator()(int i, int j, int k, int c = 0) const { return values[index(i, j, k, c)]; }
};

}  // namespace vb
