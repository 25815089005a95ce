#include "framework/core/simd.hpp"

#include "framework/core/errors.hpp"

namespace vb::simd {

Isa choose_isa(const std::string& request, const std::string& who, bool scalar_allowed) {
  if (scalar_allowed && request == "scalar") return Isa::scalar;
#if defined(__GNUC__) && defined(__x86_64__)
  __builtin_cpu_init();
  const bool has_avx2 = __builtin_cpu_supports("avx2"), has_avx512 = __builtin_cpu_supports("avx512f");
  if (request == "auto") return has_avx512 ? Isa::avx512 : has_avx2 ? Isa::avx2 : Isa::sse2;
  if (request == "sse2") return Isa::sse2;
  if (request == "avx2" && has_avx2) return Isa::avx2;
  if (request == "avx512" && has_avx512) return Isa::avx512;
  if (request == "avx2" || request == "avx512")
    throw ConfigError(who + ": simd '" + request + "' is not supported by this CPU");
#else
  if (request == "auto" || request == "sse2") return Isa::sse2;
#endif
  throw ConfigError(who + ": unknown simd '" + request + "' (auto, " + (scalar_allowed ? "scalar, " : "") +
                    "sse2, avx2, avx512)");
}

}  // namespace vb::simd
