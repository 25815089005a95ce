#include "components/particles/dem/material.hpp"

#include <map>
#include <stdexcept>

#include "components/particles/dem/damping_calibration.hpp"
#include "components/particles/dem/kernels/effective_properties.hpp"
#include "components/particles/dem/kernels/viscous_damping.hpp"
#include "framework/core/errors.hpp"

namespace vb::dem {

std::uint16_t MaterialTable::add(const Material& m) {
  if (!(m.young > 0.0) || !(m.poisson > -1.0 && m.poisson < 0.5) || !(m.density > 0.0))
    throw ConfigError("DEM material: Young's modulus and density must be > 0, Poisson's ratio in (-1, 0.5)");
  if (!(m.restitution_normal > 0.0 && m.restitution_normal <= 1.0) ||
      !(m.restitution_tangential > 0.0 && m.restitution_tangential <= 1.0))
    throw ConfigError("DEM material: restitution coefficients must lie in (0, 1]");
  if (m.friction < 0.0 || m.rolling_friction < 0.0)
    throw ConfigError("DEM material: friction coefficients must be >= 0");
  materials_.push_back(m);
  return static_cast<std::uint16_t>(materials_.size() - 1);
}

void MaterialTable::set_pair(std::uint16_t a, std::uint16_t b, const PairProperties& p) {
  overrides_[{std::min(a, b), std::max(a, b)}] = p;
}

PairProperties MaterialTable::properties(std::uint16_t a, std::uint16_t b) const {
  auto it = overrides_.find({std::min(a, b), std::max(a, b)});
  if (it != overrides_.end()) return it->second;
  const Material &ma = materials_[a], &mb = materials_[b];
  return {0.5 * (ma.restitution_normal + mb.restitution_normal),
          0.5 * (ma.restitution_tangential + mb.restitution_tangential),
          0.5 * (ma.friction + mb.friction), 0.5 * (ma.rolling_friction + mb.rolling_friction)};
}

void MaterialTable::finalise() {
  const std::size_t n = materials_.size();
  coeffs_.assign(n * n, {});
  young_.assign(n * n, 0.0);
  shear_.assign(n * n, 0.0);
  beta_n_.assign(n * n, 0.0);
  std::map<double, double> calibrated;  // e -> beta, the calibration is material-independent
  for (std::uint16_t a = 0; a < n; ++a)
    for (std::uint16_t b = 0; b < n; ++b) {
      const Material &ma = materials_[a], &mb = materials_[b];
      const PairProperties p = properties(a, b);
      const double es = vb::dem::effective_young(ma.young, ma.poisson, mb.young, mb.poisson);
      const double gs = vb::dem::effective_shear(ma.young, ma.poisson, mb.young, mb.poisson);
      double beta_n = damping_ratio_from_restitution(p.restitution_normal);
      if (calibrate_) {
        auto it = calibrated.find(p.restitution_normal);
        if (it == calibrated.end())
          it = calibrated.emplace(p.restitution_normal, calibrated_damping_ratio(p.restitution_normal)).first;
        beta_n = it->second;
      }
      const double beta_t = damping_ratio_from_restitution(p.restitution_tangential);
      PairCoefficients& c = coeffs_[a * n + b];
      c.normal_stiffness = 4.0 / 3.0 * es;
      c.tangential_stiffness = 8.0 * gs;
      c.normal_damping = damping_prefactor(beta_n, 2.0 * es);
      c.tangential_damping = tangential_damping_prefactor(beta_t, 8.0 * gs, tangential_damping_);
      c.friction = p.friction;
      c.rolling_friction = p.rolling_friction;
      young_[a * n + b] = es;
      shear_[a * n + b] = gs;
      beta_n_[a * n + b] = beta_n;
    }
}

bool MaterialTable::any_rolling_friction() const {
  for (const auto& c : coeffs_)
    if (c.rolling_friction > 0.0) return true;
  return false;
}

}  // namespace vb::dem
