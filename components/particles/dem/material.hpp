#pragma once
// Materials and the per-pair contact coefficients derived from them at set-up.
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "components/particles/dem/kernels/hertz_mindlin.hpp"
#include "components/particles/dem/kernels/viscous_damping.hpp"

namespace vb::dem {

struct Material {
  double density = 2500.0;               // kg/m^3 (unused for walls)
  double young = 1e6;                    // Pa
  double poisson = 0.22;
  double restitution_normal = 0.9;
  double restitution_tangential = 0.9;
  double friction = 0.35;                // Coulomb mu
  double rolling_friction = 0.0;         // mu_r; 0 = off
};

// Pair values that do not follow from the two materials' moduli. Unless set explicitly, a mixed
// pair takes the arithmetic mean of the two materials' values.
struct PairProperties {
  double restitution_normal;
  double restitution_tangential;
  double friction;
  double rolling_friction;
};

class MaterialTable {
 public:
  // Returns the new material's index.
  std::uint16_t add(const Material& m);
  void set_pair(std::uint16_t a, std::uint16_t b, const PairProperties& p);
  // Calibrate the normal damping by the Hertz impact ODE (default) or use the Tsuji formula.
  void set_calibrate_damping(bool on) { calibrate_ = on; }
  void set_tangential_damping(TangentialDamping form) { tangential_damping_ = form; }

  // Derives every pair's coefficients; call after the last add/set_pair.
  void finalise();

  std::size_t size() const { return materials_.size(); }
  const Material& operator[](std::size_t i) const { return materials_[i]; }
  const PairCoefficients& pair(std::size_t a, std::size_t b) const {
    return coeffs_[a * materials_.size() + b];
  }
  const PairCoefficients* pair_table() const { return coeffs_.data(); }
  double effective_young(std::size_t a, std::size_t b) const { return young_[a * materials_.size() + b]; }
  double effective_shear(std::size_t a, std::size_t b) const { return shear_[a * materials_.size() + b]; }
  // The normal damping ratio actually used (calibrated or formula).
  double normal_damping_ratio(std::size_t a, std::size_t b) const { return beta_n_[a * materials_.size() + b]; }
  bool any_rolling_friction() const;

 private:
  PairProperties properties(std::uint16_t a, std::uint16_t b) const;
  std::vector<Material> materials_;
  std::map<std::pair<std::uint16_t, std::uint16_t>, PairProperties> overrides_;
  std::vector<PairCoefficients> coeffs_;
  std::vector<double> young_, shear_, beta_n_;
  bool calibrate_ = true;
  TangentialDamping tangential_damping_ = TangentialDamping::effective_mass;
};

}  // namespace vb::dem
