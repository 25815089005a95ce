#pragma once
// Depth-averaged fields: the 2-D (x, z) view of a thin bed that the paper's analysis works on
// (Guo et al., 2024, section 2.5: "the gas void fraction averaged over the depth direction").
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "framework/data/grid_field.hpp"

namespace vb::analysis {

// Row-major nz × nx cell values: values[k * nx + i], row k = 0 at the bottom (lowest z).
// (x0, z0) is the lower-left corner of cell (k = 0, i = 0), as GridSpec::origin is for 3-D.
struct Field2D {
  int nx = 0, nz = 0;
  double x0 = 0.0, z0 = 0.0;  // m
  double dx = 1.0, dz = 1.0;  // m
  std::vector<double> values;

  static Field2D filled(int nx, int nz, double x0, double z0, double dx, double dz,
                        double value = 0.0);
  double& operator()(int k, int i) { return values[std::size_t(k) * nx + i]; }
  double operator()(int k, int i) const { return values[std::size_t(k) * nx + i]; }
  double x_centre(int i) const { return x0 + (i + 0.5) * dx; }
  double z_centre(int k) const { return z0 + (k + 0.5) * dz; }
  // Same shape, origin and spacing (to 1e-9 of a cell).
  bool same_grid(const Field2D& other) const;
};

// A rectangle in (x, z); the default is the whole field. A cell belongs to it when its centre
// lies in [min, max] (closed, with a tolerance of 1e-6 of a cell), so z = 64–126 mm on 2 mm
// cells selects the 31 rows from 64–66 mm to 124–126 mm.
struct Region {
  double z_min = -std::numeric_limits<double>::infinity();
  double z_max = std::numeric_limits<double>::infinity();
  double x_min = -std::numeric_limits<double>::infinity();
  double x_max = std::numeric_limits<double>::infinity();
};

// The paper's region of interest: z = 64–126 mm over the whole width.
inline Region paper_region_of_interest() { return Region{0.064, 0.126}; }

// Half-open cell index ranges [k_begin, k_end) × [i_begin, i_end).
struct CellBox {
  int k_begin = 0, k_end = 0, i_begin = 0, i_end = 0;
  int rows() const { return k_end - k_begin; }
  int cols() const { return i_end - i_begin; }
  std::size_t count() const { return empty() ? 0 : std::size_t(rows()) * std::size_t(cols()); }
  bool empty() const { return rows() <= 0 || cols() <= 0; }
};

CellBox cells_in(const Field2D& f, const Region& r);

// The cells of `r` as a field of their own (origin moved to the first selected cell).
Field2D crop(const Field2D& f, const Region& r);

// Mean over y of a 3-D cell field stored (nz, ny, nx) row-major, x fastest:
// values[(k * ny + j) * nx + i]. Cells are uniform, so the plain mean is the volume average.
Field2D depth_average(std::span<const double> values, int nz, int ny, int nx, double x0,
                      double z0, double dx, double dz);

// The same for a framework grid field (owned cells only; x = axis 0, y = axis 1, z = axis 2).
Field2D depth_average(const GridField& field, int component = 0);

}  // namespace vb::analysis
