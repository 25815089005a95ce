#pragma once
// The run kernel for a vector width W (row_kernels.hpp). Included by one translation unit
// per instruction set, each compiled with FMA contraction off; everything here has internal
// linkage, so the linker cannot hand one variant's code to another.
#include <cstdint>
#include <cstring>

#include "components/gas/row_kernels.hpp"
#include "framework/core/simd.hpp"

namespace vb::gas {
namespace {

template <int W> using Lanes = vb::simd::Lanes<W>;

template <int W>
inline typename Lanes<W>::value load(const double* p) {
  typename Lanes<W>::value v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <int W>
inline void store(double* p, typename Lanes<W>::value v) {
  std::memcpy(p, &v, sizeof v);
}

// The links in kLinkAxis / kLinkSide order (-x, +x, -y, +y, -z, +z) and where each sits in a
// plain row's seven entries (as gas_solver.cpp's kPos).
constexpr int kAxis[6] = {0, 0, 1, 1, 2, 2};
constexpr int kSide[6] = {-1, 1, -1, 1, -1, 1};
constexpr int kPos[6] = {2, 4, 1, 5, 0, 6};

template <int W>
double assemble_run(const MomentumRowFields& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node0,
                  std::size_t cell0) {
  using V = typename Lanes<W>::value;
  using M = typename Lanes<W>::mask;
  const V zero = V{} + 0.0, negzero = -zero;  // +0.0 and -0.0 in every lane
  V vmax = zero;
  const V half = zero + 0.5;
  const double third_area = a.viscosity / 3.0 * a.area;  // as momentum_explicit_source rounds it
  const M abs_mask = M{} + std::int64_t(0x7fffffffffffffffLL);
  const int len = pat.length;
  for (std::size_t g = 0; g < n; g += W) {
    const std::size_t r = r0 + g, nd = node0 + g, R = cell0 + g, L = R - std::size_t(a.cell_stride);
    const double* u = a.u + nd;
    // face_mean, momentum_time_coefficient and momentum_explicit_source, lane by lane.
    const V eps_f = half * (load<W>(a.eps + L) + load<W>(a.eps + R));
    const V rho_f = half * (load<W>(a.rho + L) + load<W>(a.rho + R));
    const V erho0L = load<W>(a.eps0 + L) * load<W>(a.rho0 + L), erho0R = load<W>(a.eps0 + R) * load<W>(a.rho0 + R);
    const V a0 = half * (erho0L + erho0R) * a.volume * a.inv_dt;
    V ap = a0 + load<W>(a.K + nd) * a.volume;
    V rhs = a0 * load<W>(a.u0 + nd) + load<W>(a.S + nd) * a.volume;
    rhs -= eps_f * a.area * (load<W>(a.p + R) - load<W>(a.p + L));
    rhs += eps_f * rho_f * a.gravity * a.volume;
    rhs += third_area * (load<W>(a.div + R) - load<W>(a.div + L));
    V entry[7];
    V diag_fold = zero;
#pragma GCC unroll 6
    for (int l = 0; l < 6; ++l) {
      const int d = kAxis[l];
      const std::size_t f = kSide[l] > 0 ? nd : std::size_t(std::ptrdiff_t(nd) + a.neighbour[l]);
      const V F = load<W>(a.face_flux[d] + f);
      const V Fout = kSide[l] > 0 ? F : -F;
      const V m = -Fout;
      const V up = m < zero ? zero : m;  // std::max(-Fout, 0.0)
      const V anb = a.diffusion[d] + up;  // momentum_link
      ap += anb;
      if (pat.plain) {
        entry[kPos[l]] = -anb;
      } else {
        const double sg = pat.sign[l], wf = pat.wall_factor[l];
        switch (pat.kind[l]) {
          case RowPattern::entry:
            entry[pat.pos[l]] = zero + (-sg) * anb;  // add_link onto a zeroed row
            rhs += anb * wf * a.wall_velocity;
            break;
          case RowPattern::fold:
            diag_fold += sg * anb;
            rhs += anb * wf * a.wall_velocity;
            break;
          case RowPattern::fixed:
            rhs += anb * (sg * load<W>(u + pat.fixed_node[l]) + wf * a.wall_velocity);
            break;
        }
      }
      if (a.deferred) {
        const V D = load<W>(a.face_dc[d] + f);
        const V dc = kSide[l] > 0 ? D : -D;
        rhs += Fout != zero ? dc : negzero;
      }
    }
    if (pat.plain) {
      entry[3] = ap;
    } else {
      ap -= diag_fold;
      entry[pat.diag_pos] = zero + ap;  // add_diagonal
    }
    store<W>(a.b + r, rhs);
    store<W>(a.a_diag + r, ap);
    store<W>(a.x + r, load<W>(u));
    // The residual in column order, as the scalar loop sums it.
    V ax = zero;
    for (int q = 0; q < len; ++q) ax += entry[q] * load<W>(u + pat.entry_node[q]);
    const V diff = rhs - ax;
    store<W>(a.residual + r, diff);
    M bits;
    std::memcpy(&bits, &diff, sizeof bits);
    bits &= abs_mask;
    V mag;
    std::memcpy(&mag, &bits, sizeof mag);
    const V res = mag / (ap * a.u_ref);
    if (a.d_coef != nullptr) {
      V rowsum = zero;
      for (int q = 0; q < len; ++q) rowsum += entry[q];
      const V tiny = zero + 1e-300;
      store<W>(a.d_coef + r, eps_f * a.area / (rowsum < tiny ? tiny : rowsum));  // std::max(rowsum, 1e-300)
    }
    vmax = vmax < res ? res : vmax;  // std::max(v, res): a NaN residual is passed over
    // The values of each row.
    double* row = a.val + a.outer[r];
    for (int q = 0; q < W; ++q, row += len)
      for (int e = 0; e < len; ++e) row[e] = entry[e][q];
  }
  double v = 0.0;
  for (int q = 0; q < W; ++q) v = v < vmax[q] ? vmax[q] : v;
  return v;
}

// The face pass's SMART faces of one lattice line, W at a time: faces [0, count - count % W) of
// the line whose flux values start at f (the two that straddle each face at f + fa and f + fb)
// and whose nodes start at u (stride sd along the face's axis); returns how many it did. Each
// lane is fv::smart_high_face_correction2's lane, so bitwise fv::high_face_correction.
template <int W>
int smart_faces(int count, const double* f, std::ptrdiff_t fa, std::ptrdiff_t fb, const double* u, std::ptrdiff_t sd,
                double* Fh, double* Dh) {
  using V = typename Lanes<W>::value;
  const V zero = V{} + 0.0;
  const int n = count / W * W;
  for (int i = 0; i < n; i += W) {
    const V F = 0.5 * (load<W>(f + i + fa) + load<W>(f + i + fb));  // outward_flux(+1, a, b)
    store<W>(Fh + i, F);
    const double* um = u + i;
    const V u_m1 = load<W>(um - sd), u_0 = load<W>(um), u_p1 = load<W>(um + sd), u_p2 = load<W>(um + 2 * sd);
    const auto inflow = F < zero;
    const V c = inflow ? u_p1 : u_0, d = inflow ? u_0 : u_p1, up = inflow ? u_p2 : u_m1;
    const V dd = d - c;
    const V r = (c - up) / dd;
    // max(0, min(min(4 r, 3/4 + r/4), 2)) with std::min's and std::max's operand order.
    const V four_r = 4.0 * r, quick = 0.75 + 0.25 * r;
    const V m1 = quick < four_r ? quick : four_r;
    const V m2 = 2.0 < m1 ? (zero + 2.0) : m1;
    const V psi = m2 > zero ? m2 : zero;
    const V higher = c + 0.5 * psi * dd;
    const V face = dd == zero ? c : higher;
    const V dc = -F * (face - c);
    store<W>(Dh + i, F == zero ? zero : dc);  // no flow: +0, as the scalar function
  }
  return n;
}

// The pressure rows of a run, W at a time: each lane the scalar assemble_pressure's operations
// (fv::pressure_time_coefficient, fv::mass_imbalance, fv::pressure_outlet, fv::pressure_face) in
// its order.
template <int W>
void pressure_run(const PressureRowFields& a, const PressureRunStart& s, std::size_t r0, std::size_t n) {
  using V = typename Lanes<W>::value;
  using M = typename Lanes<W>::mask;
  const V zero = V{} + 0.0, half = zero + 0.5;
  const M abs_mask = M{} + std::int64_t(0x7fffffffffffffffLL);
  constexpr int kAxisOf[6] = {0, 0, 1, 1, 2, 2};
  constexpr int kSideOf[6] = {-1, 1, -1, 1, -1, 1};
  for (std::size_t g = 0; g < n; g += W) {
    const std::size_t r = r0 + g, cell = s.cell + g;
    const V eps = load<W>(a.eps + cell), rho = load<W>(a.rho + cell);
    V diag = eps * a.psi * a.volume * a.inv_dt;
    V imb = (eps * rho - load<W>(a.eps0 + cell) * load<W>(a.rho0 + cell)) * a.volume * a.inv_dt;
    for (int d = 0; d < 3; ++d) {
      const double* f = a.flux[d] + s.flux[d] + g;
      imb += load<W>(f + a.flux_stride[d]) - load<W>(f);
    }
    store<W>(a.rhs + r, -imb);
#pragma GCC unroll 6
    for (int l = 0; l < 6; ++l) {
      V link = zero;
      if (s.kind[l] != 0) {
        const int d = kAxisOf[l];
        const V eps_f = half * (load<W>(a.eps + s.cell_l[l] + g) + load<W>(a.eps + s.cell_r[l] + g));
        const V rho_f = half * (load<W>(a.rho + s.cell_l[l] + g) + load<W>(a.rho + s.cell_r[l] + g));
        const V dc = load<W>(a.d_coef[d] + s.mrow[l] + g);
        const V cf = eps_f * rho_f * dc * a.area[d];
        if (s.kind[l] == 2) {
          diag += 2.0 * cf;  // pressure_outlet
        } else {
          const V v = load<W>(a.velocity[d] + s.face[l] + g);
          const V uout = kSideOf[l] > 0 ? v : -v;
          M bits;
          std::memcpy(&bits, &uout, sizeof bits);
          bits &= abs_mask;
          V mag;
          std::memcpy(&mag, &bits, sizeof mag);
          const V gc = eps_f * a.psi * mag * a.area[d];
          const auto out = uout > zero;
          diag += out ? cf + gc : cf;
          link = out ? -cf : -cf - gc;
        }
      }
      store<W>(a.link[l] + r, link);
    }
    store<W>(a.diag + r, diag);
  }
}

}  // namespace
}  // namespace vb::gas
