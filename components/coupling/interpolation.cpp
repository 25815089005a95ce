#include "components/coupling/interpolation.hpp"

#include "components/coupling/threads.hpp"

#include <omp.h>

#include <algorithm>

namespace vb::gas {

TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x,
                                 const std::array<bool, 3>& interior_only) {
  return lattice_weights(g, c, x, interior_only, 0.0);
}

TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x,
                                 const std::array<bool, 3>& interior_only, double filter_width) {
  const GridSpec& cs = g.cells();
  double s[3];
  for (int d = 0; d < 3; ++d) {
    const int nodes = cs.cells[d] + (d == c ? 1 : 0);
    double lo = -double(cs.halo), hi = double(nodes - 1 + cs.halo) - 1e-9;
    if (interior_only[d]) lo = 0.0, hi = double(nodes - 1);
    s[d] = std::clamp((x[d] - cs.origin[d]) / cs.spacing[d] - (d == c ? 0.0 : 0.5), lo, hi);
  }
  if (filter_width <= 0.0) return trilinear_weights(s[0], s[1], s[2]);
  TrilinearWeights t;
  for (int d = 0; d < 3; ++d) {
    LinearWeights l = square_filter_weights(s[d], 0.5 * filter_width / cs.spacing[d]);
    // Keep the two-node stencil inside the lattice and its halo (the clamp above bounds s).
    const int nodes = cs.cells[d] + (d == c ? 1 : 0);
    const int last_first = interior_only[d] ? nodes - 2 : nodes - 2 + cs.halo;
    if (l.first > last_first) l = {last_first, {l.w[1], l.w[0]}};  // all weight on the upper node
    t.first[d] = l.first;
    t.w[d] = l.w;
  }
  return t;
}

TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x) {
  return lattice_weights(g, c, x, {false, false, false});
}

GasSample sample_gas(const StaggeredGrid& g, const GasFields& f, const Eigen::Vector3d& x) {
  GasSample s;
  for (int c = 0; c < 3; ++c) {
    const FlatStencil st = flat_stencil(f.velocity[c], lattice_weights(g, c, x));
    s.velocity[c] = apply_stencil(f.velocity[c].values.data(), st);
    s.pressure_gradient[c] = apply_stencil(f.pressure_gradient[c].values.data(), st);
  }
  const FlatStencil st = flat_stencil(f.void_fraction, lattice_weights(g, -1, x));
  s.void_fraction = apply_stencil(f.void_fraction.values.data(), st);
  s.density = apply_stencil(f.density.values.data(), st);
  return s;
}

void sample_gas(const StaggeredGrid& g, const GasFields& f, std::span<const Eigen::Vector3d> x,
                std::span<GasSample> out, int threads) {
  // Each particle writes only its own sample: any thread count gives bitwise the same result.
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
  const int nt = coupling_threads(threads, x.size());
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
  for (std::ptrdiff_t p = 0; p < n; ++p) out[std::size_t(p)] = sample_gas(g, f, x[std::size_t(p)]);
}

}  // namespace vb::gas
