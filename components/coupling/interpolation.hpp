#pragma once
// Gas quantities at particle positions by trilinear interpolation on the staggered lattices:
// velocity component a and pressure-gradient component a from the faces normal to a, void
// fraction and density from the cell centres. The fields' halos must hold the boundary ghost
// values (GasSolver keeps them filled), so a particle next to a no-slip wall sees the velocity
// going to zero at the wall. Trilinear interpolation reproduces linear fields exactly.
#include <Eigen/Core>
#include <array>
#include <span>

#include "components/gas/fields.hpp"
#include "components/coupling/kernels/interpolation.hpp"

namespace vb::gas {

struct GasSample {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();           // m/s, interstitial
  Eigen::Vector3d pressure_gradient = Eigen::Vector3d::Zero();  // Pa/m
  double void_fraction = 1.0;
  double density = 0.0;  // kg/m^3
};

// Lattice coordinates of x on the face lattice of component c (c = -1: cell centres), clamped
// so that the 2x2x2 stencil stays inside the halo.
TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x);
// As above, but along the axes marked in `interior_only` the stencil stops at the outermost
// interior node: a particle within half a cell of such a wall sees that node's value (constant
// to the wall) instead of a value interpolated towards the wall's ghost node.
TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x,
                                 const std::array<bool, 3>& interior_only);
// The same stencil with square-filter weights of width `filter_width` (m; must be narrower than
// a cell; kernels/interpolation.hpp square_filter_weights) instead of trilinear ones;
// filter_width = 0 gives the trilinear weights.
TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x,
                                 const std::array<bool, 3>& interior_only, double filter_width);

// The 2x2x2 stencil of lattice weights as flat offsets into a field (all fields of one lattice
// share the layout).
struct FlatStencil {
  std::size_t base = 0;
  std::array<std::ptrdiff_t, 8> offset{};
  std::array<double, 8> weight{};
};

inline FlatStencil flat_stencil(const GridField& f, const TrilinearWeights& w) {
  FlatStencil s;
  s.base = f.index(w.first[0], w.first[1], w.first[2]);
  const std::ptrdiff_t sy = f.stride(0), sz = std::ptrdiff_t(f.stride(0)) * f.stride(1);
  int q = 0;
  for (int kc = 0; kc < 2; ++kc)
    for (int jb = 0; jb < 2; ++jb)
      for (int ia = 0; ia < 2; ++ia, ++q) {
        s.offset[std::size_t(q)] = ia + jb * sy + kc * sz;
        s.weight[std::size_t(q)] = w.w[0][ia] * w.w[1][jb] * w.w[2][kc];
      }
  return s;
}

inline double apply_stencil(const double* v, const FlatStencil& s) {
  double r = 0.0;
  for (std::size_t q = 0; q < 8; ++q) r += s.weight[q] * v[std::ptrdiff_t(s.base) + s.offset[q]];
  return r;
}

GasSample sample_gas(const StaggeredGrid& g, const GasFields& f, const Eigen::Vector3d& x);
// All particles, with `threads` OpenMP threads (0: automatic, coupling/threads.hpp).
void sample_gas(const StaggeredGrid& g, const GasFields& f, std::span<const Eigen::Vector3d> x,
                std::span<GasSample> out, int threads = 0);

}  // namespace vb::gas
