// distributor/packed: the virtual distributor, a particle group (particles/group's keys) whose
// particles are always prescribed: with a motion law they follow the shaker exactly (Methods
// 2-4), without one they stay put (Method 1); either way the DEM never integrates them.
#include "components/particles/particle_group.hpp"

namespace vb {
namespace {
class Distributor final : public ParticleGroupComponent {
 public:
  Distributor(const std::string& name, const ConfigView& cfg) : ParticleGroupComponent(name, cfg, true) {}
};
}  // namespace

VIBROBED_REGISTER_COMPONENT(Distributor, "distributor/packed",
                            "virtual distributor: packed particles, fixed or following the shaker exactly");
}  // namespace vb
