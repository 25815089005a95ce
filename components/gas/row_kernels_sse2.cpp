// The momentum rows' runs two at a time (SSE2, the x86-64 baseline), and the run-time choice of
// the kernel's width.
#pragma GCC optimize("fp-contract=off")
#include "components/gas/row_kernels_impl.hpp"
//
#include "framework/core/simd.hpp"

namespace vb::gas {

double assemble_run_avx2(const MomentumRowFields& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                       std::size_t cell);
double assemble_run_avx512(const MomentumRowFields& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                         std::size_t cell);

int smart_faces_avx2(int count, const double* f, std::ptrdiff_t fa, std::ptrdiff_t fb, const double* u,
                     std::ptrdiff_t sd, double* Fh, double* Dh);
int smart_faces_avx512(int count, const double* f, std::ptrdiff_t fa, std::ptrdiff_t fb, const double* u,
                       std::ptrdiff_t sd, double* Fh, double* Dh);

void pressure_run_avx2(const PressureRowFields& a, const PressureRunStart& s, std::size_t r0, std::size_t n);
void pressure_run_avx512(const PressureRowFields& a, const PressureRunStart& s, std::size_t r0, std::size_t n);

namespace {
double assemble_run_one(const MomentumRowFields& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                        std::size_t cell) {
  return assemble_run<1>(a, pat, r0, n, node, cell);
}
void pressure_run_one(const PressureRowFields& a, const PressureRunStart& s, std::size_t r0, std::size_t n) {
  pressure_run<1>(a, s, r0, n);
}
void pressure_run_sse2(const PressureRowFields& a, const PressureRunStart& s, std::size_t r0, std::size_t n) {
  pressure_run<2>(a, s, r0, n);
}
double assemble_run_sse2(const MomentumRowFields& a, const RowPattern& pat, std::size_t r0, std::size_t n, std::size_t node,
                       std::size_t cell) {
  return assemble_run<2>(a, pat, r0, n, node, cell);
}
}  // namespace

GasRowKernels gas_row_kernels(const std::string& request) {
  switch (simd::choose_isa(request, "gas", true)) {
    case simd::Isa::scalar:
      return {nullptr, nullptr, nullptr, nullptr, nullptr, 1, "scalar"};
    case simd::Isa::avx2:
      return {assemble_run_avx2, smart_faces_avx2, pressure_run_avx2, assemble_run_one, pressure_run_one, 4, "avx2"};
    case simd::Isa::avx512:
      return {assemble_run_avx512, smart_faces_avx512, pressure_run_avx512, assemble_run_one, pressure_run_one, 8, "avx512"};
    default:
      return {assemble_run_sse2, nullptr, pressure_run_sse2, assemble_run_one, pressure_run_one, 2, "sse2"};  // the face pass's own SSE2 loop
  }
}

}  // namespace vb::gas
