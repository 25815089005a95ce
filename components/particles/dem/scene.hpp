#pragma once
// Small helpers to set up DEM scenes: particle sets and boxes of walls. Used by the tests, the
// benchmark and, later, the component's config reader.
#include <Eigen/Core>
#include <cstdint>
#include <numbers>
#include <vector>

#include "components/particles/dem/dem_solver.hpp"
#include "framework/data/particle_set.hpp"

namespace vb::dem {

inline double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

// Appends one sphere (id = its index unless given) and returns its index.
inline std::size_t add_sphere(ParticleSet& ps, const Eigen::Vector3d& x, double radius, double density,
                              const Eigen::Vector3d& v = Eigen::Vector3d::Zero(),
                              const Eigen::Vector3d& w = Eigen::Vector3d::Zero(),
                              ParticleKind kind = ParticleKind::free, std::uint16_t material = 0,
                              std::int64_t id = -1) {
  const std::size_t i = ps.position.size();
  ps.position.push_back(x);
  ps.velocity.push_back(v);
  ps.angular_velocity.push_back(w);
  ps.force.push_back(Eigen::Vector3d::Zero());
  ps.torque.push_back(Eigen::Vector3d::Zero());
  ps.radius.push_back(radius);
  ps.mass.push_back(sphere_mass(radius, density));
  ps.kind.push_back(std::uint8_t(kind));
  ps.material.push_back(material);
  ps.id.push_back(id < 0 ? std::uint64_t(i) : std::uint64_t(id));
  ps.n_owned = ps.position.size();
  return i;
}

// The four side walls of the box [lo, hi] (x and y faces), optionally sliding along z with
// `law` (Method 4), and returns their indices.
inline std::vector<std::size_t> add_side_walls(DemSolver& dem, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                               MotionLawPtr law = nullptr, std::uint16_t material = 0) {
  std::vector<Wall> w = {Wall(lo, {1, 0, 0}, material, "x-"), Wall(hi, {-1, 0, 0}, material, "x+"),
                         Wall(lo, {0, 1, 0}, material, "y-"), Wall(hi, {0, -1, 0}, material, "y+")};
  std::vector<std::size_t> out;
  for (Wall& wall : w) {
    if (law) wall.moving(law, {0, 0, 1});
    out.push_back(dem.add_wall(wall));
  }
  return out;
}

}  // namespace vb::dem
