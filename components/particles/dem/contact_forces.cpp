#include "components/particles/dem/contact_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>

#include "components/particles/dem/kernels/rolling_friction.hpp"
#include "components/particles/dem/pair_batch.hpp"

namespace vb::dem {

namespace {

VB_DEM_INLINE void add(ForceTorque& o, const Vec3& f, const Vec3& t) {
  o.fx += f.x, o.fy += f.y, o.fz += f.z;
  o.tx += t.x, o.ty += t.y, o.tz += t.z;
}

std::size_t pair_block(ParticleStore& s, NeighbourList& nl, const ContactContext& c, int t, ForceTorque* spill) {
  const std::uint32_t lo = nl.row_block[t], hi = nl.row_block[t + 1];
  const PairLoop L{s.pos.data(), s.vel.data(), s.ft.data(), spill, nl.history.data(), &c, hi, std::uint32_t(s.n_free)};
  const BatchEvaluator evaluate = c.kernel;
  const bool rolling = c.rolling, uniform = c.n_materials == 1;
  const PosRad* __restrict pos = s.pos.data();
  const std::uint32_t* __restrict nbr = nl.nbr.data();
  Vec3* __restrict hist = nl.history.data();
  std::uint8_t* __restrict set = nl.history_set.data();
  const std::uint32_t* __restrict row = nl.row_start.data();
  std::size_t contacts = 0;
  Batch b;
  if (c.filter && nl.pair_row.size() == nl.nbr.size()) {
    contacts = c.filter(b, L, nl.pair_row.data(), nbr, set, row[lo], row[hi], rolling, uniform);
    if (b.count > 0) contacts += std::size_t(b.count), evaluate(b, L, rolling, uniform);
    flush_row(b, s.ft.data());
    return contacts;
  }
  for (std::uint32_t i = lo; i < hi; ++i) {
    const PosRad pi = pos[i];
    const std::uint32_t end = row[i + 1];
    for (std::uint32_t k = row[i]; k < end; ++k) {
      const std::uint32_t j = nbr[k];
      const PosRad pj = pos[j];
      const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
      const double rsum = pi.r + pj.r;
      // Branch-free queueing (about a third of the candidates are not touching, in no
      // predictable pattern): the entry is always written, the count advances on contact.
      const bool touching = dx * dx + dy * dy + dz * dz < rsum * rsum;
      b.i[b.count] = i, b.j[b.count] = j, b.k[b.count] = k;
      b.count += touching;
      // A contact just ended (rare): its history goes back to zero. The flag byte stands in for
      // reading the history itself, which cost more than the distance test.
      if (!touching & (set[k] != 0) && !is_zero(hist[k])) hist[k] = Vec3{};
      set[k] = touching;
      if (b.count == kBatch) contacts += kBatch, evaluate(b, L, rolling, uniform);
    }
  }
  if (b.count > 0) contacts += std::size_t(b.count), evaluate(b, L, rolling, uniform);
  flush_row(b, s.ft.data());
  return contacts;
}

}  // namespace

namespace {
std::size_t wall_block(ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                       const std::vector<WallState>& states, const ContactContext& c, int t) {
  std::size_t contacts = 0;
  for (std::uint32_t k = nl.wall_block[t]; k < nl.wall_block[t + 1]; ++k) {
    const std::uint32_t i = nl.wall_particle[k];
    const std::uint16_t w = nl.wall_index[k];
    const WallState& ws = states[w];
    const PosRad p = s.pos[i];
    const Vec3 x{p.x, p.y, p.z};
    const Vec3 n = ws.normal;
    const double d = dot(x - Vec3(ws.point), n);
    if (d >= p.r || d <= -p.r || (walls[w].is_bounded() && !walls[w].covers({p.x, p.y, p.z}, ws))) {
      if (!is_zero(nl.wall_history[k])) nl.wall_history[k] = Vec3{};
      continue;
    }
    ++contacts;
    const VelSpin& v = s.vel[i];
    const Vec3 w_i{v.wx, v.wy, v.wz};
    // The wall's own surface velocity enters the relative velocity (docs/CASE.md, "plate velocity").
    const Vec3 v_rel = Vec3{v.vx, v.vy, v.vz} - Vec3(ws.velocity) - p.r * cross(w_i, n);
    const PairCoefficients& cc = c.table[std::size_t(v.material) * c.n_materials + walls[w].material()];
    const ContactForce f = hertz_mindlin(n, p.r - d, p.r, s.mass[i], v_rel, nl.wall_history[k], cc, c.dt);
    Vec3 tq = -p.r * cross(n, f.tangential);
    if (c.rolling) tq += rolling_resistance_torque(w_i, p.r, f.normal, cc.rolling_friction);
    add(s.ft[i], f.force, tq);
  }
  return contacts;
}
}  // namespace

ContactCounts contact_forces_in_region(int t, ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                                       const std::vector<WallState>& states, const ContactContext& c,
                                       std::vector<std::vector<ForceTorque>>& spill) {
  using Clock = std::chrono::steady_clock;
  ContactCounts out;
  const Clock::time_point t0 = Clock::now();
  auto& buf = spill[t];
  buf.assign(nl.spill_extent[t], ForceTorque{0, 0, 0, 0, 0, 0});
  out.pairs = pair_block(s, nl, c, t, buf.data());
  if (nl.threads > 1) {
#pragma omp barrier
    const std::uint32_t lo = nl.row_block[t], hi = nl.row_block[t + 1];
    for (int u = 0; u < t; ++u) {
      const std::uint32_t base = nl.row_block[u + 1];
      const std::uint32_t end = base + nl.spill_extent[u];
      for (std::uint32_t k = std::max(lo, base); k < std::min(hi, end); ++k) {
        const ForceTorque& a = spill[u][k - base];
        add(s.ft[k], {a.fx, a.fy, a.fz}, {a.tx, a.ty, a.tz});
      }
    }
#pragma omp barrier
  }
  const Clock::time_point t1 = Clock::now();
  out.walls = wall_block(s, nl, walls, states, c, t);
  out.pair_seconds = std::chrono::duration<double>(t1 - t0).count();
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  return out;
}

ContactCounts add_contact_forces(ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                                 const std::vector<WallState>& states, const ContactContext& c,
                                 std::vector<std::vector<ForceTorque>>& spill) {
  const int nt = nl.threads;
  spill.resize(nt);
  // The lists keep their flags (rebuild, restore); this is for lists whose histories were edited.
  if (nl.history_set.size() != nl.history.size()) nl.mark_histories();
  // No OpenMP region for one thread: a team costs microseconds per call.
  if (nt == 1) return contact_forces_in_region(0, s, nl, walls, states, c, spill);
  std::vector<ContactCounts> part(nt);
#pragma omp parallel num_threads(nt)
  part[omp_get_thread_num()] = contact_forces_in_region(omp_get_thread_num(), s, nl, walls, states, c, spill);
  ContactCounts out = part[0];
  for (int t = 1; t < nt; ++t) out.pairs += part[t].pairs, out.walls += part[t].walls;
  return out;
}

}  // namespace vb::dem
