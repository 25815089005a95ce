#pragma once
// Gas void fraction from the particles (the eps_g of paper eqs. 1-2).
//
//   centroid:                 the whole particle volume goes to the cell holding its centre.
//   divided_particle_volume:  the volume is spread over the cells in proportion to their overlap
//                             with a cube of side filter_width centred on the particle (a square
//                             filter; MFiX's DPVM, 0.5 mm in the reference case).
//
// Both are conservative: the deposited volumes sum to the particle volumes to round-off. A part
// of the filter that leaves the domain through a wall (or the inlet/outlet) is folded back into
// the boundary cell, through a periodic side it wraps. Optional smoothing is a conservative
// explicit diffusion of the solid volume (zero flux through walls). The floor eps >= minimum
// (0.37 in the reference case, MFiX's ep_star) is applied last and is the only non-conservative
// step.
#include <Eigen/Core>
#include <functional>
#include <span>

#include "components/gas/boundary.hpp"
#include "framework/data/grid_field.hpp"

namespace vb::gas {

enum class VoidFractionMethod { centroid, divided_particle_volume };

struct VoidFractionSettings {
  VoidFractionMethod method = VoidFractionMethod::divided_particle_volume;
  double filter_width = 0.5e-3;  // m, square filter of the divided particle volume method
  int smoothing_passes = 0;
  double smoothing_weight = 0.125;  // per pass and face, <= 1/6 for stability
  double minimum = 0.37;            // floor on eps_g
  int threads = 0;                  // OpenMP threads for the deposition; 0: automatic (threads.hpp)
};

// Adds the particles' volumes (4/3 pi r^3, m^3) to the owned cells of `solid_volume`, with
// `threads` OpenMP threads (0: automatic, see coupling/threads.hpp); bitwise the same for a given
// thread count, one thread is the plain serial loop.
void deposit_solid_volume(const BoundaryLayout& layout, VoidFractionMethod method,
                          double filter_width, std::span<const Eigen::Vector3d> position,
                          std::span<const double> radius, GridField& solid_volume, int threads = 0);

// The serial deposit of the particles [begin, end) (what each thread runs).
void deposit_range(const BoundaryLayout& layout, VoidFractionMethod method, double filter_width,
                   std::span<const Eigen::Vector3d> position, std::span<const double> radius,
                   GridField& solid_volume, std::size_t begin, std::size_t end);

void smooth_solid_volume(const BoundaryLayout& layout, GridField& solid_volume, int passes,
                         double weight);

// eps = max(1 - solid/V_cell, minimum) on the owned cells.
void void_fraction_from_solid_volume(const StaggeredGrid& grid, const GridField& solid_volume,
                                     double minimum, GridField& void_fraction);

// The three steps above, then the halo of `void_fraction` (so particles can interpolate it at
// once); `solid_volume` is work space (allocated on the cell grid if needed). `combine`, if
// given, is applied to the deposited solid volume before it is smoothed: over MPI ranks, the
// sum of every rank's share of the particles (issue 13).
void compute_void_fraction(const BoundaryLayout& layout, const VoidFractionSettings& s,
                           std::span<const Eigen::Vector3d> position,
                           std::span<const double> radius, GridField& solid_volume,
                           GridField& void_fraction,
                           const std::function<void(GridField&)>& combine = nullptr);

// Sum over the owned cells.
double owned_sum(const StaggeredGrid& grid, const GridField& f);

}  // namespace vb::gas
