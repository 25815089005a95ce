#pragma once
// Batches of particle-pair contacts for the SIMD contact kernel. The pair loop
// (contact_forces.cpp) finds the contacts of a thread's rows by a scalar distance test and
// queues them; each full batch is evaluated W contacts at a time by the widest kernel the CPU
// offers (SSE2, AVX2 or AVX-512: each compiled in its own translation unit and chosen at run
// time, so the default -O3 build runs at the machine's width) and applied in list order, so the
// sums are the same for any W and every ISA gives bitwise the same results.
#include <cstdint>
#include <string>

#include "components/particles/dem/contact_forces.hpp"
#include "components/particles/dem/kernels/vec3.hpp"
#include "components/particles/dem/particle_store.hpp"

namespace vb::dem {

constexpr int kBatch = 64;  // a multiple of every pack width

struct Batch {
  alignas(64) std::uint32_t i[kBatch];
  alignas(64) std::uint32_t j[kBatch];
  alignas(64) std::uint32_t k[kBatch];
  alignas(64) double out[12][kBatch];  // force on i, torque on i, torque on j, new history
  int count = 0;
};

struct PairLoop {
  const PosRad* __restrict pos;
  const VelSpin* __restrict vel;
  ForceTorque* __restrict ft;
  ForceTorque* __restrict spill;
  Vec3* __restrict hist;
  const ContactContext* c;
  std::uint32_t hi, n_free;
};

// Evaluates the queued contacts and adds their forces, torques and histories; empties the batch.
using BatchEvaluator = void (*)(Batch&, const PairLoop&, bool rolling, bool uniform);

void evaluate_batch_sse2(Batch&, const PairLoop&, bool rolling, bool uniform);
void evaluate_batch_avx2(Batch&, const PairLoop&, bool rolling, bool uniform);
void evaluate_batch_avx512(Batch&, const PairLoop&, bool rolling, bool uniform);

struct BatchKernel {
  BatchEvaluator evaluate;
  const char* isa;  // "sse2", "avx2", "avx512"
  int width;
};
// `request`: "auto" (the widest this CPU supports) or one ISA name; throws vb::ConfigError for
// an unknown name or one the CPU lacks.
BatchKernel batch_kernel(const std::string& request);

}  // namespace vb::dem
