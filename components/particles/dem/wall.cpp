#include "components/particles/dem/wall.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "framework/core/errors.hpp"

namespace vb::dem {

Wall::Wall(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, std::uint16_t material,
           std::string name)
    : point0_(point), normal_(normal), material_(material), name_(std::move(name)) {
  if (!(normal.norm() > 0.0)) throw ConfigError("DEM wall '" + name_ + "': the normal is zero");
  normal_.normalize();
}

Wall& Wall::moving(MotionLawPtr law, const Eigen::Vector3d& axis) {
  if (!(axis.norm() > 0.0)) throw ConfigError("DEM wall '" + name_ + "': the motion axis is zero");
  law_ = std::move(law);
  axis_ = axis.normalized();
  return *this;
}

Wall& Wall::bounded(const Eigen::Vector3d& u_axis, double u_min, double u_max, double v_min, double v_max) {
  if (std::abs(u_axis.normalized().dot(normal_)) > 1e-12)
    throw ConfigError("DEM wall '" + name_ + "': the bounds' axis does not lie in the plane");
  bounded_ = true;
  u_axis_ = u_axis.normalized();
  v_axis_ = normal_.cross(u_axis_);
  u_min_ = u_min, u_max_ = u_max, v_min_ = v_min, v_max_ = v_max;
  return *this;
}

WallState Wall::state(double t, double t_velocity) const {
  if (!law_) return {point0_, normal_, Eigen::Vector3d::Zero(), 0.0};
  const Kinematics k = law_->at(t);
  const double v = t_velocity == t ? k.velocity : law_->at(t_velocity).velocity;
  return {point0_ + k.displacement * axis_, normal_, v * axis_, k.displacement};
}

double Wall::approach_bound(const WallState& from, const WallState& to, const Eigen::Vector3d& shift) const {
  const Eigen::Vector3d d = to.point - from.point - shift;
  return bounded_ ? d.norm() : std::abs(d.dot(normal_));
}

}  // namespace vb::dem
