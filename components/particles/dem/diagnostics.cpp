#include "components/particles/dem/diagnostics.hpp"

#include <cmath>
#include <algorithm>
#include <sstream>

#include "framework/core/errors.hpp"

namespace vb::dem {

std::optional<NonFinite> find_non_finite(const ParticleStore& s) {
  auto fin = [](double a, double b, double c) { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); };
  for (std::size_t i = 0; i < s.n_free; ++i) {
    const PosRad& p = s.pos[i];
    const VelSpin& v = s.vel[i];
    const ForceTorque& f = s.ft[i];
    if (!fin(p.x, p.y, p.z)) return NonFinite{i, "position"};
    if (!fin(v.vx, v.vy, v.vz)) return NonFinite{i, "velocity"};
    if (!fin(v.wx, v.wy, v.wz)) return NonFinite{i, "angular velocity"};
    if (!fin(f.fx, f.fy, f.fz)) return NonFinite{i, "force"};
    if (!fin(f.tx, f.ty, f.tz)) return NonFinite{i, "torque"};
  }
  return std::nullopt;
}

void throw_non_finite(const ParticleStore& s, const NonFinite& bad, double time) {
  const PosRad& p = s.pos[bad.index];
  std::ostringstream os;
  os << "DEM: non-finite " << bad.quantity << " of particle " << s.source[bad.index] << " (id "
     << s.id[bad.index] << ") at t = " << time << " s";
  os.precision(17);
  os << "; position (" << p.x << ", " << p.y << ", " << p.z << ")";
  throw RunError(os.str());
}

std::size_t count_outside(const ParticleStore& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::size_t n = 0;
  for (const PosRad& p : s.pos)
    n += !(p.x >= lo.x() && p.x <= hi.x() && p.y >= lo.y() && p.y <= hi.y() && p.z >= lo.z() && p.z <= hi.z());
  return n;
}

}  // namespace vb::dem

namespace vb::dem {

std::vector<OutsideParticle> find_outside(const ParticleStore& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  static const char* names[3][2] = {{"x-", "x+"}, {"y-", "y+"}, {"z-", "z+"}};
  std::vector<OutsideParticle> out;
  for (std::size_t i = 0; i < s.n_free; ++i) {
    const PosRad& p = s.pos[i];
    const double x[3] = {p.x, p.y, p.z};
    OutsideParticle o{i, "", 0.0};
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(x[c])) {
        o.face = "?", o.beyond = INFINITY;
        break;
      }
      if (lo[c] - x[c] > o.beyond) o.face = names[c][0], o.beyond = lo[c] - x[c];
      if (x[c] - hi[c] > o.beyond) o.face = names[c][1], o.beyond = x[c] - hi[c];
    }
    if (!o.face.empty()) out.push_back(o);
  }
  return out;
}

DomainClearance domain_clearance(const ParticleStore& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  DomainClearance c;
  for (int a = 0; a < 3; ++a) c.lo[a] = c.hi[a] = INFINITY;
  for (std::size_t i = 0; i < s.n_free; ++i) {
    const PosRad& p = s.pos[i];
    const double x[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(x[a])) {  // std::min would drop a NaN: make it count as outside
        c.lo[a] = c.hi[a] = -INFINITY;
        continue;
      }
      c.lo[a] = std::min(c.lo[a], x[a] - lo[a]);
      c.hi[a] = std::min(c.hi[a], hi[a] - x[a]);
    }
  }
  return c;
}

OverlapSummary find_deep_overlaps(const ParticleStore& s, const NeighbourList& nl, const std::vector<Wall>& walls,
                                  const std::vector<WallState>& states, double threshold) {
  OverlapSummary r;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i) {
    const PosRad& a = s.pos[i];
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const PosRad& b = s.pos[nl.nbr[k]];
      const double d = std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
      const double f = (a.r + b.r - d) / (2.0 * std::min(a.r, b.r));
      if (f > threshold) ++r.count;
      if (f > r.worst_fraction) r.worst_fraction = f, r.i = i, r.j = nl.nbr[k], r.wall = -1;
    }
  }
  for (std::size_t k = 0; k < nl.wall_particle.size(); ++k) {
    const std::size_t i = nl.wall_particle[k];
    const int w = nl.wall_index[k];
    const PosRad& a = s.pos[i];
    const Eigen::Vector3d x(a.x, a.y, a.z);
    if (!walls[w].covers(x, states[w])) continue;
    const double f = (a.r - walls[w].distance(x, states[w])) / (2.0 * a.r);
    if (f > threshold) ++r.count;
    if (f > r.worst_fraction) r.worst_fraction = f, r.i = i, r.wall = w;
  }
  return r;
}

}  // namespace vb::dem
