#pragma once
// A vector quantity prescribed as a function of time, such as gravity in the moving frame,
// g(t) = g0 - delta''(t) e_z. Readers evaluate it at the exact time of their own step.
#include <Eigen/Core>
#include <memory>

#include "framework/motion/motion_law.hpp"

namespace vb {

class VectorLaw {
 public:
  virtual ~VectorLaw() = default;
  virtual Eigen::Vector3d at(double t) const = 0;
};

class ConstantVector final : public VectorLaw {
 public:
  explicit ConstantVector(Eigen::Vector3d v) : v_(std::move(v)) {}
  Eigen::Vector3d at(double) const override { return v_; }

 private:
  Eigen::Vector3d v_;
};

// Gravity seen in a frame that moves with displacement delta(t) along `axis`:
// g_frame(t) = g0 - delta''(t) axis (d'Alembert).
class MovingFrameGravity final : public VectorLaw {
 public:
  MovingFrameGravity(Eigen::Vector3d g0, MotionLawPtr frame, Eigen::Vector3d axis)
      : g0_(std::move(g0)), frame_(std::move(frame)), axis_(std::move(axis)) {}
  Eigen::Vector3d at(double t) const override { return g0_ - frame_->at(t).acceleration * axis_; }

 private:
  Eigen::Vector3d g0_;
  MotionLawPtr frame_;
  Eigen::Vector3d axis_;
};

using VectorLawPtr = std::shared_ptr<const VectorLaw>;

}  // namespace vb
