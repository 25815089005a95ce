#include "components/particles/time_step_check.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <sstream>

#include "components/particles/kernels/effective_properties.hpp"
#include "components/particles/kernels/time_scales.hpp"
#include "framework/core/errors.hpp"

namespace vb::dem {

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
    throw RunError(r.message + ": dt exceeds the Rayleigh time; reduce dt or allow it explicitly");
  if (dt > 0.2 * r.rayleigh_time) spdlog::warn("{}: dt > 0.2 T_R", r.message);
  else spdlog::debug("{}", r.message);
  return r;
}

}  // namespace vb::dem
