#pragma once
// Plane walls seen by the particles: the floor, the side walls, the top and the plate (which is
// just a wall the gas ignores). A wall may translate along any axis under a motion law:
// along its normal (floor or plate moving up and down) or along an in-plane direction (a side
// wall sliding vertically, Method 4, where the plane stays put and only its surface moves).
// The motion is evaluated at the exact time of each DEM step (docs/CASE.md, "coarse vibration
// phase"), and every contact uses the wall's own surface velocity (docs/CASE.md, "plate velocity").
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "framework/motion/motion_law.hpp"

namespace vb::dem {

// The wall's placement at one instant.
struct WallState {
  Eigen::Vector3d point;     // a point of the plane, moved by the law
  Eigen::Vector3d normal;    // unit, towards the particles
  Eigen::Vector3d velocity;  // of the wall's surface
  double displacement = 0.0;  // the law's displacement along the motion axis
};

class Wall {
 public:
  // An infinite plane through `point`; `normal` (normalised here) points to the particle side.
  Wall(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, std::uint16_t material = 0,
       std::string name = {});

  // Translates the wall by law(t).displacement along `axis` (normalised here).
  Wall& moving(MotionLawPtr law, const Eigen::Vector3d& axis);
  // Limits the wall to the rectangle point + u*u_axis + v*(normal x u_axis), u in [u_min, u_max],
  // v in [v_min, v_max] (moving with the wall). `u_axis` must lie in the plane.
  Wall& bounded(const Eigen::Vector3d& u_axis, double u_min, double u_max, double v_min, double v_max);

  WallState state(double t) const { return state(t, t); }
  // Position at t and surface velocity at t_velocity (the contacts' time levels, integrator.hpp).
  WallState state(double t, double t_velocity) const;
  // Signed distance of x from the plane at state s (> 0 on the particle side).
  double distance(const Eigen::Vector3d& x, const WallState& s) const { return (x - s.point).dot(s.normal); }
  // Whether x projects inside the bounds, widened by `margin` (always true when unbounded).
  bool covers(const Eigen::Vector3d& x, const WallState& s, double margin = 0.0) const {
    if (!bounded_) return true;
    const Eigen::Vector3d d = x - s.point;
    const double u = d.dot(u_axis_), v = d.dot(v_axis_);
    return u >= u_min_ - margin && u <= u_max_ + margin && v >= v_min_ - margin && v <= v_max_ + margin;
  }
  // How far the plane can have come towards a point that moved by `shift` between two states:
  // the normal part of the relative translation for an infinite wall, all of it for a bounded one.
  double approach_bound(const WallState& from, const WallState& to,
                        const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) const;
  // A lower bound of the gap between the sphere (x, r) and the wall: |distance| - r, or for a
  // bounded wall the larger of that and the sphere's distance outside the rectangle minus r.
  // (Inline: the rebuild calls it for every particle and wall it leaves out.)
  double gap(const Eigen::Vector3d& x, double r, const WallState& s) const {
    const Eigen::Vector3d d = x - s.point;
    double g = std::abs(d.dot(normal_));
    if (bounded_) {
      const double u = d.dot(u_axis_), v = d.dot(v_axis_);
      const double du = std::max({u_min_ - u, u - u_max_, 0.0}), dv = std::max({v_min_ - v, v - v_max_, 0.0});
      g = std::max(g, std::sqrt(du * du + dv * dv));
    }
    return g - r;
  }

  // Whether the sphere (x, r) is in contact with the wall at state s: it overlaps the plane and,
  // for a bounded wall, lies over the rectangle. The force loop's test (contact_forces.cpp), for
  // diagnostics that need the active contacts.
  bool touches(const Eigen::Vector3d& x, double r, const WallState& s) const {
    const double d = distance(x, s);
    return d < r && d > -r && covers(x, s);
  }
  // The part of the surface velocity in the wall's plane: what a sliding wall (Method 4's side
  // walls) drags its contacts along with; a wall moving along its normal has none.
  static Eigen::Vector3d tangential_velocity(const WallState& s) {
    return s.velocity - s.velocity.dot(s.normal) * s.normal;
  }

  bool is_bounded() const { return bounded_; }
  bool is_moving() const { return law_ != nullptr; }
  std::uint16_t material() const { return material_; }
  const std::string& name() const { return name_; }
  const Eigen::Vector3d& normal() const { return normal_; }

 private:
  Eigen::Vector3d point0_, normal_, axis_ = Eigen::Vector3d::Zero();
  MotionLawPtr law_;
  bool bounded_ = false;
  Eigen::Vector3d u_axis_ = Eigen::Vector3d::Zero(), v_axis_ = Eigen::Vector3d::Zero();
  double u_min_ = 0, u_max_ = 0, v_min_ = 0, v_max_ = 0;
  std::uint16_t material_ = 0;
  std::string name_;
};

}  // namespace vb::dem
