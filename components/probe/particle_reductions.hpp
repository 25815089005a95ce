#pragma once
// Which particles a probe looks at (region, kind, stride) and the bed measures it can reduce them
// to: count, centre of mass, mean and rms velocity, granular temperature, kinetic energy and
// percentiles of the particle heights. Small pure functions over a vb::ParticleSet and a list of
// selected indices, so probe/scalar_series and probe/particle_snapshot select alike and the unit
// tests check each measure against hand-computed values (tests/unit/test_particle_reductions.cpp).
//
// Every average is weighted by mass: the mean velocity is then the velocity of the centre of mass
// (total momentum / total mass), and the granular temperature T = sum m |v - u|^2 / (3 sum m)
// satisfies (3/2) M T = the kinetic energy of the motion about the mean, the part a vibrated bed's
// fluctuations carry. For the paper's near-monodisperse beads this differs little from a number
// average; for a polydisperse bed it is the physically consistent one.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/data/particle_set.hpp"

namespace vb::probe {

enum class KindFilter { all, free, prescribed };

struct ParticleFilter {
  KindFilter kind = KindFilter::all;
  // A closed axis-aligned box on the particle centres, lo <= x <= hi in every component.
  bool has_region = false;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  // Keep only particles whose global id is a multiple of `stride`: a fixed subset, the same
  // particles in every snapshot whatever the DEM's order, so a thinned-out movie tracks them.
  std::uint64_t stride = 1;

  bool keeps(const ParticleSet& p, std::size_t i) const;
};

// The owned particles [0, n_owned) the filter keeps, in ParticleSet order (ghosts are copies of
// other ranks' particles and would be counted twice). `out` is cleared first.
void select_particles(const ParticleSet& p, const ParticleFilter& f, std::vector<std::size_t>& out);

// The reductions over the selected particles `sel`. With no particle selected, a count is 0, an
// energy is 0 and every average or percentile is NaN (there is nothing to average).
double total_mass(const ParticleSet& p, const std::vector<std::size_t>& sel);
Eigen::Vector3d centre_of_mass(const ParticleSet& p, const std::vector<std::size_t>& sel);
Eigen::Vector3d mean_velocity(const ParticleSet& p, const std::vector<std::size_t>& sel);
// sqrt(sum m v_a^2 / sum m) for axis a in {0, 1, 2}; axis -1: sqrt(sum m |v|^2 / sum m). The
// mean motion is included (a bed thrown up by the plate has a large rms velocity and little
// granular temperature).
double rms_velocity(const ParticleSet& p, const std::vector<std::size_t>& sel, int axis);
// sum m (v_a - u_a)^2 / sum m for an axis, or the mean over the three axes for axis -1, with u the
// mass-weighted mean velocity. Two passes (mean first), so a large mean velocity does not swamp
// the fluctuations in round-off.
double granular_temperature(const ParticleSet& p, const std::vector<std::size_t>& sel, int axis);
// Translational: sum m |v|^2 / 2.
double kinetic_energy(const ParticleSet& p, const std::vector<std::size_t>& sel);
// The `percent` percentile (0-100) of the centre heights z, interpolated linearly between the
// order statistics at rank (n - 1) percent / 100 (numpy.percentile's default), so 0 and 100
// are the lowest and the highest centre and 50 the median.
double height_percentile(const ParticleSet& p, const std::vector<std::size_t>& sel, double percent);

// One scalar of probe/scalar_series computed from particles.
enum class Reduce { count, centre_of_mass, mean_velocity, rms_velocity, granular_temperature, kinetic_energy, height_percentile };

struct ReductionSpec {
  Reduce reduce = Reduce::count;
  int axis = -1;  // 0, 1, 2 for x, y, z; -1 where the reduction takes no component or none was given
  double percent = 50.0;  // height_percentile only
  ParticleFilter filter;
};

// The SI units of a reduction's value ("1", "m", "m/s", "m^2/s^2", "J").
const char* units_of(Reduce r);
// Whether a reduction needs a component (centre_of_mass, mean_velocity), may take one
// (rms_velocity, granular_temperature: without one they use all three) or takes none.
enum class ComponentUse { required, optional, none };
ComponentUse component_use(Reduce r);

// The value of `spec` for the particles `p`; `scratch` holds the selection between calls.
double reduce_particles(const ParticleSet& p, const ReductionSpec& spec, std::vector<std::size_t>& scratch);

}  // namespace vb::probe
