// The momentum rows' runs 8 at a time (avx512), chosen at run time when the CPU has it
// (row_kernels_sse2.cpp).
#if defined(__GNUC__) && defined(__x86_64__)
#pragma GCC target("avx512f")
#endif
#pragma GCC optimize("fp-contract=off")
#include "components/gas/row_kernels_impl.hpp"

namespace vb::gas {

double assemble_run_avx512(const MomentumRowFields& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                       std::size_t cell) {
  return assemble_run<8>(a, pat, r0, n, node, cell);
}

int smart_faces_avx512(int count, const double* f, std::ptrdiff_t fa, std::ptrdiff_t fb, const double* u,
                     std::ptrdiff_t sd, double* Fh, double* Dh) {
  return smart_faces<8>(count, f, fa, fb, u, sd, Fh, Dh);
}

void pressure_run_avx512(const PressureRowFields& a, const PressureRunStart& s, std::size_t r0, std::size_t n) {
  pressure_run<8>(a, s, r0, n);
}

}  // namespace vb::gas
