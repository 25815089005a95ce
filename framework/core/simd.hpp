#pragma once
// What the SIMD kernels of the components share: the vector types of W doubles (GCC/Clang vector
// extensions) and the run-time choice of an instruction set from a request ("auto", or one by
// name). The kernels themselves stay with their physics (the DEM's pair batches, the gas's
// momentum rows); each is compiled once per instruction set with FMA contraction off, so every
// width computes the scalar code's bits.
#include <cstdint>
#include <string>

namespace vb::simd {

// W doubles and a mask of W lanes. (GCC ignores a vector_size that depends on a template
// parameter: one specialisation per width.)
template <int W> struct Lanes;
template <> struct Lanes<1> {  // one lane: the same kernels row by row
  typedef double value __attribute__((vector_size(8)));
  typedef std::int64_t mask __attribute__((vector_size(8)));
};
template <> struct Lanes<2> {
  typedef double value __attribute__((vector_size(16)));
  typedef std::int64_t mask __attribute__((vector_size(16)));
};
template <> struct Lanes<4> {
  typedef double value __attribute__((vector_size(32)));
  typedef std::int64_t mask __attribute__((vector_size(32)));
};
template <> struct Lanes<8> {
  typedef double value __attribute__((vector_size(64)));
  typedef std::int64_t mask __attribute__((vector_size(64)));
};

enum class Isa { scalar, sse2, avx2, avx512 };

// The instruction set a request names: "auto" is the widest this CPU has, "sse2", "avx2" and
// "avx512" themselves, "scalar" (where `scalar_allowed`) none. A ConfigError, prefixed with
// `who` ("DEM", "gas"), for an unknown name or one this CPU lacks.
Isa choose_isa(const std::string& request, const std::string& who, bool scalar_allowed);

}  // namespace vb::simd
