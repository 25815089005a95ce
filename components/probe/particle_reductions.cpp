#include "components/probe/particle_reductions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vb::probe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// sum m w(v_i) / sum m over the selection; NaN when empty or massless.
template <class F>
double mass_mean(const ParticleSet& p, const std::vector<std::size_t>& sel, F value) {
  double m = 0.0, s = 0.0;
  for (std::size_t i : sel) {
    m += p.mass[i];
    s += p.mass[i] * value(i);
  }
  return m > 0.0 ? s / m : kNaN;
}

}  // namespace

bool ParticleFilter::keeps(const ParticleSet& p, std::size_t i) const {
  if (stride > 1 && p.id[i] % stride != 0) return false;
  const bool prescribed = p.kind[i] == std::uint8_t(ParticleKind::prescribed);
  if ((kind == KindFilter::free && prescribed) || (kind == KindFilter::prescribed && !prescribed)) return false;
  if (has_region) {
    const Eigen::Vector3d& x = p.position[i];
    if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) return false;
  }
  return true;
}

void select_particles(const ParticleSet& p, const ParticleFilter& f, std::vector<std::size_t>& out) {
  out.clear();
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (f.keeps(p, i)) out.push_back(i);
}

double total_mass(const ParticleSet& p, const std::vector<std::size_t>& sel) {
  double m = 0.0;
  for (std::size_t i : sel) m += p.mass[i];
  return m;
}

Eigen::Vector3d centre_of_mass(const ParticleSet& p, const std::vector<std::size_t>& sel) {
  Eigen::Vector3d c;
  for (int a = 0; a < 3; ++a) c[a] = mass_mean(p, sel, [&](std::size_t i) { return p.position[i][a]; });
  return c;
}

Eigen::Vector3d mean_velocity(const ParticleSet& p, const std::vector<std::size_t>& sel) {
  Eigen::Vector3d u;
  for (int a = 0; a < 3; ++a) u[a] = mass_mean(p, sel, [&](std::size_t i) { return p.velocity[i][a]; });
  return u;
}

double rms_velocity(const ParticleSet& p, const std::vector<std::size_t>& sel, int axis) {
  return std::sqrt(mass_mean(p, sel, [&](std::size_t i) {
    return axis < 0 ? p.velocity[i].squaredNorm() : p.velocity[i][axis] * p.velocity[i][axis];
  }));
}

double granular_temperature(const ParticleSet& p, const std::vector<std::size_t>& sel, int axis) {
  const Eigen::Vector3d u = mean_velocity(p, sel);
  if (axis >= 0) {
    return mass_mean(p, sel, [&](std::size_t i) {
      const double c = p.velocity[i][axis] - u[axis];
      return c * c;
    });
  }
  return mass_mean(p, sel, [&](std::size_t i) { return (p.velocity[i] - u).squaredNorm(); }) / 3.0;
}

double kinetic_energy(const ParticleSet& p, const std::vector<std::size_t>& sel) {
  double e = 0.0;
  for (std::size_t i : sel) e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
  return e;
}

double height_percentile(const ParticleSet& p, const std::vector<std::size_t>& sel, double percent) {
  if (sel.empty()) return kNaN;
  std::vector<double> z;
  z.reserve(sel.size());
  for (std::size_t i : sel) z.push_back(p.position[i].z());
  const double rank = (double(z.size()) - 1.0) * std::clamp(percent, 0.0, 100.0) / 100.0;
  const std::size_t k = std::size_t(std::floor(rank));
  // Only the two order statistics around the rank are needed: a selection, not a full sort.
  std::nth_element(z.begin(), z.begin() + std::ptrdiff_t(k), z.end());
  const double lower = z[k];
  if (k + 1 >= z.size()) return lower;
  const double upper = *std::min_element(z.begin() + std::ptrdiff_t(k) + 1, z.end());
  return lower + (rank - double(k)) * (upper - lower);
}

const char* units_of(Reduce r) {
  switch (r) {
    case Reduce::count: return "1";
    case Reduce::centre_of_mass: return "m";
    case Reduce::mean_velocity: return "m/s";
    case Reduce::rms_velocity: return "m/s";
    case Reduce::granular_temperature: return "m^2/s^2";
    case Reduce::kinetic_energy: return "J";
    case Reduce::height_percentile: return "m";
  }
  return "";
}

ComponentUse component_use(Reduce r) {
  switch (r) {
    case Reduce::centre_of_mass:
    case Reduce::mean_velocity: return ComponentUse::required;
    case Reduce::rms_velocity:
    case Reduce::granular_temperature: return ComponentUse::optional;
    default: return ComponentUse::none;
  }
}

double reduce_particles(const ParticleSet& p, const ReductionSpec& spec, std::vector<std::size_t>& scratch) {
  select_particles(p, spec.filter, scratch);
  switch (spec.reduce) {
    case Reduce::count: return double(scratch.size());
    case Reduce::centre_of_mass: return centre_of_mass(p, scratch)[spec.axis];
    case Reduce::mean_velocity: return mean_velocity(p, scratch)[spec.axis];
    case Reduce::rms_velocity: return rms_velocity(p, scratch, spec.axis);
    case Reduce::granular_temperature: return granular_temperature(p, scratch, spec.axis);
    case Reduce::kinetic_energy: return kinetic_energy(p, scratch);
    case Reduce::height_percentile: return height_percentile(p, scratch, spec.percent);
  }
  return kNaN;
}

}  // namespace vb::probe
