#include "components/gas/boundary.hpp"

#include <algorithm>
#include <stdexcept>

namespace vb::gas {

namespace {

AxisKind side_kind(SideWall w) {
  switch (w) {
    case SideWall::no_slip:
      return AxisKind::no_slip;
    case SideWall::free_slip:
      return AxisKind::free_slip;
    case SideWall::periodic:
      return AxisKind::periodic;
  }
  return AxisKind::no_slip;
}

int wrap(int n, int N) {
  const int m = n % N;
  return m < 0 ? m + N : m;
}

}  // namespace

BoundaryLayout::BoundaryLayout(const StaggeredGrid& grid, SideWall x, SideWall y) : grid_(grid) {
  kind_[0] = side_kind(x);
  kind_[1] = side_kind(y);
  kind_[2] = AxisKind::inlet_outlet;
}

std::size_t BoundaryLayout::unknowns(int c) const {
  std::size_t n = 1;
  for (int d = 0; d < 3; ++d) n *= std::size_t(std::max(0, count(c, d)));
  return n;
}

NodeImage BoundaryLayout::face_image(int c, int d, int n) const {
  const int N = grid_.n(d);
  NodeImage r;
  const int lo = core_lo(c, d), hi = core_hi(c, d);
  // Compose single reflections until the node is inside the core range (only tiny grids
  // need more than one).
  for (int guard = 0; (n < lo || n > hi) && guard < 64; ++guard) {
    double s = 1.0, wf = 0.0;
    if (kind_[d] == AxisKind::periodic) {
      n = wrap(n, N);
    } else if (c == d) {
      if (kind_[d] == AxisKind::inlet_outlet) {
        n = n < 0 ? 0 : N;  // inlet ghosts copy the inlet face, outlet ghosts the outlet face
      } else {
        n = n < 0 ? -n : 2 * N - n;  // wall-normal velocity is odd about the wall
        s = -1.0;
      }
    } else {
      const bool below = n < 0;
      n = below ? -1 - n : 2 * N - 1 - n;
      switch (kind_[d]) {
        case AxisKind::no_slip:
          s = -1.0;
          wf = c == 2 ? 2.0 : 0.0;  // walls move only along z
          break;
        case AxisKind::free_slip:
          s = 1.0;
          break;
        case AxisKind::inlet_outlet:
          s = below ? -1.0 : 1.0;
          break;  // no tangential inflow
        case AxisKind::periodic:
          break;
      }
    }
    // So far value = sign u[m] + wall_factor U, and u[m] = s u[n] + wf U.
    r.wall_factor += r.sign * wf;
    r.sign *= s;
  }
  r.image = n;
  return r;
}

int BoundaryLayout::cell_image(int d, int n, bool& outlet) const {
  const int N = grid_.n(d);
  outlet = false;
  for (int guard = 0; (n < 0 || n >= N) && guard < 64; ++guard) {
    if (kind_[d] == AxisKind::periodic) {
      n = wrap(n, N);
    } else {
      if (d == 2 && n >= N) outlet = !outlet;  // an odd number of outlet reflections
      n = n < 0 ? -1 - n : 2 * N - 1 - n;
    }
  }
  return n;
}

BoundaryValues evaluate_boundaries(const BoundaryConditions& bc, double t) {
  BoundaryValues v;
  v.inlet_superficial_velocity =
      bc.inlet_superficial_velocity ? bc.inlet_superficial_velocity(t) : 0.0;
  v.wall_velocity_z = bc.wall_velocity_z ? bc.wall_velocity_z(t) : 0.0;
  v.outlet_pressure = bc.outlet_pressure;
  return v;
}

namespace {

inline int image_index(const NodeImage& im) { return im.image; }
struct CellImage {
  int image = 0;
  bool outlet = false;
};
inline int image_index(const CellImage& im) { return im.image; }

// Visits every node of a lattice with extents lo..hi (inclusive, per axis) that lies outside
// the core along axis d but inside it along the axes after d (the sequential x, y, z fill
// composes corner ghosts). f(n_d, flat index, offset to the node's image) for each node, where
// image(n_d) gives the image's index along d and whatever else the fill needs: it depends on
// n_d only, so it is evaluated once per ghost plane rather than once per node.
template <class Image, class F>
void for_halo_along(const GridField& u, int d, const int lo[3], const int hi[3], const int core_lo[3],
                    const int core_hi[3], const NodeWindow& window, Image&& image, F&& f) {
  int a0[3], a1[3];
  for (int e = 0; e < 3; ++e) {
    if (e < d) {
      a0[e] = lo[e];
      a1[e] = hi[e];
    } else {
      a0[e] = core_lo[e];
      a1[e] = core_hi[e];
    }
  }
  // Flat strides of the three axes (component 0 of each node, as GridField::operator()).
  const std::ptrdiff_t o = std::ptrdiff_t(u.index(0, 0, 0));
  const std::ptrdiff_t st[3] = {std::ptrdiff_t(u.index(1, 0, 0)) - o, std::ptrdiff_t(u.index(0, 1, 0)) - o,
                                std::ptrdiff_t(u.index(0, 0, 1)) - o};
  const std::ptrdiff_t stride_d = st[d];
  // The two ghost slabs along d. A node's image lies in the core along d, so no node of this
  // pass reads another one of it and the order of the visits does not matter.
  for (int side = 0; side < 2; ++side) {
    const int n0 = side == 0 ? lo[d] : core_hi[d] + 1;
    const int n1 = side == 0 ? core_lo[d] - 1 : hi[d];
    for (int nd = n0; nd <= n1; ++nd) {
      const auto im = image(nd);
      const std::ptrdiff_t to_image = std::ptrdiff_t(image_index(im) - nd) * stride_d;
      int b0[3] = {a0[0], a0[1], a0[2]}, b1[3] = {a1[0], a1[1], a1[2]};
      b0[d] = b1[d] = nd;
      window.clip(b0, b1);
      for (int k = b0[2]; k <= b1[2]; ++k)
        for (int j = b0[1]; j <= b1[1]; ++j) {
          const std::size_t q = u.index(b0[0], j, k);
          for (int i = 0; i <= b1[0] - b0[0]; ++i) f(im, q + std::size_t(i * st[0]), to_image);
        }
    }
  }
}

}  // namespace

void fill_cell_halo(const BoundaryLayout& b, GridField& f, CellHalo kind, double outlet_pressure, NodeWindow window) {
  const StaggeredGrid& g = b.grid();
  const int h = f.grid.halo;
  int lo[3], hi[3], clo[3], chi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = -h;
    hi[d] = g.n(d) + h - 1;
    clo[d] = 0;
    chi[d] = g.n(d) - 1;
  }
  double* v = f.values.data();
  for (int d = 0; d < 3; ++d) {
    auto image = [&](int n) {
      CellImage im;
      im.image = b.cell_image(d, n, im.outlet);
      return im;
    };
    for_halo_along(f, d, lo, hi, clo, chi, window, image, [&](const CellImage& im, std::size_t q, std::ptrdiff_t to) {
      const double x = v[std::ptrdiff_t(q) + to];
      v[q] = (im.outlet && kind == CellHalo::pressure) ? 2.0 * outlet_pressure - x : x;
    });
  }
}

void fill_velocity_halo(const BoundaryLayout& b, int c, GridField& u, const BoundaryValues& v,
                        const GridField& eps, NodeWindow window) {
  const StaggeredGrid& g = b.grid();
  const int h = u.grid.halo;
  int lo[3], hi[3], clo[3], chi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = -h;
    hi[d] = u.grid.cells[d] + h - 1;
    clo[d] = b.core_lo(c, d);
    chi[d] = b.core_hi(c, d);
  }
  // Fixed core nodes first: wall-normal velocity and the inlet.
  // (They lie on the first and last plane of the core along c.)
  for (int plane : {clo[c], chi[c]}) {
    int a0[3] = {clo[0], clo[1], clo[2]}, a1[3] = {chi[0], chi[1], chi[2]};
    a0[c] = a1[c] = plane;
    if (!b.is_fixed(c, c, plane) && !b.is_inlet(c, c, plane)) continue;
    window.clip(a0, a1);
    for (int k = a0[2]; k <= a1[2]; ++k)
      for (int j = a0[1]; j <= a1[1]; ++j)
        for (int i = a0[0]; i <= a1[0]; ++i) {
          const int n[3] = {i, j, k};
          if (b.is_fixed(c, c, n[c])) u(i, j, k) = 0.0;
          if (b.is_inlet(c, c, n[c])) u(i, j, k) = v.inlet_superficial_velocity / eps(i, j, 0);
        }
    if (clo[c] == chi[c]) break;
  }
  (void)g;
  double* x = u.values.data();
  for (int d = 0; d < 3; ++d) {
    auto image = [&](int n) { return b.face_image(c, d, n); };
    for_halo_along(u, d, lo, hi, clo, chi, window, image, [&](const NodeImage& im, std::size_t q, std::ptrdiff_t to) {
      x[q] = im.sign * x[std::ptrdiff_t(q) + to] + im.wall_factor * v.wall_velocity_z;
    });
  }
}

void fill_gradient_halo(const BoundaryLayout& b, int c, GridField& f) {
  const int h = f.grid.halo;
  int lo[3], hi[3], clo[3], chi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = -h;
    hi[d] = f.grid.cells[d] + h - 1;
    clo[d] = b.core_lo(c, d);
    chi[d] = b.core_hi(c, d);
  }
  // Boundary faces take the value of their active neighbour (zero-order extrapolation).
  const int N = b.grid().n(c);
  const bool periodic = b.kind(c) == AxisKind::periodic;
  if (!periodic) {
    for (int plane : {clo[c], chi[c]}) {
      int a0[3] = {clo[0], clo[1], clo[2]}, a1[3] = {chi[0], chi[1], chi[2]};
      a0[c] = a1[c] = plane;
      for (int k = a0[2]; k <= a1[2]; ++k)
        for (int j = a0[1]; j <= a1[1]; ++j)
          for (int i = a0[0]; i <= a1[0]; ++i) {
            int n[3] = {i, j, k};
            const bool fixed = b.is_fixed(c, c, n[c]) || b.is_inlet(c, c, n[c]);
            if (!fixed) continue;
            const int from = n[c] == 0 ? 1 : N - 1;
            if (from < b.active_lo(c, c) || from > b.active_hi(c, c)) {
              f(i, j, k) = 0.0;
              continue;
            }
            n[c] = from;
            f(i, j, k) = f(n[0], n[1], n[2]);
          }
      if (clo[c] == chi[c]) break;
    }
  }
  double* x = f.values.data();
  for (int d = 0; d < 3; ++d) {
    auto image = [&](int n) { return b.face_image(c, d, n); };
    for_halo_along(f, d, lo, hi, clo, chi, NodeWindow{}, image,
                   [&](const NodeImage&, std::size_t q, std::ptrdiff_t to) { x[q] = x[std::ptrdiff_t(q) + to]; });
  }
}

}  // namespace vb::gas
