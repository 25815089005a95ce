// The pair-batch kernel at the build's baseline width (SSE2 on x86-64: 2 lanes), and the
// run-time choice between the variants.
#pragma GCC optimize("fp-contract=off")
#include "components/particles/dem/pair_batch_impl.hpp"
//
#include "framework/core/errors.hpp"

namespace vb::dem {

void evaluate_batch_sse2(Batch& b, const PairLoop& L, bool rolling, bool uniform) {
  evaluate_any<2>(b, L, rolling, uniform);
}

BatchKernel batch_kernel(const std::string& request) {
  const BatchKernel sse2{evaluate_batch_sse2, nullptr, nullptr, "sse2", 2};
#if defined(__GNUC__) && defined(__x86_64__)
  const BatchKernel avx2{evaluate_batch_avx2, filter_pairs_avx2, nullptr, "avx2", 4},
      avx512{evaluate_batch_avx512, filter_pairs_avx512, scan_candidates_avx512, "avx512", 8};
  __builtin_cpu_init();
  const bool has_avx2 = __builtin_cpu_supports("avx2"), has_avx512 = __builtin_cpu_supports("avx512f");
  if (request == "auto") return has_avx512 ? avx512 : has_avx2 ? avx2 : sse2;
  if (request == "sse2") return sse2;
  if (request == "avx2" && has_avx2) return avx2;
  if (request == "avx512" && has_avx512) return avx512;
  if (request == "avx2" || request == "avx512")
    throw ConfigError("DEM: simd '" + request + "' is not supported by this CPU");
#else
  if (request == "auto" || request == "sse2") return sse2;
#endif
  throw ConfigError("DEM: unknown simd '" + request + "' (auto, sse2, avx2, avx512)");
}

}  // namespace vb::dem
