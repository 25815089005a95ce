#pragma once
// Boundary conditions of the gas and the ghost-node rules that implement them.
//
//   bottom (z = 0): velocity inlet, superficial velocity U(t) along +z, zero tangential velocity;
//                   the interstitial face velocity is U / eps of the first cell.
//   top (z = H):    pressure outlet, p = outlet_pressure exactly on the top face (ghost cell
//                   p_g = 2 p_out - p_P), zero normal gradient for the velocities.
//   x and y walls:  no-slip (default; optional tangential wall velocity along z, e.g. the
//                   oscillating side walls of the paper's Method 4), free-slip, or periodic.
//
// One set of rules serves both the halo fill (explicit terms, TVD upwind values, interpolation
// to particles) and the links of the implicit matrices, so the two can never disagree.
#include <algorithm>
#include <array>
#include <functional>

#include "components/gas/fields.hpp"

namespace vb::gas {

enum class SideWall { no_slip, free_slip, periodic };

struct BoundaryConditions {
  std::function<double(double)> inlet_superficial_velocity;  // U(t), m/s; empty means 0
  double outlet_pressure = 101325.0;                         // Pa
  SideWall x_walls = SideWall::no_slip;
  SideWall y_walls = SideWall::no_slip;
  std::function<double(double)> wall_velocity_z;  // tangential velocity of the x/y walls; empty = 0
};

// The time-dependent boundary data at one instant.
struct BoundaryValues {
  double inlet_superficial_velocity = 0.0;
  double wall_velocity_z = 0.0;
  double outlet_pressure = 101325.0;
};

enum class AxisKind { no_slip, free_slip, periodic, inlet_outlet };

// A ghost node expressed through a node inside the core range: value = sign * u[image] + constant
// (constant = wall_factor * wall_velocity_z).
struct NodeImage {
  int image = 0;
  double sign = 1.0;
  double wall_factor = 0.0;
};

class BoundaryLayout {
 public:
  BoundaryLayout() = default;
  BoundaryLayout(const StaggeredGrid& grid, SideWall x, SideWall y);

  const StaggeredGrid& grid() const { return grid_; }
  AxisKind kind(int axis) const { return kind_[axis]; }

  // Nodes of lattice c along axis d that are unknowns of the momentum equation ...
  int active_lo(int c, int d) const { return c == d && kind_[d] != AxisKind::periodic ? 1 : 0; }
  int active_hi(int c, int d) const {  // inclusive
    const int n = grid_.n(d);
    if (c != d || kind_[d] == AxisKind::periodic) return n - 1;
    return kind_[d] == AxisKind::inlet_outlet ? n : n - 1;
  }
  // ... and the core range: active nodes plus the boundary faces that hold fixed values.
  int core_lo(int c, int d) const { return 0; }
  int core_hi(int c, int d) const {
    return c == d && kind_[d] != AxisKind::periodic ? grid_.n(d) : grid_.n(d) - 1;
  }
  // A fixed core node: the wall-normal velocity (0) or the inlet.
  bool is_fixed(int c, int d, int n) const {
    return c == d && kind_[d] != AxisKind::periodic &&
           (n == 0 || (n == grid_.n(d) && kind_[d] != AxisKind::inlet_outlet));
  }
  bool is_inlet(int c, int d, int n) const {
    return c == d && kind_[d] == AxisKind::inlet_outlet && n == 0;
  }
  // Image of a node outside the core range along d (applied repeatedly until inside).
  NodeImage face_image(int c, int d, int n) const;
  // Image of a cell outside 0..N-1 along d; `outlet` is set for cells above the top face.
  int cell_image(int d, int n, bool& outlet) const;

  // Index of an active node of lattice c in its linear system, and the system size.
  std::size_t unknowns(int c) const;
  std::size_t unknown_index(int c, int i, int j, int k) const {
    const int ix = i - active_lo(c, 0), iy = j - active_lo(c, 1), iz = k - active_lo(c, 2);
    return (std::size_t(iz) * std::size_t(count(c, 1)) + std::size_t(iy)) *
               std::size_t(count(c, 0)) +
           std::size_t(ix);
  }
  int count(int c, int d) const { return active_hi(c, d) - active_lo(c, d) + 1; }
  bool is_active(int c, int i, int j, int k) const {
    const int n[3] = {i, j, k};
    for (int d = 0; d < 3; ++d)
      if (n[d] < active_lo(c, d) || n[d] > active_hi(c, d)) return false;
    return true;
  }

 private:
  StaggeredGrid grid_;
  AxisKind kind_[3] = {AxisKind::no_slip, AxisKind::no_slip, AxisKind::inlet_outlet};
};

BoundaryValues evaluate_boundaries(const BoundaryConditions& bc, double t);

// Ghost layers of a cell field: periodic wrap, zero gradient at walls and the inlet, and at the
// outlet either zero gradient (scalars) or odd reflection about the outlet pressure.
enum class CellHalo { zero_gradient, pressure };

// The nodes a fill touches, [lo[d], hi[d]) along each axis (ghost layers included: an index may
// be negative or past the last cell): a rank of the gas's split fills only its window, whose
// nodes are current (gas_solver.cpp). A ghost's image lies in the same layers as the ghost
// along the other axes and in the core next to the ghost layer along its own, so the window's
// ghosts read only the window (a box split along x refuses a periodic x, whose images would lie
// across the box).
struct NodeWindow {
  static constexpr int kUnbounded = 1 << 28;
  std::array<int, 3> lo{-kUnbounded, -kUnbounded, -kUnbounded}, hi{kUnbounded, kUnbounded, kUnbounded};
  bool bounded(int d) const { return lo[std::size_t(d)] > -kUnbounded || hi[std::size_t(d)] < kUnbounded; }
  // b0/b1 (inclusive node ranges per axis) cut to the window.
  void clip(int b0[3], int b1[3]) const {
    for (int d = 0; d < 3; ++d) {
      b0[d] = std::max(b0[d], lo[std::size_t(d)]);
      b1[d] = std::min(b1[d], hi[std::size_t(d)] - 1);
    }
  }
};
void fill_cell_halo(const BoundaryLayout& b, GridField& f, CellHalo kind, double outlet_pressure, NodeWindow window = {});

// Ghost and fixed nodes of the face lattice of velocity component c. `void_fraction` (halo
// filled) gives the inlet's interstitial velocity U / eps.
void fill_velocity_halo(const BoundaryLayout& b, int c, GridField& u, const BoundaryValues& v,
                        const GridField& void_fraction, NodeWindow window = {});

// Ghost and boundary nodes of a face-lattice gradient field (the pressure gradient read by the
// particles): boundary faces copy their active neighbour, ghosts are even images, periodic wraps.
void fill_gradient_halo(const BoundaryLayout& b, int c, GridField& f);

}  // namespace vb::gas
