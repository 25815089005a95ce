#include "components/coupling/interpolation.hpp"

#include "components/coupling/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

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

StencilMaker::StencilMaker(const StaggeredGrid& g, const std::array<std::array<bool, 3>, 3>& interior_only,
                           double filter_width) {
  const GridSpec& cs = g.cells();
  origin_ = cs.origin;
  spacing_ = cs.spacing;
  square_filter_ = filter_width > 0.0;
  for (int d = 0; d < 3; ++d) {
    // The centre-aligned face lattices all stop at interior nodes along d, or none does.
    const bool centre_interior = interior_only[std::size_t((d + 1) % 3)][std::size_t(d)];
    if (interior_only[std::size_t(d)][std::size_t(d)] || interior_only[std::size_t((d + 2) % 3)][std::size_t(d)] != centre_interior)
      throw std::invalid_argument("StencilMaker: interior_only must be the same for the lattices centred along an axis, and false for the one aligned with it");
    for (int v = 0; v < 3; ++v) {
      // Exactly what lattice_weights() uses for a lattice of this alignment.
      const int nodes = cs.cells[d] + (v == 0 ? 1 : 0);
      const bool interior = v == 1 && centre_interior;
      Variant& var = axis_[d].v[v];
      var.lo = -double(cs.halo);
      var.hi = double(nodes - 1 + cs.halo) - 1e-9;
      if (interior) var.lo = 0.0, var.hi = double(nodes - 1);
      var.half_width = filter_width > 0.0 ? 0.5 * filter_width / cs.spacing[d] : 0.0;
      var.last_first = interior ? nodes - 2 : nodes - 2 + cs.halo;
    }
    axis_[d].same_centre = !centre_interior;
  }
  for (int c = 0; c < 4; ++c) {
    const GridSpec& spec = c < 3 ? g.faces(c) : cs;
    lattice_[c] = {spec.halo, spec.cells[0] + 2 * spec.halo, spec.cells[1] + 2 * spec.halo};
  }
}

void interleave(std::span<const double> a, std::span<const double> b, std::vector<ValuePair>& out) {
  if (a.size() != b.size()) throw std::invalid_argument("interleave: the two fields differ in size");
  out.resize(a.size());
  for (std::size_t q = 0; q < a.size(); ++q) out[q] = ValuePair{a[q], b[q]};
}

namespace {

GasSample sample(const StencilMaker& make, const GasFields& f, const Eigen::Vector3d& x) {
  ParticleStencils st;
  make(x, st);
  GasSample s;
  for (int c = 0; c < 3; ++c) {
    const LatticeStrides d = make.strides(c);
    s.velocity[c] = apply_stencil(f.velocity[c].values.data(), st.face[c], d);
    s.pressure_gradient[c] = apply_stencil(f.pressure_gradient[c].values.data(), st.face[c], d);
  }
  s.void_fraction = apply_stencil(f.void_fraction.values.data(), st.cell, make.strides(3));
  s.density = apply_stencil(f.density.values.data(), st.cell, make.strides(3));
  return s;
}

}  // namespace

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
  const StencilMaker make(g, {}, 0.0);
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
  for (std::ptrdiff_t p = 0; p < n; ++p) out[std::size_t(p)] = sample(make, f, x[std::size_t(p)]);
}

}  // namespace vb::gas
