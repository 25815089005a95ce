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

// The pair loop's candidate test over the list entries [k0, k1) of a thread's rows, W entries at
// a time across row boundaries (row_of gives each entry's particle i): queues the touching pairs
// into b in list order, evaluating each batch that fills, clears the history of a contact that
// has just ended, and sets history_set to the touching flags (NeighbourList::history_set).
// Returns the contacts queued. The same contacts in the same order as the scalar loop
// (contact_forces.cpp), so the sums are bitwise the same; batches are evaluated when fewer than W
// places are left, and where a batch ends does not change a sum (Batch::row). (PairFilter:
// contact_forces.hpp.)
std::size_t filter_pairs_avx2(Batch& b, const PairLoop& L, const std::uint32_t* row_of, const std::uint32_t* nbr,
                              std::uint8_t* history_set, std::uint32_t k0, std::uint32_t k1, bool rolling,
                              bool uniform);
std::size_t filter_pairs_avx512(Batch& b, const PairLoop& L, const std::uint32_t* row_of, const std::uint32_t* nbr,
                                std::uint8_t* history_set, std::uint32_t k0, std::uint32_t k1, bool rolling,
                                bool uniform);

// The rebuild's candidate test of particle i (position and radius pi) against the binned
// particles of the runs (their indices items[m], their positions binned[m]): appends to out, in
// run order, every j > i closer than r_i + r_j + skin, and adds to `half` and `touching` how many
// of those are closer than r_i + r_j + skin / 2 and r_i + r_j. Returns how many it appended; out
// must have room for all the runs' particles and 8 more. The same lists and counts as the scalar
// scan in neighbour_list.cpp. (CandidateScan: neighbour_list.hpp.)
std::uint32_t scan_candidates_avx512(const PosRad& pi, std::uint32_t i, double skin, const std::uint32_t* items,
                                     const PosRad* binned, const CandidateRuns& runs, std::uint32_t* out,
                                     std::size_t& half, std::uint32_t& touching);

struct BatchKernel {
  BatchEvaluator evaluate;
  PairFilter filter;  // nullptr: the scalar candidate test
  CandidateScan scan;  // nullptr: the scalar scan of the rebuild
  const char* isa;  // "sse2", "avx2", "avx512"
  int width;
};
// `request`: "auto" (the widest this CPU supports) or one ISA name; throws vb::ConfigError for
// an unknown name or one the CPU lacks.
BatchKernel batch_kernel(const std::string& request);

}  // namespace vb::dem
