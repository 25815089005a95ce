#pragma once
// The SIMD batch evaluation of particle-pair contacts, for a pack width W. Included by one
// translation unit per ISA (pair_batch_*.cpp), each compiled for its target and with FMA
// contraction off, so every variant computes bitwise the same numbers. Everything here has
// internal linkage: no variant's code can be picked by the linker for another.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "components/particles/dem/kernels/hertz_mindlin.hpp"
#include "components/particles/dem/kernels/rolling_friction.hpp"
#include "components/particles/dem/kernels/simd.hpp"
#include "components/particles/dem/pair_batch.hpp"

namespace vb::dem {
namespace {

// For the candidate tests (filter_pairs_*): the eight flag bytes (0 or 1) of an 8-bit mask, and
// back: bit l of m is byte l.
struct ByteMasks {
  std::uint64_t bytes[256];
  constexpr ByteMasks() : bytes{} {
    for (int m = 0; m < 256; ++m)
      for (int l = 0; l < 8; ++l)
        if (m >> l & 1) bytes[m] |= std::uint64_t(1) << (8 * l);
  }
};
constexpr ByteMasks kByteMasks;
// Bytes of 0 or 1 to their mask: the multiplier puts byte l's bit at bit 56 + l, and no two of
// its partial products share a bit, so nothing carries.
inline unsigned mask_of_bytes(std::uint64_t b) { return unsigned((b * 0x0102040810204080ULL) >> 56); }
// The end of a chunk of a candidate test: entries [k, k + n) (n <= 8) touch where bit l of
// `touch` is set (no bit at or above n). A flagged entry that no longer touches is a contact that
// has just ended (rare): its history goes back to zero. The flags become the touching mask.
VB_DEM_INLINE void end_contacts_and_flag(const PairLoop& L, std::uint8_t* history_set, std::uint32_t k,
                                         std::uint32_t n, unsigned touch) {
  std::uint64_t flags = 0;
  std::memcpy(&flags, history_set + k, n);
  for (unsigned e = mask_of_bytes(flags) & ~touch & ((1u << n) - 1); e != 0; e &= e - 1) {
    const std::uint32_t q = k + unsigned(__builtin_ctz(e));
    if (!is_zero(L.hist[q])) L.hist[q] = Vec3{};
  }
  const std::uint64_t now = kByteMasks.bytes[touch];
  std::memcpy(history_set + k, &now, n);
}

VB_DEM_INLINE void add_to(ForceTorque& o, double fx, double fy, double fz, double tx, double ty, double tz) {
  o.fx += fx, o.fy += fy, o.fz += fz;
  o.tx += tx, o.ty += ty, o.tz += tz;
}


template <int W, bool Rolling, bool Uniform>
void evaluate(Batch& b, const PairLoop& L) {
  static_assert(kBatch % W == 0);
  using P = Pack<W>;
  const int n = b.count;
  const int padded = (n + W - 1) / W * W;
  for (int q = n; q < padded; ++q) b.i[q] = b.i[n - 1], b.j[q] = b.j[n - 1], b.k[q] = b.k[n - 1];
  const PosRad* pos = L.pos;
  const VelSpin* vel = L.vel;
  const Vec3* hist = L.hist;
  PairCoefficientsT<P> uc;
  if constexpr (Uniform) {
    const PairCoefficients& c0 = L.c->table[0];
    uc = {P(c0.normal_stiffness), P(c0.tangential_stiffness), P(c0.normal_damping),
          P(c0.tangential_damping), P(c0.friction),         P(c0.rolling_friction)};
  }
  for (int base = 0; base < padded; base += W) {
    P xi, yi, zi, ri, xj, yj, zj, rj, im;
    Vec3T<P> vi, wi, vj, wj, h;
    if constexpr (W == 8) {
      // Each lane's records whole (a PosRad, a VelSpin, a history), transposed into fields.
      P f[8];
      load_quads<W>(&pos[0].x, b.i + base, f);
      xi = f[0], yi = f[1], zi = f[2], ri = f[3];
      load_quads<W>(&pos[0].x, b.j + base, f);
      xj = f[0], yj = f[1], zj = f[2], rj = f[3];
      load_octets<W>(&vel[0].vx, b.i + base, f);
      vi = {f[0], f[1], f[2]}, wi = {f[3], f[4], f[5]};
      const P im_i = f[6];
      load_octets<W>(&vel[0].vx, b.j + base, f);
      vj = {f[0], f[1], f[2]}, wj = {f[3], f[4], f[5]};
      im = im_i + f[6];
      load_triples<W>(&hist[0].x, b.k + base, f);
      h = {f[0], f[1], f[2]};
    } else {
      // Offsets (in doubles) of each lane's records, then one load per field and lane.
      alignas(32) std::int32_t oi[W], oj[W], vi_[W], vj_[W], oh[W];
      for (int l = 0; l < W; ++l) {
        oi[l] = std::int32_t(b.i[base + l] * (sizeof(PosRad) / 8)), oj[l] = std::int32_t(b.j[base + l] * (sizeof(PosRad) / 8));
        vi_[l] = std::int32_t(b.i[base + l] * (sizeof(VelSpin) / 8)), vj_[l] = std::int32_t(b.j[base + l] * (sizeof(VelSpin) / 8));
        oh[l] = std::int32_t(b.k[base + l] * 3);
      }
      const double* pb = &pos[0].x;
      const double* vb = &vel[0].vx;
      const double* hb = &hist[0].x;
      auto G = [&](const double* field, const std::int32_t* off) { return gather<W>(field, off); };
      xi = G(pb + 0, oi), yi = G(pb + 1, oi), zi = G(pb + 2, oi), ri = G(pb + 3, oi);
      xj = G(pb + 0, oj), yj = G(pb + 1, oj), zj = G(pb + 2, oj), rj = G(pb + 3, oj);
      vi = {G(vb + 0, vi_), G(vb + 1, vi_), G(vb + 2, vi_)};
      wi = {G(vb + 3, vi_), G(vb + 4, vi_), G(vb + 5, vi_)};
      vj = {G(vb + 0, vj_), G(vb + 1, vj_), G(vb + 2, vj_)};
      wj = {G(vb + 3, vj_), G(vb + 4, vj_), G(vb + 5, vj_)};
      im = G(vb + 6, vi_) + G(vb + 6, vj_);
      h = {G(hb + 0, oh), G(hb + 1, oh), G(hb + 2, oh)};
    }
#define VB_GATHER(expr)                           \
  [&] {                                           \
    P r_;                                         \
    for (int l = 0; l < W; ++l) r_.v[l] = (expr); \
    return r_;                                    \
  }()
    PairCoefficientsT<P> cc;
    if constexpr (Uniform) {
      cc = uc;
    } else {
      const int nm = L.c->n_materials;
      const PairCoefficients* C[W];
      for (int l = 0; l < W; ++l)
        C[l] = L.c->table + std::size_t(vel[b.i[base + l]].material) * nm + vel[b.j[base + l]].material;
      cc = {VB_GATHER(C[l]->normal_stiffness), VB_GATHER(C[l]->tangential_stiffness),
            VB_GATHER(C[l]->normal_damping),   VB_GATHER(C[l]->tangential_damping),
            VB_GATHER(C[l]->friction),         VB_GATHER(C[l]->rolling_friction)};
    }
#undef VB_GATHER
    const Vec3T<P> d{xi - xj, yi - yj, zi - zj};
    const P r = sqrt_of(norm2(d));
    const P rsum = ri + rj;
    // One division for 1/r, R* = R_i R_j / (R_i + R_j) and m* = 1 / (1/m_i + 1/m_j) (= m_i
    // against a prescribed particle, which is driven and so acts as infinitely heavy).
    const P inv = P(1.0) / (r * rsum * im);
    const Vec3T<P> nrm = (rsum * im * inv) * d;
    const P r_eff = ri * rj * (r * im * inv);
    const P m_eff = r * rsum * inv;
    const Vec3T<P> v_rel = vi - vj - cross(ri * wi + rj * wj, nrm);
    const ContactForceT<P> f = hertz_mindlin<P>(nrm, rsum - r, r_eff, m_eff, v_rel, h, cc, L.c->dt);
    const Vec3T<P> nxf = cross(nrm, f.tangential);
    Vec3T<P> tq_i = (-ri) * nxf, tq_j = (-rj) * nxf;
    if constexpr (Rolling) {
      const Vec3T<P> m = rolling_resistance_torque<P>(wi - wj, r_eff, f.normal, cc.rolling_friction);
      tq_i += m;
      tq_j -= m;
    }
    const P* outs[12] = {&f.force.x, &f.force.y, &f.force.z, &tq_i.x, &tq_i.y, &tq_i.z,
                         &tq_j.x,    &tq_j.y,    &tq_j.z,    &h.x,    &h.y,    &h.z};
    for (int o = 0; o < 12; ++o) *reinterpret_cast<typename P::V*>(&b.out[o][base]) = outs[o]->v;
  }
  // Apply in list order. The batch is in row order, so the contacts of one particle i come in a
  // run: their sum is kept in registers and added once (a j is never the current i: j > i), also
  // across batches (Batch::row).
  std::uint32_t cur = b.row;
  double fi[6];
  for (int o = 0; o < 6; ++o) fi[o] = b.row_sum[o];
  for (int q = 0; q < n; ++q) {
    if (b.i[q] != cur) {
      if (cur != Batch::kNoRow) add_to(L.ft[cur], fi[0], fi[1], fi[2], fi[3], fi[4], fi[5]);
      for (double& v : fi) v = 0.0;
      cur = b.i[q];
    }
    for (int o = 0; o < 6; ++o) fi[o] += b.out[o][q];
    const std::uint32_t j = b.j[q];
    if (j < L.n_free)
      add_to(j < L.hi ? L.ft[j] : L.spill[j - L.hi], -b.out[0][q], -b.out[1][q], -b.out[2][q], b.out[6][q],
             b.out[7][q], b.out[8][q]);
    L.hist[b.k[q]] = {b.out[9][q], b.out[10][q], b.out[11][q]};
  }
  b.row = cur;
  for (int o = 0; o < 6; ++o) b.row_sum[o] = fi[o];
  b.count = 0;
}

template <int W>
void evaluate_any(Batch& b, const PairLoop& L, bool rolling, bool uniform) {
  if (rolling) uniform ? evaluate<W, true, true>(b, L) : evaluate<W, true, false>(b, L);
  else uniform ? evaluate<W, false, true>(b, L) : evaluate<W, false, false>(b, L);
}

}  // namespace
}  // namespace vb::dem
