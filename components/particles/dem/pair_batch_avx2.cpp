// The pair-batch kernel with AVX2 (4 lanes), chosen at run time when the CPU has it.
#if defined(__GNUC__) && defined(__x86_64__)
#pragma GCC target("avx2")
#endif
#pragma GCC optimize("fp-contract=off")
#include "components/particles/dem/pair_batch_impl.hpp"
//
#include <algorithm>
#include <cstring>

namespace vb::dem {

void evaluate_batch_avx2(Batch& b, const PairLoop& L, bool rolling, bool uniform) {
#if defined(__GNUC__) && defined(__x86_64__)
  evaluate_any<4>(b, L, rolling, uniform);
#else
  evaluate_batch_sse2(b, L, rolling, uniform);
#endif
}

#if defined(__GNUC__) && defined(__x86_64__)
namespace {
// x, y, z and r of the position records pos[id[0..3]]: one 32-byte load per record and a 4 x 4
// transpose.
VB_DEM_INLINE void load_positions(const PosRad* pos, const std::uint32_t* id, __m256d f[4]) {
  const __m256d r0 = _mm256_load_pd(&pos[id[0]].x), r1 = _mm256_load_pd(&pos[id[1]].x);
  const __m256d r2 = _mm256_load_pd(&pos[id[2]].x), r3 = _mm256_load_pd(&pos[id[3]].x);
  const __m256d xz01 = _mm256_unpacklo_pd(r0, r1), yr01 = _mm256_unpackhi_pd(r0, r1);
  const __m256d xz23 = _mm256_unpacklo_pd(r2, r3), yr23 = _mm256_unpackhi_pd(r2, r3);
  f[0] = _mm256_permute2f128_pd(xz01, xz23, 0x20), f[2] = _mm256_permute2f128_pd(xz01, xz23, 0x31);
  f[1] = _mm256_permute2f128_pd(yr01, yr23, 0x20), f[3] = _mm256_permute2f128_pd(yr01, yr23, 0x31);
}
}  // namespace

// The candidate test four entries at a time (pair_batch.hpp's PairFilter): the AVX-512 one's
// scheme at four lanes, the touching entries queued by branch-free scalar stores.
std::size_t filter_pairs_avx2(Batch& b, const PairLoop& L, const std::uint32_t* row_of, const std::uint32_t* nbr,
                              std::uint8_t* history_set, std::uint32_t k0, std::uint32_t k1, bool rolling,
                              bool uniform) {
  std::size_t contacts = 0;
  for (std::uint32_t k = k0; k < k1; k += 4) {
    const std::uint32_t n = std::min<std::uint32_t>(4, k1 - k);
    const unsigned valid = (1u << n) - 1;
    std::uint32_t ii[4], jj[4];
    for (std::uint32_t l = 0; l < 4; ++l) {  // lanes from n on repeat lane 0's entry
      const std::uint32_t q = k + (l < n ? l : 0);
      ii[l] = row_of[q], jj[l] = nbr[q];
    }
    __m256d a[4], c[4];
    load_positions(L.pos, ii, a);
    load_positions(L.pos, jj, c);
    const __m256d dx = _mm256_sub_pd(a[0], c[0]), dy = _mm256_sub_pd(a[1], c[1]), dz = _mm256_sub_pd(a[2], c[2]);
    const __m256d rs = _mm256_add_pd(a[3], c[3]);
    // (dx dx + dy dy) + dz dz < rs rs, as the scalar test rounds it.
    const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
    const unsigned touch = unsigned(_mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(rs, rs), _CMP_LT_OQ))) & valid;
    end_contacts_and_flag(L, history_set, k, n, touch);
    for (std::uint32_t l = 0; l < 4; ++l) {
      b.i[b.count] = ii[l], b.j[b.count] = jj[l], b.k[b.count] = k + l;
      b.count += int(touch >> l & 1u);
    }
    // At most kBatch - 4 queued before each chunk, so its four stores stay inside the batch.
    if (b.count > kBatch - 4) contacts += std::size_t(b.count), evaluate_any<4>(b, L, rolling, uniform);
  }
  return contacts;
}
#else
std::size_t filter_pairs_avx2(Batch&, const PairLoop&, const std::uint32_t*, const std::uint32_t*, std::uint8_t*,
                              std::uint32_t, std::uint32_t, bool, bool) {
  return 0;  // never chosen: batch_kernel offers it only on x86-64
}
#endif

}  // namespace vb::dem
