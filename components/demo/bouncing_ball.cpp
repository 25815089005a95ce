// demo/bouncing_ball: a point mass bouncing on a plate that follows a motion law, with a
// coefficient of restitution at each impact. The classic model of a vibrated granular layer
// (Holmes 1982, J. Sound Vib. 84:173; Luck & Mehta 1993, Phys. Rev. E 48:3988). It is the
// framework's demo until the full DEM lands: a shaker, gravity, a solver and a probe.
#include <cmath>

#include "framework/core/component.hpp"

namespace vb {
namespace {

class BouncingBall final : public Component {
 public:
  BouncingBall(const std::string& name, const ConfigView& cfg)
      : dt_(cfg.number("dt")), plate_law_(input<MotionLawPtr>(cfg.string("plate_motion"))),
        gravity_law_(input<VectorLawPtr>(cfg.string("gravity"))), restitution_(cfg.number("restitution")),
        height_(cfg.number("initial_height")), prefix_(name), out_height_(output<double>(name + ".height")),
        out_velocity_(output<double>(name + ".velocity")), out_impacts_(output<double>(name + ".impacts")) {}

  double period() const override { return dt_; }
  void setup(SetupContext&) override {
    const double plate0 = (*plate_law_)->at(0.0).displacement;
    if (height_ < plate0)
      throw ConfigError("demo/bouncing_ball '" + prefix_ + "': initial_height " + std::to_string(height_) +
                        " m is below the plate at t = 0 (" + std::to_string(plate0) + " m)");
    publish();
  }
  void advance(const StepInfo& s) override {
    // Ballistic flight over the step with gravity at the step's midpoint (second order).
    const double g = (*gravity_law_)->at(0.5 * (s.t_begin + s.t_end)).z();
    height_ += velocity_ * s.dt + 0.5 * g * s.dt * s.dt;
    velocity_ += g * s.dt;
    const Kinematics plate = (*plate_law_)->at(s.t_end);
    if (height_ <= plate.displacement && velocity_ < plate.velocity) {
      // Impact: the relative normal velocity reverses, scaled by e (Newton's impact law).
      height_ = plate.displacement;
      velocity_ = plate.velocity - restitution_ * (velocity_ - plate.velocity);
      ++impacts_;
    } else if (height_ < plate.displacement) {
      height_ = plate.displacement;  // resting on a plate that moves up faster than the ball
    }
    publish();
  }
  void save_state(StateArchive& a) const override {
    a.put("state", std::vector<double>{height_, velocity_});
    a.put_int("impacts", impacts_);
  }
  void load_state(const StateArchive& a) override {
    height_ = a.reals("state")[0];
    velocity_ = a.reals("state")[1];
    impacts_ = a.integer("impacts");
    publish();
  }

 private:
  void publish() {
    *out_height_ = height_;
    *out_velocity_ = velocity_;
    *out_impacts_ = double(impacts_);
  }
  double dt_;
  Input<MotionLawPtr> plate_law_;
  Input<VectorLawPtr> gravity_law_;
  double restitution_, height_, velocity_ = 0.0;
  std::int64_t impacts_ = 0;
  std::string prefix_;
  Output<double> out_height_, out_velocity_, out_impacts_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(BouncingBall, "demo/bouncing_ball",
                            "point mass bouncing on a vibrating plate with restitution (framework demo)");
}  // namespace vb
