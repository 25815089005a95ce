// inlet/velocity: the gas inlet's superficial velocity, U(t) = U + c * delta'(t) along z
// (paper Table 3). c = 0 is a constant inlet (Methods 2-4, 1o); c = -1 is Method 1's
// U - 2 pi f A cos(2 pi f t) with the shaker at delta = A sin(2 pi f t); c = +1 is Method 4o. One
// general form, with the shaker named, so the inlet can never disagree with the rest of the scene.
#include "framework/core/component.hpp"

namespace vb {
namespace {

class InletVelocityLaw final : public VectorLaw {
 public:
  InletVelocityLaw(double u, double c, MotionLawPtr shaker) : u_(u), c_(c), shaker_(std::move(shaker)) {}
  Eigen::Vector3d at(double t) const override {
    const double v = shaker_ ? shaker_->at(t).velocity : 0.0;
    return {0.0, 0.0, u_ + c_ * v};
  }

 private:
  double u_, c_;
  MotionLawPtr shaker_;
};

class Inlet final : public Component {
 public:
  Inlet(const std::string& name, const ConfigView& cfg)
      : output_(output<VectorLawPtr>(cfg.has("writes") ? cfg.string("writes") : name)), u_(cfg.number("superficial_velocity")),
        c_(cfg.number("shaker_velocity_factor")) {
    if (cfg.has("shaker")) shaker_ = input<MotionLawPtr>(cfg.string("shaker"));
    if (c_ != 0.0 && !shaker_.declared())
      cfg.fail("shaker_velocity_factor", "is not zero, so the inlet needs 'shaker' to name the motion law");
  }
  Role role() const override { return Role::source; }
  void setup(SetupContext&) override {
    *output_ = std::make_shared<InletVelocityLaw>(u_, c_, shaker_.declared() ? *shaker_ : nullptr);
  }

 private:
  Output<VectorLawPtr> output_;
  double u_, c_;
  Input<MotionLawPtr> shaker_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(Inlet, "inlet/velocity", "gas inlet superficial velocity U + c x shaker velocity");
}  // namespace vb
