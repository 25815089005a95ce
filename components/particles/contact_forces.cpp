#include "components/particles/contact_forces.hpp"

#include <omp.h>

#include <Eigen/Geometry>

#include "components/particles/kernels/rolling_friction.hpp"

namespace vb::dem {

namespace {

template <bool Rolling>
std::size_t pair_block(ParticleStore& s, NeighbourList& nl, const ContactContext& c, int t,
                       std::vector<ForceTorque>& spill) {
  const std::uint32_t lo = nl.row_block[t], hi = nl.row_block[t + 1];
  const std::uint32_t n_free = std::uint32_t(s.n_free);
  const PosRad* pos = s.pos.data();
  const VelSpin* vel = s.vel.data();
  ForceTorque* ft = s.ft.data();
  const std::uint32_t* nbr = nl.nbr.data();
  Eigen::Vector3d* hist = nl.history.data();
  const std::uint32_t* row = nl.row_start.data();
  const double dt = c.dt;
  std::size_t contacts = 0;

  for (std::uint32_t i = lo; i < hi; ++i) {
    const PosRad pi = pos[i];
    const VelSpin& vi = vel[i];
    const Eigen::Vector3d xi(pi.x, pi.y, pi.z), v_i(vi.vx, vi.vy, vi.vz), w_i(vi.wx, vi.wy, vi.wz);
    const PairCoefficients* crow = c.table + std::size_t(vi.material) * c.n_materials;
    Eigen::Vector3d f_i = Eigen::Vector3d::Zero(), t_i = Eigen::Vector3d::Zero();
    for (std::uint32_t k = row[i]; k < row[i + 1]; ++k) {
      const std::uint32_t j = nbr[k];
      const PosRad pj = pos[j];
      const double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
      const double rsum = pi.r + pj.r;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= rsum * rsum) {
        if (hist[k].x() != 0.0 || hist[k].y() != 0.0 || hist[k].z() != 0.0) hist[k].setZero();
        continue;
      }
      ++contacts;
      const VelSpin& vj = vel[j];
      const double r = std::sqrt(r2);
      const Eigen::Vector3d n = Eigen::Vector3d(dx, dy, dz) / r;
      const double r_eff = pi.r * pj.r / rsum;
      const double m_eff = vi.mass * vj.mass / (vi.mass + vj.mass);
      const Eigen::Vector3d w_j(vj.wx, vj.wy, vj.wz);
      const Eigen::Vector3d v_rel =
          v_i - Eigen::Vector3d(vj.vx, vj.vy, vj.vz) - (pi.r * w_i + pj.r * w_j).cross(n);
      const PairCoefficients& cc = crow[vj.material];
      const ContactForce f = hertz_mindlin(n, pi.r + pj.r - r, r_eff, m_eff, v_rel, hist[k], cc, dt);
      const Eigen::Vector3d nxf = n.cross(f.tangential);
      Eigen::Vector3d tq_i = -pi.r * nxf, tq_j = -pj.r * nxf;
      if constexpr (Rolling) {
        const Eigen::Vector3d m = rolling_resistance_torque(w_i - w_j, r_eff, f.normal, cc.rolling_friction);
        tq_i += m;
        tq_j -= m;
      }
      f_i += f.force;
      t_i += tq_i;
      if (j < n_free) {
        ForceTorque& o = j < hi ? ft[j] : spill[j - hi];
        o.fx -= f.force.x(), o.fy -= f.force.y(), o.fz -= f.force.z();
        o.tx += tq_j.x(), o.ty += tq_j.y(), o.tz += tq_j.z();
      }
    }
    ForceTorque& o = ft[i];
    o.fx += f_i.x(), o.fy += f_i.y(), o.fz += f_i.z();
    o.tx += t_i.x(), o.ty += t_i.y(), o.tz += t_i.z();
  }
  return contacts;
}

}  // namespace

std::size_t add_pair_forces(ParticleStore& s, NeighbourList& nl, const ContactContext& c,
                            std::vector<std::vector<ForceTorque>>& spill) {
  const int nt = nl.threads;
  spill.resize(nt);
  std::size_t contacts = 0;
#pragma omp parallel num_threads(nt) reduction(+ : contacts)
  {
    const int t = omp_get_thread_num();
    auto& buf = spill[t];
    buf.assign(nl.spill_extent[t], ForceTorque{0, 0, 0, 0, 0, 0});
    contacts = c.rolling ? pair_block<true>(s, nl, c, t, buf) : pair_block<false>(s, nl, c, t, buf);
#pragma omp barrier
    // Add the spills in thread order; each thread adds those landing in its own block.
    const std::uint32_t lo = nl.row_block[t], hi = nl.row_block[t + 1];
    for (int u = 0; u < t; ++u) {
      const std::uint32_t base = nl.row_block[u + 1];
      const std::uint32_t end = base + nl.spill_extent[u];
      for (std::uint32_t k = std::max(lo, base); k < std::min(hi, end); ++k) {
        const ForceTorque& a = spill[u][k - base];
        ForceTorque& o = s.ft[k];
        o.fx += a.fx, o.fy += a.fy, o.fz += a.fz, o.tx += a.tx, o.ty += a.ty, o.tz += a.tz;
      }
    }
  }
  return contacts;
}

std::size_t add_wall_forces(ParticleStore& s, NeighbourList& nl, const std::vector<Wall>& walls,
                            const std::vector<WallState>& states, const ContactContext& c) {
  const int nt = nl.threads;
  std::size_t contacts = 0;
#pragma omp parallel num_threads(nt) reduction(+ : contacts)
  {
    const int t = omp_get_thread_num();
    for (std::uint32_t k = nl.wall_block[t]; k < nl.wall_block[t + 1]; ++k) {
      const std::uint32_t i = nl.wall_particle[k];
      const std::uint16_t w = nl.wall_index[k];
      const WallState& ws = states[w];
      const PosRad p = s.pos[i];
      const Eigen::Vector3d x(p.x, p.y, p.z);
      const double d = walls[w].distance(x, ws);
      if (d >= p.r || d <= -p.r || !walls[w].covers(x, ws)) {
        nl.wall_history[k].setZero();
        continue;
      }
      ++contacts;
      const VelSpin& v = s.vel[i];
      const Eigen::Vector3d& n = ws.normal;
      const Eigen::Vector3d w_i(v.wx, v.wy, v.wz);
      // The wall's own surface velocity enters the relative velocity (CASE.md, "plate velocity").
      const Eigen::Vector3d v_rel = Eigen::Vector3d(v.vx, v.vy, v.vz) - ws.velocity - p.r * w_i.cross(n);
      const PairCoefficients& cc = c.table[std::size_t(v.material) * c.n_materials + walls[w].material()];
      const ContactForce f = hertz_mindlin(n, p.r - d, p.r, v.mass, v_rel, nl.wall_history[k], cc, c.dt);
      Eigen::Vector3d tq = -p.r * n.cross(f.tangential);
      if (c.rolling) tq += rolling_resistance_torque(w_i, p.r, f.normal, cc.rolling_friction);
      ForceTorque& o = s.ft[i];
      o.fx += f.force.x(), o.fy += f.force.y(), o.fz += f.force.z();
      o.tx += tq.x(), o.ty += tq.y(), o.tz += tq.z();
    }
  }
  return contacts;
}

}  // namespace vb::dem
