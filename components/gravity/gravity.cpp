// gravity/constant and gravity/moving_frame. Both the gas and the particles read the same
// named gravity law, so an oscillating gravity reaches both.
#include "framework/core/component.hpp"

namespace vb {
namespace {

Eigen::Vector3d vec3(const ConfigView& cfg, const std::string& key) {
  const auto v = cfg.numbers(key);
  return {v[0], v[1], v[2]};
}

class ConstantGravity final : public Component {
 public:
  ConstantGravity(const std::string&, const ConfigView& cfg)
      : output_(output<VectorLawPtr>(cfg.string("writes"))), g_(vec3(cfg, "acceleration")) {}
  Role role() const override { return Role::source; }
  void setup(SetupContext&) override { *output_ = std::make_shared<ConstantVector>(g_); }

 private:
  Output<VectorLawPtr> output_;
  Eigen::Vector3d g_;
};

// Gravity in the frame of the vibrating container: g(t) = g0 - delta''(t) e_z. With the shaker
// at delta = A sin(wt + phi) this is g0 + A w^2 sin(wt + phi) e_z.
class MovingFrameGravityComponent final : public Component {
 public:
  MovingFrameGravityComponent(const std::string&, const ConfigView& cfg)
      : output_(output<VectorLawPtr>(cfg.string("writes"))), shaker_(input<MotionLawPtr>(cfg.string("shaker"))),
        g_(vec3(cfg, "acceleration")) {}
  Role role() const override { return Role::source; }
  void setup(SetupContext&) override { *output_ = std::make_shared<MovingFrameGravity>(g_, *shaker_, Eigen::Vector3d::UnitZ()); }

 private:
  Output<VectorLawPtr> output_;
  Input<MotionLawPtr> shaker_;
  Eigen::Vector3d g_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(ConstantGravity, "gravity/constant", "uniform constant gravity (lab frame)");
VIBROBED_REGISTER_COMPONENT(MovingFrameGravityComponent, "gravity/moving_frame",
                            "gravity in the vibrating frame, g0 - shaker acceleration (Method 1)");
}  // namespace vb
