// The pair-batch kernel with AVX-512 (8 lanes), chosen at run time when the CPU has it.
#if defined(__GNUC__) && defined(__x86_64__)
#pragma GCC target("avx512f")
#endif
#pragma GCC optimize("fp-contract=off")
#include "components/particles/dem/pair_batch_impl.hpp"
//
#include <algorithm>
#include <cstring>

namespace vb::dem {

void evaluate_batch_avx512(Batch& b, const PairLoop& L, bool rolling, bool uniform) {
#if defined(__GNUC__) && defined(__x86_64__)
  evaluate_any<8>(b, L, rolling, uniform);
#else
  evaluate_batch_sse2(b, L, rolling, uniform);
#endif
}

#if defined(__GNUC__) && defined(__x86_64__)
namespace {
// The eight flag bytes (0 or 1) of an 8-bit mask, and back: bit l of m is byte l.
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
}  // namespace

std::size_t filter_pairs_avx512(Batch& b, const PairLoop& L, const std::uint32_t* row_of, const std::uint32_t* nbr,
                                std::uint8_t* history_set, std::uint32_t k0, std::uint32_t k1, bool rolling,
                                bool uniform) {
  const double* pb = &L.pos[0].x;
  std::size_t contacts = 0;
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
  for (std::uint32_t k = k0; k < k1; k += 8) {
    const std::uint32_t n = std::min<std::uint32_t>(8, k1 - k);
    const __mmask16 valid = __mmask16((1u << n) - 1);
    const __m512i vi = _mm512_maskz_loadu_epi32(valid, row_of + k);
    const __m512i vj = _mm512_maskz_loadu_epi32(valid, nbr + k);
    // PosRad is four doubles: record m starts at double 4 m.
    const __m256i oi = _mm512_castsi512_si256(_mm512_slli_epi32(vi, 2));
    const __m256i oj = _mm512_castsi512_si256(_mm512_slli_epi32(vj, 2));
    const __m512d dx = _mm512_sub_pd(_mm512_i32gather_pd(oi, pb + 0, 8), _mm512_i32gather_pd(oj, pb + 0, 8));
    const __m512d dy = _mm512_sub_pd(_mm512_i32gather_pd(oi, pb + 1, 8), _mm512_i32gather_pd(oj, pb + 1, 8));
    const __m512d dz = _mm512_sub_pd(_mm512_i32gather_pd(oi, pb + 2, 8), _mm512_i32gather_pd(oj, pb + 2, 8));
    const __m512d rs = _mm512_add_pd(_mm512_i32gather_pd(oi, pb + 3, 8), _mm512_i32gather_pd(oj, pb + 3, 8));
    // (dx dx + dy dy) + dz dz < rs rs, as the scalar test rounds it.
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const unsigned touch = unsigned(_mm512_cmp_pd_mask(d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ)) & unsigned(valid);
    std::uint64_t flags = 0;
    std::memcpy(&flags, history_set + k, n);
    const unsigned ended = mask_of_bytes(flags) & ~touch & unsigned(valid);
    if (ended != 0)  // contacts that have just ended (rare): their history goes back to zero
      for (unsigned e = ended; e != 0; e &= e - 1) {
        const std::uint32_t q = k + unsigned(__builtin_ctz(e));
        if (!is_zero(L.hist[q])) L.hist[q] = Vec3{};
      }
    const std::uint64_t now = kByteMasks.bytes[touch];
    std::memcpy(history_set + k, &now, n);
    if (touch == 0) continue;
    const __mmask16 t16 = __mmask16(touch);
    const __m512i vk = _mm512_add_epi32(_mm512_set1_epi32(int(k)), lane);
    _mm512_mask_storeu_epi32(b.i + b.count, 0xFF, _mm512_maskz_compress_epi32(t16, vi));
    _mm512_mask_storeu_epi32(b.j + b.count, 0xFF, _mm512_maskz_compress_epi32(t16, vj));
    _mm512_mask_storeu_epi32(b.k + b.count, 0xFF, _mm512_maskz_compress_epi32(t16, vk));
    b.count += __builtin_popcount(touch);
    // At most kBatch - 8 queued before each chunk, so its eight stores stay inside the batch.
    if (b.count > kBatch - 8) contacts += std::size_t(b.count), evaluate_any<8>(b, L, rolling, uniform);
  }
  return contacts;
}
#else
std::size_t filter_pairs_avx512(Batch&, const PairLoop&, const std::uint32_t*, const std::uint32_t*, std::uint8_t*,
                                std::uint32_t, std::uint32_t, bool, bool) {
  return 0;  // never chosen: batch_kernel offers it only on x86-64
}
#endif

}  // namespace vb::dem
