#pragma once
// The staggered (MAC) grid of the gas phase and the fields that live on it.
//
// Cells: uniform, spacing h = (dx, dy, dz), x = bed width, y = depth, z = up. Pressure, density
// and void fraction are cell-centred vb::GridFields. The velocity component along axis a lives
// on the faces normal to a; those faces form their own lattice, stored as a GridField whose
// "cells" are the faces: node n along a sits at origin_a + n h_a (n = 0 .. N_a, both boundary
// faces included) and at cell centres along the other two axes. Every field carries `halo`
// ghost layers (at least 2, for the upwind-upwind value of the TVD scheme) so that a
// distributed solve can exchange them later; the loops run over owned nodes only and read
// neighbours through the halo.
//
// Velocities are interstitial (the u_g of paper eqs. 1-2); the superficial velocity is eps u_g.
#include <Eigen/Core>
#include <array>
#include <stdexcept>

#include "framework/data/grid_field.hpp"

namespace vb::gas {

class StaggeredGrid {
 public:
  StaggeredGrid() = default;
  explicit StaggeredGrid(const GridSpec& cells) : cells_(cells) {
    if (cells_.halo < 2) cells_.halo = 2;
    for (int a = 0; a < 3; ++a) {
      if (cells_.cells[a] < 1 || !(cells_.spacing[a] > 0.0))
        throw std::invalid_argument("gas grid: every axis needs >= 1 cell and a positive spacing");
      GridSpec f = cells_;
      f.origin[a] -= 0.5 * cells_.spacing[a];  // so that "cell centre" n is the face at n h
      f.cells[a] += 1;
      faces_[a] = f;
    }
  }
  const GridSpec& cells() const { return cells_; }
  const GridSpec& faces(int axis) const { return faces_[axis]; }
  int n(int axis) const { return cells_.cells[axis]; }
  double h(int axis) const { return cells_.spacing[axis]; }
  int halo() const { return cells_.halo; }
  double cell_volume() const { return cells_.spacing.prod(); }
  double face_area(int axis) const { return cell_volume() / cells_.spacing[axis]; }
  Eigen::Vector3d extent() const { return Eigen::Vector3d(n(0) * h(0), n(1) * h(1), n(2) * h(2)); }

 private:
  GridSpec cells_;
  std::array<GridSpec, 3> faces_{};
};

// Everything the coupling reads from the gas, and the solver's state.
struct GasFields {
  GridField pressure;                 // Pa, absolute, cell-centred
  GridField density;                  // kg/m^3, cell-centred, from the equation of state
  GridField void_fraction;            // eps_g, cell-centred
  std::array<GridField, 3> velocity;  // m/s, interstitial, component a on faces normal to a
  std::array<GridField, 3> pressure_gradient;  // Pa/m, component a on faces normal to a

  void allocate(const StaggeredGrid& g, double p, double rho) {
    pressure.allocate(g.cells(), 1, p);
    pressure.units = "Pa";
    density.allocate(g.cells(), 1, rho);
    density.units = "kg/m^3";
    void_fraction.allocate(g.cells(), 1, 1.0);
    void_fraction.units = "1";
    for (int a = 0; a < 3; ++a) {
      velocity[a].allocate(g.faces(a), 1, 0.0);
      velocity[a].units = "m/s";
      pressure_gradient[a].allocate(g.faces(a), 1, 0.0);
      pressure_gradient[a].units = "Pa/m";
    }
  }
};

}  // namespace vb::gas
