#include "components/coupling/void_fraction.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "components/coupling/threads.hpp"
#include "components/coupling/kernels/interpolation.hpp"

namespace vb::gas {

namespace {

// A cell index along one axis for a deposit: wrap through periodic sides, clamp elsewhere.
inline int fold_cell(int n, int N, bool periodic) {
  if (n >= 0 && n < N) return n;  // nearly every cell: no integer division
  if (periodic) {
    const int m = n % N;
    return m < 0 ? m + N : m;
  }
  return n < 0 ? 0 : (n >= N ? N - 1 : n);
}

}  // namespace

void deposit_solid_volume(const BoundaryLayout& layout, VoidFractionMethod method,
                          double filter_width, std::span<const Eigen::Vector3d> position,
                          std::span<const double> radius, GridField& solid_volume, int threads) {
  const StaggeredGrid& g = layout.grid();
  if (solid_volume.values.empty() || solid_volume.grid.cells != g.cells().cells)
    solid_volume.allocate(g.cells(), 1, 0.0);
  const std::size_t n = position.size();
  threads = coupling_threads(threads, n);
  if (threads == 1) {
    deposit_range(layout, method, filter_width, position, radius, solid_volume, 0, n);
    return;
  }
  // Deterministic for a fixed thread count: thread t deposits the contiguous particles
  // [n t / T, n (t + 1) / T) into its own zeroed copy of the field, and the copies are added to
  // `solid_volume` cell by cell in thread order. Each particle's volume is still deposited
  // exactly once, so the sum stays conservative to round-off.
  thread_local std::vector<GridField> buffers;
  std::vector<GridField>& buf = buffers;
  if (int(buf.size()) < threads) buf.resize(std::size_t(threads));
  const std::size_t m = solid_volume.values.size();
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    GridField& mine = buf[std::size_t(t)];
    if (mine.values.size() != m || mine.grid.cells != solid_volume.grid.cells)
      mine.allocate(g.cells(), 1, 0.0);
    else
      std::fill(mine.values.begin(), mine.values.end(), 0.0);
    deposit_range(layout, method, filter_width, position, radius, mine,
                  n * std::size_t(t) / std::size_t(threads), n * std::size_t(t + 1) / std::size_t(threads));
#pragma omp barrier
    double* out = solid_volume.values.data();
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < m; ++q) {
      double v = out[q];
      for (int u = 0; u < threads; ++u) v += buf[std::size_t(u)].values[q];
      out[q] = v;
    }
  }
}

void deposit_range(const BoundaryLayout& layout, VoidFractionMethod method, double filter_width,
                   std::span<const Eigen::Vector3d> position, std::span<const double> radius,
                   GridField& solid_volume, std::size_t begin, std::size_t end) {
  const StaggeredGrid& g = layout.grid();
  const double width = method == VoidFractionMethod::centroid ? 0.0 : filter_width;
  int maxc[3];
  bool periodic[3];
  for (int a = 0; a < 3; ++a) {
    maxc[a] = std::min(box_filter_max_cells(width, g.h(a)), 16);
    periodic[a] = layout.kind(a) == AxisKind::periodic;
  }
  const Eigen::Vector3d o = g.cells().origin;
  constexpr double four_thirds_pi = 4.0 / 3.0 * std::numbers::pi;
  const std::ptrdiff_t h = solid_volume.grid.halo, sx = solid_volume.stride(0),
                       sxy = sx * std::ptrdiff_t(solid_volume.stride(1));
  double* const out = solid_volume.values.data();
  if (maxc[0] <= 2 && maxc[1] <= 2 && maxc[2] <= 2 && width <= std::min({g.h(0), g.h(1), g.h(2)})) {
    // A filter no wider than a cell (the paper's 0.5 mm on 2 mm, or centroid deposition): two
    // cells per axis always, the second with fraction zero where the filter lies in one, so the
    // eight adds run without a branch on the particle's place. Bitwise the general loop below:
    // the same products in the same order, and adding +0 changes no (non-negative) volume.
    for (std::size_t p = begin; p < end; ++p) {
      const double r = radius[p];
      const double vol = four_thirds_pi * r * r * r;
      double f[3][2];
      std::ptrdiff_t cell[3][2];
      for (int a = 0; a < 3; ++a) {
        int first;
        box_filter_two_cells(position[p][a] - o[a], width, g.h(a), first, f[a][0], f[a][1]);
        const std::ptrdiff_t step = a == 0 ? 1 : a == 1 ? sx : sxy;
        cell[a][0] = (fold_cell(first, g.n(a), periodic[a]) + h) * step;
        cell[a][1] = (fold_cell(first + 1, g.n(a), periodic[a]) + h) * step;
      }
      for (int c = 0; c < 2; ++c)
        for (int b = 0; b < 2; ++b) {
          const double wzy = vol * f[2][c] * f[1][b];
          double* const row = out + cell[2][c] + cell[1][b];
          row[cell[0][0]] += wzy * f[0][0];
          row[cell[0][1]] += wzy * f[0][1];
        }
    }
    return;
  }
  double fr[3][16];
  int first[3], count[3];
  std::ptrdiff_t at[3][16];  // each axis's cells, folded, as index steps
  for (std::size_t p = begin; p < end; ++p) {
    const double r = radius[p];
    const double vol = four_thirds_pi * r * r * r;
    for (int a = 0; a < 3; ++a) {
      count[a] =
          box_filter_fractions(position[p][a] - o[a], width, g.h(a), first[a], fr[a], maxc[a]);
      const std::ptrdiff_t step = a == 0 ? 1 : a == 1 ? sx : sxy;
      for (int m = 0; m < count[a]; ++m) at[a][m] = (fold_cell(first[a] + m, g.n(a), periodic[a]) + h) * step;
    }
    if ((count[0] | count[1] | count[2]) == 1) {
      // The filter inside one cell (42 % of the particles for 0.5 mm on 2 mm cells): the loop
      // below would add vol * 1 * 1 * 1, which is vol.
      out[at[2][0] + at[1][0] + at[0][0]] += vol;
      continue;
    }
    for (int c = 0; c < count[2]; ++c) {
      for (int b = 0; b < count[1]; ++b) {
        const double wzy = vol * fr[2][c] * fr[1][b];
        double* const row = out + at[2][c] + at[1][b];
        for (int a = 0; a < count[0]; ++a) row[at[0][a]] += wzy * fr[0][a];
      }
    }
  }
}

void smooth_solid_volume(const BoundaryLayout& layout, GridField& v, int passes, double weight) {
  const StaggeredGrid& g = layout.grid();
  const int n[3] = {g.n(0), g.n(1), g.n(2)};
  std::vector<double> next;
  for (int pass = 0; pass < passes; ++pass) {
    next.assign(g.cells().owned_count(), 0.0);
    auto at = [&](int i, int j, int k) { return (std::size_t(k) * n[1] + j) * n[0] + i; };
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) next[at(i, j, k)] = v(i, j, k);
    // Flux through every interior (and periodic) face, applied to both sides: conservative.
    for (int d = 0; d < 3; ++d) {
      const bool periodic = layout.kind(d) == AxisKind::periodic;
      for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
          for (int i = 0; i < n[0]; ++i) {
            int q[3] = {i, j, k};
            q[d] += 1;
            if (q[d] == n[d]) {
              if (!periodic || n[d] == 1) continue;
              q[d] = 0;
            }
            const double flux = weight * (v(q[0], q[1], q[2]) - v(i, j, k));
            next[at(i, j, k)] += flux;
            next[at(q[0], q[1], q[2])] -= flux;
          }
    }
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) v(i, j, k) = next[at(i, j, k)];
  }
}

void void_fraction_from_solid_volume(const StaggeredGrid& g, const GridField& solid, double minimum,
                                     GridField& eps) {
  const double inv_v = 1.0 / g.cell_volume();
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i)
        eps(i, j, k) = std::max(1.0 - solid(i, j, k) * inv_v, minimum);
}

void compute_void_fraction(const BoundaryLayout& layout, const VoidFractionSettings& s,
                           std::span<const Eigen::Vector3d> position,
                           std::span<const double> radius, GridField& solid_volume,
                           GridField& eps, const std::function<void(GridField&)>& combine) {
  const StaggeredGrid& g = layout.grid();
  if (solid_volume.values.empty() || solid_volume.grid.cells != g.cells().cells)
    solid_volume.allocate(g.cells(), 1, 0.0);
  std::fill(solid_volume.values.begin(), solid_volume.values.end(), 0.0);
  deposit_solid_volume(layout, s.method, s.filter_width, position, radius, solid_volume, s.threads);
  if (combine) combine(solid_volume);
  if (s.smoothing_passes > 0)
    smooth_solid_volume(layout, solid_volume, s.smoothing_passes, s.smoothing_weight);
  void_fraction_from_solid_volume(g, solid_volume, s.minimum, eps);
  fill_cell_halo(layout, eps, CellHalo::zero_gradient, 0.0);  // ready for interpolation
}

double owned_sum(const StaggeredGrid& g, const GridField& f) {
  double s = 0.0;
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i) s += f(i, j, k);
  return s;
}

}  // namespace vb::gas
