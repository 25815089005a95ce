// motion/shaker: the scene's one vibration law, delta(t) = A sin(2 pi f t + phi). Walls, plate,
// distributor, inlet and the moving frame's gravity all read it by this component's name, so
// they cannot disagree (docs/CASE.md, trap "sign of the gravity term").
#include "framework/core/component.hpp"

namespace vb {
namespace {

class Shaker final : public Component {
 public:
  Shaker(const std::string& name, const ConfigView& cfg)
      : law_(output<MotionLawPtr>(name)), amplitude_(cfg.number("amplitude")), frequency_(cfg.number("frequency")),
        phase_(cfg.number("phase")) {}
  Role role() const override { return Role::source; }
  void setup(SetupContext&) override { *law_ = std::make_shared<SinusoidalLaw>(amplitude_, frequency_, phase_); }

 private:
  Output<MotionLawPtr> law_;
  double amplitude_, frequency_, phase_;
};

class Stationary final : public Component {
 public:
  Stationary(const std::string& name, const ConfigView&) : law_(output<MotionLawPtr>(name)) {}
  Role role() const override { return Role::source; }
  void setup(SetupContext&) override { *law_ = std::make_shared<StationaryLaw>(); }

 private:
  Output<MotionLawPtr> law_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(Shaker, "motion/shaker", "sinusoidal vibration law delta(t) = A sin(2 pi f t + phase)");
VIBROBED_REGISTER_COMPONENT(Stationary, "motion/stationary", "a motion law that never moves");
}  // namespace vb
