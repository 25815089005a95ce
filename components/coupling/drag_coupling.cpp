#include "components/coupling/drag_coupling.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "components/coupling/interpolation.hpp"
#include "components/coupling/threads.hpp"

namespace vb::gas {

DragCoupling::DragCoupling(const BoundaryLayout& layout) : layout_(layout) {
  const StaggeredGrid& g = layout_.grid();
  const int H = g.halo();
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      const int nodes = g.n(d) + (c == d ? 1 : 0);
      auto& tab = images_[c][d];
      tab.resize(std::size_t(nodes + 2 * H));
      for (int n = -H; n < nodes + H; ++n) {
        Image im{n, 1.0, 0.0, false};
        if (n < layout_.core_lo(c, d) || n > layout_.core_hi(c, d)) {
          const NodeImage r = layout_.face_image(c, d, n);
          im = {r.image, r.sign, r.wall_factor, false};
        }
        im.active = im.node >= layout_.active_lo(c, d) && im.node <= layout_.active_hi(c, d);
        tab[std::size_t(n + H)] = im;
      }
    }
}

CouplingTotals DragCoupling::apply(const GasFields& gas, const GasProperties& props,
                                   double wall_velocity_z, const DragSettings& s,
                                   const ParticleView& particles, std::span<Eigen::Vector3d> force,
                                   InterphaseExchange* exchange, double weight) const {
  const std::size_t n = particles.position.size();
  if (n == 0) return {};  // no forces to write, nothing to add (a rank without particles)
  const int threads = coupling_threads(s.threads, n);
  for (int c = 0; c < 3; ++c) interleave(gas.velocity[c].values, gas.pressure_gradient[c].values, gas_pairs_[std::size_t(c)]);
  interleave(gas.void_fraction.values, gas.density.values, gas_pairs_[3]);
  if (exchange && int(reaction_.size()) < threads) reaction_.resize(std::size_t(threads));
  if (threads == 1) {
    // The reaction is added to what the exchange holds, in the exchange's own order of
    // operations (copied in as pairs, and back): bitwise the sums of the separate fields.
    if (!exchange) return apply_range(gas, props, wall_velocity_z, s, particles, force, nullptr, weight, 0, n);
    ReactionPairs& mine = reaction_[0];
    for (int c = 0; c < 3; ++c) interleave(exchange->coefficient[c].values, exchange->source[c].values, mine[std::size_t(c)]);
    const CouplingTotals tot = apply_range(gas, props, wall_velocity_z, s, particles, force, &mine, weight, 0, n);
    for (int c = 0; c < 3; ++c) {
      double* K = exchange->coefficient[c].values.data();
      double* S = exchange->source[c].values.data();
      const ValuePair* ks = mine[std::size_t(c)].data();
      for (std::size_t q = 0; q < exchange->coefficient[c].values.size(); ++q) {
        K[q] = ks[q][0];
        S[q] = ks[q][1];
      }
    }
    return tot;
  }
  // Deterministic for a fixed thread count: thread t takes the contiguous particles
  // [n t / T, n (t + 1) / T) into its own totals and, for the reaction, its own zeroed pairs; the
  // pairs are then added to `exchange` node by node in thread order, so no sum depends on
  // scheduling. Forces need nothing: each particle writes only its own.
  std::vector<CouplingTotals> part(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const std::size_t b = n * std::size_t(t) / std::size_t(threads);
    const std::size_t e = n * std::size_t(t + 1) / std::size_t(threads);
    ReactionPairs* mine = nullptr;
    if (exchange) {
      mine = &reaction_[std::size_t(t)];
      for (int c = 0; c < 3; ++c) (*mine)[std::size_t(c)].assign(exchange->coefficient[c].values.size(), ValuePair{0.0, 0.0});
    }
    part[std::size_t(t)] = apply_range(gas, props, wall_velocity_z, s, particles, force, mine, weight, b, e);
#pragma omp barrier
    if (exchange) {
      for (int c = 0; c < 3; ++c) {
        const std::size_t m = exchange->coefficient[c].values.size();
        double* K = exchange->coefficient[c].values.data();
        double* S = exchange->source[c].values.data();
#pragma omp for schedule(static)
        for (std::size_t q = 0; q < m; ++q) {
          double k = K[q], src = S[q];
          for (int u = 0; u < threads; ++u) {
            const ValuePair ks = reaction_[std::size_t(u)][std::size_t(c)][q];
            k += ks[0];
            src += ks[1];
          }
          K[q] = k;
          S[q] = src;
        }
      }
    }
  }
  CouplingTotals tot;
  for (const CouplingTotals& p : part) {
    tot.drag += p.drag;
    tot.pressure += p.pressure;
    tot.to_boundaries += p.to_boundaries;
  }
  return tot;
}

CouplingTotals DragCoupling::apply_range(const GasFields& gas, const GasProperties& props,
                                         double wall_velocity_z, const DragSettings& s,
                                         const ParticleView& particles,
                                         std::span<Eigen::Vector3d> force,
                                         ReactionPairs* reaction, double weight,
                                         std::size_t begin, std::size_t end) const {
  // Tangential lattices stop at their interior nodes along no-slip axes (DragSettings::near_walls);
  // interpolation and reaction share the weights, so the exchange still balances to round-off.
  std::array<std::array<bool, 3>, 3> interior_only{};
  if (s.near_walls == NearWallInterpolation::nearest_interior)
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 2; ++d) interior_only[c][d] = d != c && layout_.kind(d) == AxisKind::no_slip;
  const StencilMaker make(layout_.grid(), interior_only, s.interpolation_filter_width);
  // Square-filter stencils hold 1 to 8 nodes of nonzero weight (about 2 on average), but the loops
  // visit all eight: a zero weight adds +0, which changes no sum, and a loop over a random number
  // of nodes mispredicts its exit (measured slower, 22 Dec). The template argument only picks
  // the weights.
  if (make.square_filter())
    return particle_loop<true>(gas, props, wall_velocity_z, s, make, particles, force, reaction, weight, begin, end);
  return particle_loop<false>(gas, props, wall_velocity_z, s, make, particles, force, reaction, weight, begin, end);
}

template <bool SquareFilter>
CouplingTotals DragCoupling::particle_loop(const GasFields& gas, const GasProperties& props,
                                           double wall_velocity_z, const DragSettings& s,
                                           const StencilMaker& make, const ParticleView& particles,
                                           std::span<Eigen::Vector3d> force,
                                           ReactionPairs* reaction, double weight,
                                           std::size_t begin, std::size_t end) const {
  const StaggeredGrid& g = layout_.grid();
  const int H = g.halo();
  const double inv_vf = 1.0 / g.cell_volume();
  constexpr double four_thirds_pi = 4.0 / 3.0 * std::numbers::pi;
  // Stencils whose eight nodes are all momentum unknowns need no boundary images.
  int lo[3][3], hi[3][3];
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      lo[c][d] = layout_.active_lo(c, d);
      hi[c][d] = layout_.active_hi(c, d) - 1;
    }
  const ValuePair* const u_dp[3] = {gas_pairs_[0].data(), gas_pairs_[1].data(), gas_pairs_[2].data()};
  const ValuePair* const eps_rho = gas_pairs_[3].data();
  const LatticeStrides stride[4] = {make.strides(0), make.strides(1), make.strides(2), make.strides(3)};
  CouplingTotals tot;
  ParticleStencils st;
  for (std::size_t p = begin; p < end; ++p) {
    const Eigen::Vector3d& x = particles.position[p];
    const Eigen::Vector3d& up = particles.velocity[p];
    const double r = particles.radius[p];
    const double vp = four_thirds_pi * r * r * r;

    make.make<SquareFilter>(x, st);
    const Stencil8* const fst = st.face;
    Eigen::Vector3d ug, gp;
    for (int c = 0; c < 3; ++c) {
      const ValuePair v = apply_stencil(u_dp[c], fst[c], stride[c]);
      ug[c] = v[0];
      gp[c] = v[1];
    }
    const ValuePair er = apply_stencil(eps_rho, st.cell, stride[3]);
    const double eps = er[0], rho = er[1];
    const Eigen::Vector3d slip = ug - up;
    const double beta = drag_beta(s.law, eps, rho, 2.0 * r, slip.norm(), props.viscosity);
    const double bv = beta * vp;
    const Eigen::Vector3d fd = bv * slip;
    const Eigen::Vector3d fp =
        s.pressure_gradient_force ? Eigen::Vector3d(-vp * gp) : Eigen::Vector3d::Zero();
    force[p] = fd + fp;
    tot.drag += fd;
    tot.pressure += fp;
    if (!reaction) continue;

    // Reaction on the same stencil nodes, ghosts mapped to their images.
    for (int c = 0; c < 3; ++c) {
      ValuePair* const KS = (*reaction)[std::size_t(c)].data();
      const double kk = weight * bv * inv_vf;
      const double ss = kk * up[c];
      const auto& f0 = st.face_first[std::size_t(c)];
      if (f0[0] >= lo[c][0] && f0[0] <= hi[c][0] && f0[1] >= lo[c][1] && f0[1] <= hi[c][1] &&
          f0[2] >= lo[c][2] && f0[2] <= hi[c][2]) {
        deposit_stencil(KS, fst[c], stride[c], ValuePair{kk, ss});
        continue;
      }
      // Near a boundary: each axis's two stencil nodes and their images (separable), composed
      // per node in the order of the halo fill (z outermost).
      const GridField& lattice = gas.velocity[c];  // the reaction's layout
      const Image* im[3];
      for (int d = 0; d < 3; ++d) im[d] = &images_[c][d][std::size_t(f0[d] + H)];
      for (int kc = 0; kc < 2; ++kc)
        for (int jb = 0; jb < 2; ++jb)
          for (int ia = 0; ia < 2; ++ia) {
            const double ww = fst[c].weight[ia + 2 * jb + 4 * kc];
            if (ww == 0.0) continue;
            const Image* node[3] = {&im[0][ia], &im[1][jb], &im[2][kc]};
            double sign = 1.0, wf = 0.0;
            for (int d = 2; d >= 0; --d) {
              wf += sign * node[d]->wall_factor;
              sign *= node[d]->sign;
            }
            const int m[3] = {node[0]->node, node[1]->node, node[2]->node};
            const double constant = wf * wall_velocity_z;
            if (node[0]->active && node[1]->active && node[2]->active) {
              ValuePair& ks = KS[lattice.index(m[0], m[1], m[2])];
              ks[0] += weight * ww * sign * bv * inv_vf;
              ks[1] += weight * ww * bv * (up[c] - constant) * inv_vf;
            } else {
              tot.to_boundaries[c] -=
                  ww * bv * (sign * gas.velocity[c](m[0], m[1], m[2]) + constant - up[c]);
            }
          }
    }
  }
  return tot;
}

Eigen::Vector3d gas_momentum_from_exchange(const BoundaryLayout& layout,
                                           const InterphaseExchange& e, const GasFields& gas) {
  const StaggeredGrid& g = layout.grid();
  const double vf = g.cell_volume();
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int c = 0; c < 3; ++c)
    for (int k = layout.active_lo(c, 2); k <= layout.active_hi(c, 2); ++k)
      for (int j = layout.active_lo(c, 1); j <= layout.active_hi(c, 1); ++j)
        for (int i = layout.active_lo(c, 0); i <= layout.active_hi(c, 0); ++i)
          m[c] +=
              vf * (e.source[c](i, j, k) - e.coefficient[c](i, j, k) * gas.velocity[c](i, j, k));
  return m;
}

void make_explicit(InterphaseExchange& e, const GasFields& gas) {
  for (int c = 0; c < 3; ++c) {
    for (std::size_t q = 0; q < e.source[c].values.size(); ++q) {
      e.source[c].values[q] -= e.coefficient[c].values[q] * gas.velocity[c].values[q];
      e.coefficient[c].values[q] = 0.0;
    }
  }
}

void DragAccumulator::average_into(InterphaseExchange& out) const {
  const double inv = time_ > 0.0 ? 1.0 / time_ : 0.0;
  for (int c = 0; c < 3; ++c) {
    out.coefficient[c].values = sum_.coefficient[c].values;
    out.source[c].values = sum_.source[c].values;
    for (double& v : out.coefficient[c].values) v *= inv;
    for (double& v : out.source[c].values) v *= inv;
  }
}

}  // namespace vb::gas
