#pragma once
// The base of particles/group and distributor/packed (components/distributor/packed.cpp):
// spheres handed to the DEM, from a packing file or generated in a region. Both read the same
// keys (schemas/components/particles.group.json; the distributor's schema extends it).
#include <string>
#include <vector>

#include "components/particles/packing/generate.hpp"
#include "framework/core/component.hpp"

namespace vb {

class ParticleGroupComponent : public Component {
 public:
  // `prescribed`: the particles are never integrated by the DEM, whether or not a motion law is
  // given (the distributor); otherwise they are prescribed only when they follow a motion law.
  ParticleGroupComponent(const std::string& name, const ConfigView& cfg, bool prescribed);
  Role role() const override { return Role::source; }
  void setup(SetupContext& ctx) override;

 private:
  Output<ParticleGroup> output_;
  std::string material_;
  Input<MotionLawPtr> motion_;
  std::string file_, file_key_;
  bool prescribed_;
  GenerateRequest request_;
  double z_lo_ = -1e300, z_hi_ = 1e300;
};

}  // namespace vb
