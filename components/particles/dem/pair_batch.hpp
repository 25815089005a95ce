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
  // The row whose contacts the last evaluation ended in, and their sum so far: carried into the
  // next batch and added to the row's particle once, when the row ends (flush_row). So a row's
  // sum never depends on where the batch boundaries fell, which depends on the rows before it:
  // the force on a particle is then the same whatever the other particles of the store are
  // (a rank's store holds a subset of the particles, issue 13).
  static constexpr std::uint32_t kNoRow = 0xffffffffu;
  std::uint32_t row = kNoRow;
  double row_sum[6] = {0, 0, 0, 0, 0, 0};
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
// The sum of the last row is carried in the batch (Batch::row), not added: call flush_row after
// the last evaluation.
using BatchEvaluator = void (*)(Batch&, const PairLoop&, bool rolling, bool uniform);

void evaluate_batch_sse2(Batch&, const PairLoop&, bool rolling, bool uniform);
void evaluate_batch_avx2(Batch&, const PairLoop&, bool rolling, bool uniform);
void evaluate_batch_avx512(Batch&, const PairLoop&, bool rolling, bool uniform);

inline void flush_row(Batch& b, ForceTorque* ft) {
  if (b.row == Batch::kNoRow) return;
  ForceTorque& o = ft[b.row];
  o.fx += b.row_sum[0], o.fy += b.row_sum[1], o.fz += b.row_sum[2];
  o.tx += b.row_sum[3], o.ty += b.row_sum[4], o.tz += b.row_sum[5];
  b.row = Batch::kNoRow;
  for (double& v : b.row_sum) v = 0.0;
}

struct BatchKernel {
  BatchEvaluator evaluate;
  const char* isa;  // "sse2", "avx2", "avx512"
  int width;
};
// `request`: "auto" (the widest this CPU supports) or one ISA name; throws vb::ConfigError for
// an unknown name or one the CPU lacks.
BatchKernel batch_kernel(const std::string& request);

}  // namespace vb::dem
