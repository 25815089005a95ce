// The pair-batch kernel at the build's baseline width (SSE2 on x86-64: 2 lanes), and the
// run-time choice between the variants.
#pragma GCC optimize("fp-contract=off")
#include "components/particles/dem/pair_batch_impl.hpp"
//
#include "framework/core/simd.hpp"

namespace vb::dem {

void evaluate_batch_sse2(Batch& b, const PairLoop& L, bool rolling, bool uniform) {
  evaluate_any<2>(b, L, rolling, uniform);
}

BatchKernel batch_kernel(const std::string& request) {
  const BatchKernel sse2{evaluate_batch_sse2, nullptr, nullptr, "sse2", 2};
  const simd::Isa isa = simd::choose_isa(request, "DEM", false);
#if defined(__GNUC__) && defined(__x86_64__)
  if (isa == simd::Isa::avx512) return {evaluate_batch_avx512, filter_pairs_avx512, scan_candidates_avx512, "avx512", 8};
  if (isa == simd::Isa::avx2) return {evaluate_batch_avx2, filter_pairs_avx2, nullptr, "avx2", 4};
#endif
  (void)isa;
  return sse2;
}

}  // namespace vb::dem
