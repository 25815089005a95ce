#pragma once
// The DEM's own particle layout. vb::ParticleSet is one array per quantity; the contact loop
// instead gathers everything it needs about a neighbour j, so each particle's position and radius
// sit in one 32-byte record and its velocity, spin, mass and material in one 64-byte record (two
// cache lines per neighbour instead of ~ten). Order: the `n_free` integrated particles first, the
// prescribed ones after, each block sorted spatially (spatial_sort.hpp). `source` maps back to the
// ParticleSet index, so the framework's order never changes.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vb::dem {

struct alignas(32) PosRad {
  double x, y, z, r;
};

// Velocity, angular velocity and what else a neighbour's contact needs. For free particles the
// integrated velocities (whole steps between steps, the half step inside one, see integrator.hpp);
// for prescribed ones the law's velocity at the contacts' time level.
struct alignas(64) VelSpin {
  double vx, vy, vz, wx, wy, wz;
  double inv_mass;  // 0 for prescribed particles: driven, they act as infinitely heavy
  std::int32_t material;
  std::int32_t unused;
};


struct ForceTorque {
  double fx, fy, fz, tx, ty, tz;
};

struct ParticleStore {
  std::size_t n_free = 0;  // [0, n_free) integrated, [n_free, size()) prescribed
  std::vector<PosRad> pos;
  std::vector<VelSpin> vel;
  std::vector<ForceTorque> ft;           // total force and torque (free particles only)
  std::vector<double> mass, inv_inertia;
  std::vector<Eigen::Vector3d> external;  // external force (gas drag), free particles
  bool has_external = false;             // any non-zero: only then does the step read them
  std::vector<Eigen::Vector3d> reference; // prescribed: position at zero displacement
  std::vector<std::uint64_t> id;
  std::vector<std::uint32_t> source;     // index in the ParticleSet
  // The grid cell each particle was in at the last spatial sort: with the id, its place in the
  // order, (sort_cell, id) ascending in each block between sorts, on one rank as on many.
  std::vector<std::uint32_t> sort_cell;
  // Over ranks only (issue 13; empty on one rank): 1 for a free particle that is a ghost copy of
  // another rank's, never integrated here, its state received every step.
  std::vector<std::uint8_t> ghost;

  std::size_t size() const { return pos.size(); }
  void resize(std::size_t n);
  // Reorders every per-particle array: new index k takes old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace vb::dem
