#pragma once
// The small gas grid the coupling unit tests share: 7 x 4 x 9 cells of unequal spacing (2, 1.5,
// 2 mm) with an origin off the axes, so that a mix-up of axes, strides or origin shows up in the
// stencils, and an inlet so the solver can be built.
#include <Eigen/Core>

#include "components/gas/gas_solver.hpp"

namespace vb::test_support {

inline vb::gas::GasConfig skewed_coupling_grid() {
  vb::gas::GasConfig c;
  c.grid.cells = {7, 4, 9};
  c.grid.spacing = Eigen::Vector3d(2e-3, 1.5e-3, 2e-3);
  c.grid.origin = Eigen::Vector3d(-1e-3, 0.0, 2e-3);
  c.boundaries.inlet_superficial_velocity = [](double) { return 0.3; };
  return c;
}

}  // namespace vb::test_support
