#pragma once
// Scene parts that source components (walls, plate, packings, distributor) hand to the DEM.
// Each part carries its own motion law, taken from the scene's shaker by name, so a method file
// switches what moves by naming the shaker or not.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/motion/motion_law.hpp"

namespace vb {

struct WallSpec {
  std::string name;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // m, a point of the plane at zero displacement
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // towards the particles
  MotionLawPtr motion;                                // null: fixed
  Eigen::Vector3d motion_axis = Eigen::Vector3d::UnitZ();  // normal (floor, plate) or in-plane (sliding side wall)
  bool bounded = false;                               // a finite rectangle instead of a plane
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();
  double u_min = 0, u_max = 0, v_min = 0, v_max = 0;
  std::string material;
  bool blocks_gas = true;  // false for the DEM-only plate
};

struct WallSet {
  std::vector<WallSpec> walls;
};

// Spheres of one origin: the bed from a packing file, or the distributor.
struct ParticleGroup {
  std::string name;
  std::vector<Eigen::Vector3d> position;  // m
  std::vector<double> diameter;           // m
  std::string material;
  bool prescribed = false;  // follows `motion` exactly, never integrated
  MotionLawPtr motion;      // for prescribed groups (a fixed distributor has a stationary law)
  Eigen::Vector3d motion_axis = Eigen::Vector3d::UnitZ();
  std::size_t size() const { return diameter.size(); }
};

}  // namespace vb
