#pragma once
// Prescribed motion laws. Every moving part of a scene (floor, plate, side walls, distributor
// particles, the moving frame's gravity) is derived from one law, so they cannot disagree
// (docs/CASE.md, trap "sign of the gravity term"). A law is evaluated at the exact time of the
// step that asks, never at the enclosing gas step (docs/CASE.md, trap "coarse vibration phase").
#include <cmath>
#include <memory>
#include <numbers>

namespace vb {

// Displacement along the law's axis and its first two time derivatives.
struct Kinematics {
  double displacement = 0.0;  // m
  double velocity = 0.0;      // m/s
  double acceleration = 0.0;  // m/s^2
};

class MotionLaw {
 public:
  virtual ~MotionLaw() = default;
  virtual Kinematics at(double t) const = 0;
};

// delta(t) = A sin(2 pi f t + phi).
class SinusoidalLaw final : public MotionLaw {
 public:
  SinusoidalLaw(double amplitude, double frequency, double phase)
      : amplitude_(amplitude), omega_(2.0 * std::numbers::pi * frequency), phase_(phase) {}
  Kinematics at(double t) const override {
    const double arg = omega_ * t + phase_;
    const double s = std::sin(arg), c = std::cos(arg);
    return {amplitude_ * s, amplitude_ * omega_ * c, -amplitude_ * omega_ * omega_ * s};
  }
  double amplitude() const { return amplitude_; }
  double angular_frequency() const { return omega_; }
  double phase() const { return phase_; }

 private:
  double amplitude_, omega_, phase_;
};

class StationaryLaw final : public MotionLaw {
 public:
  Kinematics at(double) const override { return {}; }
};

using MotionLawPtr = std::shared_ptr<const MotionLaw>;

}  // namespace vb
