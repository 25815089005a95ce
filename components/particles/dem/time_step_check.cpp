#include "components/particles/dem/time_step_check.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <sstream>

#include "components/particles/dem/kernels/effective_properties.hpp"
#include "components/particles/dem/kernels/time_scales.hpp"
#include "framework/core/errors.hpp"

namespace vb::dem {

namespace {
constexpr double kMaxStepPerContact = 0.4;  // dt / t_c
}  // namespace

TimeStepReport check_time_step(const MaterialTable& mats, const std::vector<int>& pm,
                               const std::vector<int>& wm, double rmin, double mmin, double dt,
                               double speed, bool allow_large_dt) {
  TimeStepReport r;
  r.dt = dt;
  r.rayleigh_time = std::numeric_limits<double>::infinity();
  r.contact_duration = std::numeric_limits<double>::infinity();
  for (int a : pm) {
    const Material& m = mats[a];
    r.rayleigh_time = std::min(r.rayleigh_time, rayleigh_time(rmin, m.density, shear_modulus(m.young, m.poisson), m.poisson));
    // The shortest contacts: two of the smallest particles, and one against a wall.
    for (int b : pm)
      r.contact_duration = std::min(r.contact_duration,
                                    hertz_contact_duration(0.5 * mmin, 0.5 * rmin, mats.effective_young(a, b), speed));
    for (int b : wm)
      r.contact_duration = std::min(r.contact_duration,
                                    hertz_contact_duration(mmin, rmin, mats.effective_young(a, b), speed));
  }
  std::ostringstream os;
  os << "DEM time step dt = " << dt << " s; Rayleigh time T_R = " << r.rayleigh_time
     << " s (dt = " << dt / r.rayleigh_time << " T_R); Hertz contact duration at " << speed
     << " m/s t_c = " << r.contact_duration << " s (" << r.contact_duration / dt << " steps)";
  r.message = os.str();
  if (dt > r.rayleigh_time && !allow_large_dt)
    throw RunError(r.message + ": dt exceeds the Rayleigh time; reduce dt below T_R (or accept the larger "
                   "restitution error, tests/hard/README.md case 1, with allow_large_dt: true)");
  // Below 2.5 steps per contact an impact is no longer resolved and gains energy (measured
  // restitution +68 % particle-particle and +124 % particle-wall at 2 steps, tests/hard case 1),
  // whatever allow_large_dt says.
  if (dt > kMaxStepPerContact * r.contact_duration)
    throw RunError(r.message + ": fewer than " + std::to_string(1.0 / kMaxStepPerContact).substr(0, 3) +
                   " steps per contact at the impact speed: impacts are not resolved and gain energy; reduce dt "
                   "(allow_large_dt does not lift this)");
  if (dt > 0.2 * r.rayleigh_time) spdlog::warn("{}: dt > 0.2 T_R", r.message);
  else spdlog::debug("{}", r.message);
  return r;
}

}  // namespace vb::dem
