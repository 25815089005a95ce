#include "components/particles/diagnostics.hpp"

#include <cmath>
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
