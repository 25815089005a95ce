// The pair-batch kernel with AVX2 (4 lanes), chosen at run time when the CPU has it.
#if defined(__GNUC__) && defined(__x86_64__)
#pragma GCC target("avx2")
#endif
#pragma GCC optimize("fp-contract=off")
#include "components/particles/dem/pair_batch_impl.hpp"

namespace vb::dem {

void evaluate_batch_avx2(Batch& b, const PairLoop& L, bool rolling, bool uniform) {
#if defined(__GNUC__) && defined(__x86_64__)
  evaluate_any<4>(b, L, rolling, uniform);
#else
  evaluate_batch_sse2(b, L, rolling, uniform);
#endif
}

}  // namespace vb::dem
