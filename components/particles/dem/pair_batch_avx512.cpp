// The pair-batch kernel with AVX-512 (8 lanes), chosen at run time when the CPU has it.
#if defined(__GNUC__) && defined(__x86_64__)
#pragma GCC target("avx512f")
#endif
#pragma GCC optimize("fp-contract=off")
// GCC 12's 256-to-512-bit intrinsics pass _mm512_undefined_pd (a self-initialised variable) and
// draw a may-be-uninitialised warning wherever they are inlined; the lanes in question are
// overwritten by definition.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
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
// x, y, z and r of the position records pos[idx[l]] of lanes l < n (lanes from n on repeat lane
// 0's; simd.hpp's load_quads: one 32-byte load per record, then a transpose, which measured faster
// than hardware gathers of the four fields).
struct Fields {
  __m512d x, y, z, r;
};
inline Fields load_records(const PosRad* pos, const std::uint32_t* idx, std::uint32_t n) {
  std::uint32_t id[8];
  if (n == 8) std::memcpy(id, idx, sizeof id);
  else
    for (std::uint32_t l = 0; l < 8; ++l) id[l] = idx[l < n ? l : 0];
  Pack<8> f[4];
  load_quads<8>(&pos[0].x, id, f);
  return {__m512d(f[0].v), __m512d(f[1].v), __m512d(f[2].v), __m512d(f[3].v)};
}
}  // namespace

std::size_t filter_pairs_avx512(Batch& b, const PairLoop& L, const std::uint32_t* row_of, const std::uint32_t* nbr,
                                std::uint8_t* history_set, std::uint32_t k0, std::uint32_t k1, bool rolling,
                                bool uniform) {
  std::size_t contacts = 0;
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
  for (std::uint32_t k = k0; k < k1; k += 8) {
    const std::uint32_t n = std::min<std::uint32_t>(8, k1 - k);
    const __mmask16 valid = __mmask16((1u << n) - 1);
    const __m512i vi = _mm512_maskz_loadu_epi32(valid, row_of + k);
    const __m512i vj = _mm512_maskz_loadu_epi32(valid, nbr + k);
    const Fields a = load_records(L.pos, row_of + k, n), c = load_records(L.pos, nbr + k, n);
    const __m512d dx = _mm512_sub_pd(a.x, c.x), dy = _mm512_sub_pd(a.y, c.y), dz = _mm512_sub_pd(a.z, c.z);
    const __m512d rs = _mm512_add_pd(a.r, c.r);
    // (dx dx + dy dy) + dz dz < rs rs, as the scalar test rounds it.
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const unsigned touch = unsigned(_mm512_cmp_pd_mask(d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ)) & unsigned(valid);
    end_contacts_and_flag(L, history_set, k, n, touch);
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
std::uint32_t scan_candidates_avx512(const PosRad& pi, std::uint32_t i, double skin, const std::uint32_t* items,
                                     const PosRad* binned, const CandidateRuns& runs, std::uint32_t* out,
                                     std::size_t& half, std::uint32_t& touching) {
  const __m512d xi = _mm512_set1_pd(pi.x), yi = _mm512_set1_pd(pi.y), zi = _mm512_set1_pd(pi.z);
  const __m512d ri = _mm512_set1_pd(pi.r), sk = _mm512_set1_pd(skin), half_sk = _mm512_set1_pd(0.5 * skin);
  const __m512i vi = _mm512_set1_epi32(int(i));
  // The binned records are contiguous: eight of them are four loads of two records each.
  auto doubles = [](int d) { return __mmask8(d >= 8 ? 0xFF : d <= 0 ? 0 : (1u << d) - 1); };
  std::uint32_t count = 0, near_half = 0, near = 0;
  // Eight records from m, of which the first n (0 to 8) are the run's.
  auto chunk = [&](std::uint32_t m, std::uint32_t n) {
    const __mmask8 valid = __mmask8((1u << n) - 1);
    const __m512i vj = _mm512_maskz_loadu_epi32(__mmask16(valid), items + m);
    const double* base = &binned[m].x;
    const int d = int(4 * n);
    const __m512d q0 = _mm512_maskz_loadu_pd(doubles(d), base), q1 = _mm512_maskz_loadu_pd(doubles(d - 8), base + 8);
    const __m512d q2 = _mm512_maskz_loadu_pd(doubles(d - 16), base + 16), q3 = _mm512_maskz_loadu_pd(doubles(d - 24), base + 24);
    Pack<8> c[4];
    transpose_quads<8>(q0, q1, q2, q3, c);
    const __m512d dx = _mm512_sub_pd(xi, __m512d(c[0].v)), dy = _mm512_sub_pd(yi, __m512d(c[1].v));
    const __m512d dz = _mm512_sub_pd(zi, __m512d(c[2].v)), rs = _mm512_add_pd(ri, __m512d(c[3].v));
    // (dx dx + dy dy) + dz dz against (r_i + r_j + skin)^2, ..., as the scalar scan rounds them.
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __m512d cut = _mm512_add_pd(rs, sk), cut_half = _mm512_add_pd(rs, half_sk);
    const unsigned keep = unsigned(_mm512_cmpgt_epu32_mask(vj, vi)) & unsigned(valid) &
                          unsigned(_mm512_cmp_pd_mask(d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ));
    near_half += unsigned(__builtin_popcount(keep & unsigned(_mm512_cmp_pd_mask(d2, _mm512_mul_pd(cut_half, cut_half), _CMP_LT_OQ))));
    near += unsigned(__builtin_popcount(keep & unsigned(_mm512_cmp_pd_mask(d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ))));
    _mm512_mask_storeu_epi32(out + count, 0xFF, _mm512_maskz_compress_epi32(__mmask16(keep), vj));
    count += unsigned(__builtin_popcount(keep));
  };
  // One chunk per run whatever its length (most runs hold fewer than eight), so the loop does not
  // branch on the runs' lengths; longer runs go on in a second loop.
  for (int r = 0; r < runs.n; ++r) {
    const std::uint32_t m0 = runs.begin[r], len = runs.end[r] - m0;
    if (len == 0) continue;  // the runs below the particle, once the store is sorted: a steady pattern
    chunk(m0, std::min<std::uint32_t>(len, 8));
    for (std::uint32_t m = m0 + 8; m < runs.end[r]; m += 8) chunk(m, std::min<std::uint32_t>(runs.end[r] - m, 8));
  }
  half += near_half;
  touching += near;
  return count;
}
#else
std::uint32_t scan_candidates_avx512(const PosRad&, std::uint32_t, double, const std::uint32_t*, const PosRad*,
                                     const CandidateRuns&, std::uint32_t*, std::size_t&, std::uint32_t&) {
  return 0;  // never chosen: batch_kernel offers it only on x86-64
}
std::size_t filter_pairs_avx512(Batch&, const PairLoop&, const std::uint32_t*, const std::uint32_t*, std::uint8_t*,
                                std::uint32_t, std::uint32_t, bool, bool) {
  return 0;  // never chosen: batch_kernel offers it only on x86-64
}
#endif

}  // namespace vb::dem
