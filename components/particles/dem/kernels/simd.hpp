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

namespace vb::dem {

// GCC ignores a vector_size that depends on a template parameter: one specialisation per width.
template <int W> struct PackTypes;
template <> struct PackTypes<2> {
  typedef double value __attribute__((vector_size(16)));
  typedef std::int64_t mask __attribute__((vector_size(16)));
};
template <> struct PackTypes<4> {
  typedef double value __attribute__((vector_size(32)));
  typedef std::int64_t mask __attribute__((vector_size(32)));
};
template <> struct PackTypes<8> {
  typedef double value __attribute__((vector_size(64)));
  typedef std::int64_t mask __attribute__((vector_size(64)));
};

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
