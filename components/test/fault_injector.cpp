// test/fault_injector: a test-only stand-in for the gas coupling that writes a force on every
// particle, zero until `at`, then NaN (or Inf) on one chosen particle: the NaN/Inf hard case of
// issue 6 (tests/hard/README.md, case 7). It shows that a non-finite value another component
// produces is caught within one step, names the component, the particle and the time, and that
// the run leaves the last good state in checkpoints/before_failure_<tick>.h5.
#include <cmath>
#include <limits>

#include "framework/core/component.hpp"

namespace vb::testing {
namespace {

// The force the chosen particle gets from `at` on.
const Choices<double> kFaultValues{"test/fault_injector", "value",
                                   {{"nan", std::numeric_limits<double>::quiet_NaN()},
                                    {"inf", std::numeric_limits<double>::infinity()}}};

class FaultInjector final : public Component {
 public:
  FaultInjector(const std::string&, const ConfigView& cfg)
      : dt_(cfg.number("dt")), at_(cfg.number("at")), particle_(std::size_t(cfg.integer("particle"))),
        particles_(input<ParticleSet>(cfg.string("particles"), Read::lagged)), forces_(output<ParticleForces>(cfg.string("writes"))),
        value_(cfg.choice("value", kFaultValues)) {}
  double period() const override { return dt_; }
  // Like the coupling: forces for this step from the particles of the previous one.
  void setup(SetupContext&) override {
    forces_->force.assign(particles_->n_owned, Eigen::Vector3d::Zero());
  }
  void advance(const StepInfo& step) override {
    forces_->force.assign(particles_->n_owned, Eigen::Vector3d::Zero());
    if (step.t_end >= at_ && particle_ < forces_->force.size()) forces_->force[particle_].z() = value_;
    ++forces_->version;
  }

 private:
  double dt_, at_;
  std::size_t particle_;
  Input<ParticleSet> particles_;
  Output<ParticleForces> forces_;
  double value_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(FaultInjector, "test/fault_injector",
                            "test-only: a particle force that turns NaN or Inf on one particle at a chosen time");
}  // namespace vb::testing
