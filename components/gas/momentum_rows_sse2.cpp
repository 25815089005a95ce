// The plain momentum rows two at a time (SSE2, the x86-64 baseline), and the run-time choice of
// the kernel's width.
#pragma GCC optimize("fp-contract=off")
#include "components/gas/momentum_rows_impl.hpp"
//
#include "framework/core/errors.hpp"

namespace vb::gas {

double plain_rows_avx2(const PlainMomentumRows& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                       std::size_t cell);
double plain_rows_avx512(const PlainMomentumRows& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                         std::size_t cell);

namespace {
double plain_rows_sse2(const PlainMomentumRows& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                       std::size_t cell) {
  return plain_rows<2>(a, pat, r0, n, node, cell);
}
}  // namespace

MomentumRowsKernel momentum_rows_kernel(const std::string& request) {
  const MomentumRowsKernel scalar{nullptr, 1, "scalar"}, sse2{plain_rows_sse2, 2, "sse2"};
  if (request == "scalar") return scalar;
#if defined(__GNUC__) && defined(__x86_64__)
  const MomentumRowsKernel avx2{plain_rows_avx2, 4, "avx2"}, avx512{plain_rows_avx512, 8, "avx512"};
  __builtin_cpu_init();
  const bool has_avx2 = __builtin_cpu_supports("avx2"), has_avx512 = __builtin_cpu_supports("avx512f");
  if (request == "auto") return has_avx512 ? avx512 : has_avx2 ? avx2 : sse2;
  if (request == "sse2") return sse2;
  if (request == "avx2" && has_avx2) return avx2;
  if (request == "avx512" && has_avx512) return avx512;
  if (request == "avx2" || request == "avx512")
    throw ConfigError("gas: simd '" + request + "' is not supported by this CPU");
#else
  if (request == "auto" || request == "sse2") return sse2;
#endif
  throw ConfigError("gas: unknown simd '" + request + "' (auto, scalar, sse2, avx2, avx512)");
}

}  // namespace vb::gas
