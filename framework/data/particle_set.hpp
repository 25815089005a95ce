#pragma once
// Particle arrays shared between components (DEM, coupling, probes), structure of arrays.
// Index layout leaves room for MPI domain decomposition: [0, n_owned) are particles this rank
// integrates, [n_owned, n_owned + n_ghost) are read-only copies of neighbours' particles.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vb {

enum class ParticleKind : std::uint8_t {
  free = 0,        // integrated by the DEM
  prescribed = 1,  // position and velocity set from a motion law at every DEM step
};

struct ParticleSet {
  std::size_t n_owned = 0;
  std::size_t n_ghost = 0;
  std::vector<Eigen::Vector3d> position;          // m
  std::vector<Eigen::Vector3d> velocity;          // m/s
  std::vector<Eigen::Vector3d> angular_velocity;  // rad/s
  std::vector<Eigen::Vector3d> force;             // N, total on the particle
  std::vector<Eigen::Vector3d> torque;            // N m
  std::vector<double> radius;                     // m
  std::vector<double> mass;                       // kg
  std::vector<std::uint8_t> kind;                 // ParticleKind
  std::vector<std::uint16_t> material;            // index into the material table
  std::vector<std::uint64_t> id;                  // global id, stable across sorting and ranks
  // Over MPI ranks (issue 13; false and empty on one rank): the set is split among the ranks, and
  // `share` lists the entries that are this rank's part of the per-particle work (its free
  // particles in the DEM's order, then the prescribed ones in its subdomain). Where every reader
  // takes only its share (SetupContext::every_reader_takes_rank_share), only these entries are
  // kept up to date between the moments a reader of the whole set needs it.
  bool split_over_ranks = false;
  std::vector<std::uint32_t> share;

  std::size_t size() const { return n_owned + n_ghost; }
};

// A force on each particle from another phase (the gas), in ParticleSet order; the DEM adds it
// to the contact forces and gravity of its next step.
struct ParticleForces {
  std::vector<Eigen::Vector3d> force;  // N
  // Bumped by the writer each time it writes new forces (0: never bumped, read as always new),
  // so that a reader stepping more often than the writer (the DEM's sub-steps within one
  // coupling step) takes them once instead of copying the same array at every sub-step.
  std::uint64_t version = 0;
};

// A count per particle, in ParticleSet order: particles/dem's `<writes>.contacts`, the particles
// and walls each one touches (published only where something reads it, as counting costs a pass
// over the neighbour lists).
struct ParticleCounts {
  std::vector<std::uint16_t> count;
};

}  // namespace vb
