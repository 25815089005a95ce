#pragma once
// Shared set-up of the hard cases (tests/hard/README.md): the paper's glass beads (docs/CASE.md:
// d = 0.5 mm, rho = 2500 kg/m^3, E = 1 MPa, nu = 0.22, e_n = e_t = 0.9, mu = 0.35), small beds in
// thin boxes, and the bed's energies.
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "components/particles/dem/dem_solver.hpp"
#include "components/particles/dem/scene.hpp"

namespace vb::hard {

constexpr double kG = 9.81;
constexpr double kRho = 2500.0;

inline dem::MaterialTable paper_glass() {
  dem::MaterialTable t;
  t.add(dem::Material{});  // the defaults are the paper's glass (material.hpp, docs/CASE.md)
  return t;
}

// nx x ny x nz spheres of diameter d on a square lattice of spacing `spacing` x d, the lowest
// layer just above z = z0, each centre shifted by up to `jitter` x d in x and y (fixed seed:
// deterministic) so the lattice does not stand as an unstable column stack.
inline ParticleSet lattice_bed(int nx, int ny, int nz, double d, double spacing, double z0, double jitter = 0.02,
                               std::uint32_t seed = 7) {
  ParticleSet ps;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * d, jitter * d);
  const double h = spacing * d;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double jx = u(rng), jy = u(rng);
        dem::add_sphere(ps, {0.5 * h + i * h + jx, 0.5 * h + j * h + jy, z0 + 0.5 * d + k * h}, 0.5 * d, kRho);
      }
  return ps;
}

// A box [0, wx] x [0, wy] x [floor, top] whose floor and side walls all follow `law` along z (the
// lab frame of a shaken bed, Method 4 walls); returns the floor's index.
inline std::size_t add_shaken_box(dem::DemSolver& dem, double wx, double wy, MotionLawPtr law) {
  const std::size_t floor = dem.add_wall(dem::Wall({0, 0, 0}, {0, 0, 1}, 0, "floor").moving(law, {0, 0, 1}));
  dem::add_side_walls(dem, {0, 0, 0}, {wx, wy, 0}, law);
  return floor;
}

inline double total_mass(const ParticleSet& ps) {
  double m = 0.0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) m += ps.mass[i];
  return m;
}

// Kinetic energy of translation relative to a frame moving at `frame_velocity` along z.
inline double kinetic_energy(const ParticleSet& ps, double frame_velocity = 0.0) {
  double e = 0.0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) {
    Eigen::Vector3d v = ps.velocity[i];
    v.z() -= frame_velocity;
    e += 0.5 * ps.mass[i] * v.squaredNorm();
  }
  return e;
}

inline double max_speed(const ParticleSet& ps) {
  double s = 0.0;
  for (std::size_t i = 0; i < ps.n_owned; ++i) s = std::max(s, ps.velocity[i].norm());
  return s;
}

// Lowest particle surface (min z - r).
inline double bed_bottom(const ParticleSet& ps) {
  double z = 1e300;
  for (std::size_t i = 0; i < ps.n_owned; ++i) z = std::min(z, ps.position[i].z() - ps.radius[i]);
  return z;
}

}  // namespace vb::hard
