#include "components/analysis/field2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vb::analysis {

Field2D Field2D::filled(int nx, int nz, double x0, double z0, double dx, double dz, double value) {
  if (nx < 0 || nz < 0) throw std::invalid_argument("Field2D: negative size");
  if (!(dx > 0.0) || !(dz > 0.0)) throw std::invalid_argument("Field2D: spacing must be > 0");
  Field2D f;
  f.nx = nx;
  f.nz = nz;
  f.x0 = x0;
  f.z0 = z0;
  f.dx = dx;
  f.dz = dz;
  f.values.assign(std::size_t(nx) * std::size_t(nz), value);
  return f;
}

bool Field2D::same_grid(const Field2D& o) const {
  const double tx = 1e-9 * dx, tz = 1e-9 * dz;
  return nx == o.nx && nz == o.nz && std::abs(x0 - o.x0) <= tx && std::abs(z0 - o.z0) <= tz &&
         std::abs(dx - o.dx) <= tx && std::abs(dz - o.dz) <= tz;
}

namespace {

// [begin, end) of the cells along one axis whose centres lie in [lo, hi].
void axis_range(int n, double origin, double h, double lo, double hi, int& begin, int& end) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (std::isnan(lo) || std::isnan(hi)) throw std::invalid_argument("Region: NaN bound");
  begin = end = 0;
  if (n <= 0) return;
  // Centre of cell c is origin + (c + 0.5) h; solve for c and round inwards, with a tolerance
  // so that a bound on a cell centre (up to rounding) keeps that cell.
  const double tol = 1e-6;
  double first = lo == -inf ? 0.0 : std::ceil((lo - origin) / h - 0.5 - tol);
  double last = hi == inf ? double(n - 1) : std::floor((hi - origin) / h - 0.5 + tol);
  first = std::max(first, 0.0);
  last = std::min(last, double(n - 1));
  if (!(last >= first)) return;
  begin = int(first);
  end = int(last) + 1;
}

}  // namespace

CellBox cells_in(const Field2D& f, const Region& r) {
  CellBox b;
  axis_range(f.nz, f.z0, f.dz, r.z_min, r.z_max, b.k_begin, b.k_end);
  axis_range(f.nx, f.x0, f.dx, r.x_min, r.x_max, b.i_begin, b.i_end);
  if (b.empty()) b = CellBox{};
  return b;
}

Field2D crop(const Field2D& f, const Region& r) {
  const CellBox b = cells_in(f, r);
  if (b.empty()) throw std::invalid_argument("crop: the region contains no cell centre");
  Field2D out = Field2D::filled(b.cols(), b.rows(), f.x0 + b.i_begin * f.dx, f.z0 + b.k_begin * f.dz,
                                f.dx, f.dz);
  for (int k = b.k_begin; k < b.k_end; ++k)
    for (int i = b.i_begin; i < b.i_end; ++i) out(k - b.k_begin, i - b.i_begin) = f(k, i);
  return out;
}

Field2D depth_average(std::span<const double> values, int nz, int ny, int nx, double x0, double z0,
                      double dx, double dz) {
  if (nz < 0 || ny <= 0 || nx < 0) throw std::invalid_argument("depth_average: bad shape");
  const std::size_t expected = std::size_t(nz) * std::size_t(ny) * std::size_t(nx);
  if (values.size() != expected)
    throw std::invalid_argument("depth_average: " + std::to_string(values.size()) +
                                " values for a (" + std::to_string(nz) + ", " + std::to_string(ny) +
                                ", " + std::to_string(nx) + ") field");
  Field2D out = Field2D::filled(nx, nz, x0, z0, dx, dz);
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      double sum = 0.0;
      for (int j = 0; j < ny; ++j) sum += values[(std::size_t(k) * ny + j) * nx + i];
      out(k, i) = sum / ny;
    }
  return out;
}

Field2D depth_average(const GridField& field, int component) {
  if (component < 0 || component >= field.components)
    throw std::invalid_argument("depth_average: component " + std::to_string(component) +
                                " of a field with " + std::to_string(field.components));
  const auto& g = field.grid;
  const int nx = g.cells[0], ny = g.cells[1], nz = g.cells[2];
  if (ny <= 0) throw std::invalid_argument("depth_average: no cells in y");
  Field2D out = Field2D::filled(nx, nz, g.origin.x(), g.origin.z(), g.spacing.x(), g.spacing.z());
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      double sum = 0.0;
      for (int j = 0; j < ny; ++j) sum += field(i, j, k, component);
      out(k, i) = sum / ny;
    }
  return out;
}

}  // namespace vb::analysis
