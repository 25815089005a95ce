#include "components/particles/contact_forces.hpp"

#include <omp.h>

#include <algorithm>

#include "components/particles/kernels/rolling_friction.hpp"

namespace vb::dem {

namespace {

VB_DEM_INLINE void add(ForceTorque& o, Vec3 f, Vec3 t) {
  o.fx += f.x, o.fy += f.y, o.fz += f.z;
  o.tx += t.x, o.ty += t.y, o.tz += t.z;
}

template <bool Rolling>
std::size_t pair_block(ParticleStore& s, NeighbourList& nl, const ContactContext& c, int t,
                       ForceTorque* spill) {
  const std::uint32_t lo = nl.row_block[t], hi = nl.row_block[t + 1];
  const std::uint32_t n_free = std::uint32_t(s.n_free);
  const PosRad* __restrict pos = s.pos.data();
  const VelSpin* __restrict vel = s.vel.data();
  ForceTorque* __restrict ft = s.ft.data();
  const std::uint32_t* __restrict nbr = nl.nbr.data();
  Vec3* __restrict hist = nl.history.data();
  const std::uint32_t* __restrict row = nl.row_start.data();
  const double dt = c.dt;
  std::size_t contacts = 0;

  for (std::uint32_t i = lo; i < hi; ++i) {
    const PosRad pi = pos[i];
    const VelSpin vi = vel[i];
    const Vec3 v_i{vi.vx, vi.vy, vi.vz}, w_i{vi.wx, vi.wy, vi.wz};
    const PairCoefficients* crow = c.table + std::size_t(vi.material) * c.n_materials;
    Vec3 f_i{}, t_i{};
    const std::uint32_t end = row[i + 1];
    for (std::uint32_t k = row[i]; k < end; ++k) {
      const std::uint32_t j = nbr[k];
      const PosRad pj = pos[j];
      const Vec3 d{pi.x - pj.x, pi.y - pj.y, pi.z - pj.z};
      const double rsum = pi.r + pj.r;
      const double r2 = norm2(d);
      if (r2 >= rsum * rsum) {
        if (!is_zero(hist[k])) hist[k] = Vec3{};
        continue;
      }
      ++contacts;
      const VelSpin& vj = vel[j];
      const double r = std::sqrt(r2);
      const double msum = vi.mass + vj.mass;
      // One division for 1/r, R* = R_i R_j / (R_i + R_j) and m* = m_i m_j / (m_i + m_j).
      const double inv = 1.0 / (r * rsum * msum);
      const Vec3 n = (rsum * msum * inv) * d;
      const double r_eff = pi.r * pj.r * (r * msum * inv);
      const double m_eff = vi.mass * vj.mass * (r * rsum * inv);
      const Vec3 w_j{vj.wx, vj.wy, vj.wz};
      const Vec3 v_rel = v_i - Vec3{vj.vx, vj.vy, vj.vz} - cross(pi.r * w_i + pj.r * w_j, n);
      const PairCoefficients& cc = crow[vj.material];
      const ContactForce f = hertz_mindlin(n, rsum - r, r_eff, m_eff, v_rel, hist[k], cc, dt);
      const Vec3 nxf = cross(n, f.tangential);
      Vec3 tq_i = -pi.r * nxf, tq_j = -pj.r * nxf;
      if constexpr (Rolling) {
        const Vec3 m = rolling_resistance_torque(w_i - w_j, r_eff, f.normal, cc.rolling_friction);
        tq_i += m;
        tq_j -= m;
      }
      f_i += f.force;
      t_i += tq_i;
      if (j < n_free) add(j < hi ? ft[j] : spill[j - hi], -f.force, tq_j);
    }
    add(ft[i], f_i, t_i);
  }
  return contacts;
}

}  // namespace

std::size_t add_pair_forces(ParticleStore& s, NeighbourList& nl, const ContactContext& c,
                            std::vector<std::vector<ForceTorque>>& spill) {
  const int nt = nl.threads;
  spill.resize(nt);
  auto block = [&](int t) {
    auto& buf = spill[t];
    buf.assign(nl.spill_extent[t], ForceTorque{0, 0, 0, 0, 0, 0});
    return c.rolling ? pair_block<true>(s, nl, c, t, buf.data()) : pair_block<false>(s, nl, c, t, buf.data());
  };
  if (nt == 1) return block(0);  // no OpenMP region: a team costs microseconds per call
  std::size_t contacts = 0;
#pragma omp parallel num_threads(nt) reduction(+ : contacts)
  {
    const int t = omp_get_thread_num();
    contacts = block(t);
#pragma omp barrier
    // Add the spills in thread order; each thread adds those landing in its own block.
    const std::uint32_t lo = nl.row_block[t], hi = nl.row_block[t + 1];
    for (int u = 0; u < t; ++u) {
      const std::uint32_t base = nl.row_block[u + 1];
      const std::uint32_t end = base + nl.spill_extent[u];
      for (std::uint32_t k = std::max(lo, base); k < std::min(hi, end); ++k) {
        const ForceTorque& a = spill[u][k - base];
        add(s.ft[k], {a.fx, a.fy, a.fz}, {a.tx, a.ty, a.tz});
      }
    }
  }
  return contacts;
}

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
    // The wall's own surface velocity enters the relative velocity (CASE.md, "plate velocity").
    const Vec3 v_rel = Vec3{v.vx, v.vy, v.vz} - Vec3(ws.velocity) - p.r * cross(w_i, n);
    const PairCoefficients& cc = c.table[std::size_t(v.material) * c.n_materials + walls[w].material()];
    const ContactForce f = hertz_mindlin(n, p.r - d, p.r, v.mass, v_rel, nl.wall_history[k], cc, c.dt);
    Vec3 tq = -p.r * cross(n, f.tangential);
    if (c.rolling) tq += rolling_resistance_torque(w_i, p.r, f.normal, cc.rolling_friction);
    add(s.ft[i], f.force, tq);
  }
  return contacts;
}
}  // namespace

std::size_t add_wall_forces(ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                            const std::vector<WallState>& states, const ContactContext& c) {
  const int nt = nl.threads;
  if (nt == 1) return wall_block(s, nl, walls, states, c, 0);
  std::size_t contacts = 0;
#pragma omp parallel num_threads(nt) reduction(+ : contacts)
  contacts = wall_block(s, nl, walls, states, c, omp_get_thread_num());
  return contacts;
}

}  // namespace vb::dem
