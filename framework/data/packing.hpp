#pragma once
// Positions, diameters and kinds of a set of spheres: what a particle file holds.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vb {

struct Packing {
  std::vector<Eigen::Vector3d> position;  // m
  std::vector<double> diameter;           // m
  std::vector<std::uint8_t> kind;         // ParticleKind
  std::size_t size() const { return diameter.size(); }
};

}  // namespace vb
