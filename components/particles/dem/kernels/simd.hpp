#pragma once
// A pack of W doubles for the contact kernels (GCC/Clang vector extensions), and the few
// operations the kernels need beyond + - * /, for double and for packs alike. The kernels are
// templates over the scalar type, so the same physics code runs one contact at a time (walls)
// or W contacts at once (the particle-pair batches, pair_batch_impl.hpp). Every lane performs
// exactly the scalar IEEE operations, so results do not depend on W (when FMA contraction is
// off, as in the pair-batch translation units).
#include <cmath>
#include <cstdint>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "components/particles/dem/kernels/vec3.hpp"
#include "framework/core/simd.hpp"

namespace vb::dem {

// The vector types of W doubles, shared with the other components' kernels (framework/core/simd.hpp).
template <int W> using PackTypes = vb::simd::Lanes<W>;

template <int W> struct PackMask {
  using V = typename PackTypes<W>::mask;
  V m;
};

template <int W> struct Pack {
  using V = typename PackTypes<W>::value;
  V v;
  Pack() : v{} {}
  Pack(double x) {  // NOLINT: broadcast, as for a scalar
    for (int l = 0; l < W; ++l) v[l] = x;
  }
  explicit Pack(V x) : v(x) {}
  double operator[](int l) const { return v[l]; }
};

template <int W> VB_DEM_INLINE Pack<W> operator+(const Pack<W>& a, const Pack<W>& b) { return Pack<W>(a.v + b.v); }
template <int W> VB_DEM_INLINE Pack<W> operator-(const Pack<W>& a, const Pack<W>& b) { return Pack<W>(a.v - b.v); }
template <int W> VB_DEM_INLINE Pack<W> operator*(const Pack<W>& a, const Pack<W>& b) { return Pack<W>(a.v * b.v); }
template <int W> VB_DEM_INLINE Pack<W> operator/(const Pack<W>& a, const Pack<W>& b) { return Pack<W>(a.v / b.v); }
template <int W> VB_DEM_INLINE Pack<W> operator-(const Pack<W>& a) { return Pack<W>(-a.v); }
template <int W> VB_DEM_INLINE Pack<W>& operator+=(Pack<W>& a, const Pack<W>& b) { a.v += b.v; return a; }
template <int W> VB_DEM_INLINE Pack<W>& operator-=(Pack<W>& a, const Pack<W>& b) { a.v -= b.v; return a; }
template <int W> VB_DEM_INLINE PackMask<W> operator>(const Pack<W>& a, const Pack<W>& b) { return {a.v > b.v}; }
template <int W> VB_DEM_INLINE PackMask<W> operator<(const Pack<W>& a, const Pack<W>& b) { return {a.v < b.v}; }

VB_DEM_INLINE double sqrt_of(double x) { return std::sqrt(x); }
// On x86 the packed square root of the pack's width; the 4- and 8-lane forms are only
// instantiated in the translation units compiled for AVX2 / AVX-512 (pair_batch_avx*.cpp; the
// ISA macros are not set by `#pragma GCC target`, so no #if can tell).
template <int W> VB_DEM_INLINE Pack<W> sqrt_of(const Pack<W>& x) {
#if defined(__x86_64__)
  if constexpr (W == 8) return Pack<W>(typename Pack<W>::V(_mm512_maskz_sqrt_pd(__mmask8(0xFF), __m512d(x.v))));
  else if constexpr (W == 4) return Pack<W>(typename Pack<W>::V(_mm256_sqrt_pd(__m256d(x.v))));
  else if constexpr (W == 2) return Pack<W>(typename Pack<W>::V(_mm_sqrt_pd(__m128d(x.v))));
  else
#endif
  {
    Pack<W> r;  // portable fallback
    for (int l = 0; l < W; ++l) r.v[l] = std::sqrt(x.v[l]);
    return r;
  }
}

// Lane l loads base[offset[l]] (offsets in doubles), one load per lane. (The AVX2/AVX-512
// hardware gathers were measured slower on the peer scene, by 4 % and 15-20 % on Zen 5.)
template <int W> VB_DEM_INLINE Pack<W> gather(const double* base, const std::int32_t* offset) {
  Pack<W> r;
  for (int l = 0; l < W; ++l) r.v[l] = base[offset[l]];
  return r;
}

#if defined(__x86_64__)
// Eight lanes from whole records, for the AVX-512 translation unit only (templates, so the other
// units never instantiate them): loading each lane's record in one or two vector loads and
// transposing costs a third of the instructions of one scalar load per lane and field.
//
// Fields 0-3 of eight records held two to a register ([a0 a1 a2 a3 b0 b1 b2 b3], ...): two
// rounds of two-source permutes.
template <int W> VB_DEM_INLINE void transpose_quads(__m512d q0, __m512d q1, __m512d q2, __m512d q3, Pack<W>* f) {
  static_assert(W == 8);
  const __m512i first = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13), second = _mm512_setr_epi64(2, 6, 10, 14, 3, 7, 11, 15);
  const __m512i lower = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), upper = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  const __m512d a01 = _mm512_permutex2var_pd(q0, first, q1), b01 = _mm512_permutex2var_pd(q0, second, q1);
  const __m512d a23 = _mm512_permutex2var_pd(q2, first, q3), b23 = _mm512_permutex2var_pd(q2, second, q3);
  using V = typename Pack<W>::V;
  f[0] = Pack<W>(V(_mm512_permutex2var_pd(a01, lower, a23)));
  f[1] = Pack<W>(V(_mm512_permutex2var_pd(a01, upper, a23)));
  f[2] = Pack<W>(V(_mm512_permutex2var_pd(b01, lower, b23)));
  f[3] = Pack<W>(V(_mm512_permutex2var_pd(b01, upper, b23)));
}
// [a b] from two four-double records.
template <int W> VB_DEM_INLINE __m512d two_quads(__m256d a, __m256d b) {
  return _mm512_insertf64x4(_mm512_castpd256_pd512(a), b, 1);
}
// Fields 0-3 of the 32-byte aligned records at base + 4 idx[l] (PosRad).
template <int W> VB_DEM_INLINE void load_quads(const double* base, const std::uint32_t* idx, Pack<W>* f) {
  auto two = [&](int l) {
    return two_quads<W>(_mm256_load_pd(base + 4 * std::size_t(idx[l])), _mm256_load_pd(base + 4 * std::size_t(idx[l + 1])));
  };
  transpose_quads<W>(two(0), two(2), two(4), two(6), f);
}
// Fields 0-2 of the records of three doubles at base + 3 idx[l] (Vec3; masked loads, so nothing
// past a record is read).
template <int W> VB_DEM_INLINE void load_triples(const double* base, const std::uint32_t* idx, Pack<W>* f) {
  auto one = [&](int l) { return _mm512_castpd512_pd256(_mm512_maskz_loadu_pd(0x07, base + 3 * std::size_t(idx[l]))); };
  auto two = [&](int l) { return two_quads<W>(one(l), one(l + 1)); };
  Pack<W> q[4];
  transpose_quads<W>(two(0), two(2), two(4), two(6), q);
  f[0] = q[0], f[1] = q[1], f[2] = q[2];
}
// Fields 0-6 of the 64-byte aligned records of eight doubles at base + 8 idx[l] (VelSpin): an
// 8 x 8 transpose in three rounds of two-source permutes.
template <int W> VB_DEM_INLINE void load_octets(const double* base, const std::uint32_t* idx, Pack<W>* f) {
  static_assert(W == 8);
  __m512d r[8];
  for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(base + 8 * std::size_t(idx[l]));
  // Round 1: rows 2m and 2m+1 interleaved, fields 0-3 (lo) and 4-7 (hi).
  const __m512i lo1 = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), hi1 = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
  // Round 2: pairs of fields of four rows; round 3: one field of eight rows.
  const __m512i lo2 = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), hi2 = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  const __m512i lo3 = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), hi3 = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  __m512d p[8], q[8];
  for (int m = 0; m < 4; ++m) {
    p[2 * m] = _mm512_permutex2var_pd(r[2 * m], lo1, r[2 * m + 1]);      // fields 0-3 of rows 2m, 2m+1
    p[2 * m + 1] = _mm512_permutex2var_pd(r[2 * m], hi1, r[2 * m + 1]);  // fields 4-7
  }
  // q[4h + 2g + s]: rows 4h..4h+3, fields 4g + 2s, 4g + 2s + 1.
  for (int h = 0; h < 2; ++h)
    for (int g = 0; g < 2; ++g) {
      q[4 * h + 2 * g] = _mm512_permutex2var_pd(p[4 * h + g], lo2, p[4 * h + 2 + g]);
      q[4 * h + 2 * g + 1] = _mm512_permutex2var_pd(p[4 * h + g], hi2, p[4 * h + 2 + g]);
    }
  using V = typename Pack<W>::V;
  for (int c = 0; c < 7; ++c) {
    const int g = c / 4, s = (c % 4) / 2, second = c % 2;
    f[c] = Pack<W>(V(_mm512_permutex2var_pd(q[2 * g + s], second ? hi3 : lo3, q[4 + 2 * g + s])));
  }
}
#endif

VB_DEM_INLINE double max_of(double a, double b) { return a > b ? a : b; }
template <int W> VB_DEM_INLINE Pack<W> max_of(const Pack<W>& a, const Pack<W>& b) {
  return Pack<W>(a.v > b.v ? a.v : b.v);
}

// m ? a : b, lane by lane.
VB_DEM_INLINE double select(bool m, double a, double b) { return m ? a : b; }
template <int W> VB_DEM_INLINE Pack<W> select(const PackMask<W>& m, const Pack<W>& a, const Pack<W>& b) {
  return Pack<W>(m.m ? a.v : b.v);
}
template <class T, class M> VB_DEM_INLINE Vec3T<T> select(const M& m, const Vec3T<T>& a, const Vec3T<T>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

// Whether any lane is set (lets a kernel skip work that no lane of a pack needs).
VB_DEM_INLINE bool any_lane(bool m) { return m; }
template <int W> VB_DEM_INLINE bool any_lane(const PackMask<W>& m) {
  std::int64_t acc = 0;
  for (int l = 0; l < W; ++l) acc |= m.m[l];
  return acc != 0;
}

}  // namespace vb::dem
