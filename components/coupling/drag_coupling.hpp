#pragma once
// Fluid force on the particles and its reaction on the gas (paper eqs. 2 and 8).
//
// On particle p (volume V_p, diameter d_p = 2 r_p):
//   F_p = -V_p grad p (at x_p) + V_p beta (u_g(x_p) - u_p),
// beta per unit particle volume from kernels/drag.hpp (Gidaspow by default) at the interpolated
// void fraction, gas density and slip. The gas receives the opposite of the beta part; the
// pressure part needs no reaction, the gas already feels -eps grad p (model A).
//
// Implicit reaction. Velocity component a at the particle is u_a(x_p) = sum_n w_n u_a[n] over the
// trilinear stencil on the face lattice of a (interpolation.hpp). The reaction is deposited on
// the same nodes with the same weights as a coefficient and a source,
//   K[n] += w_n beta V_p / V_f,   S[n] += w_n beta V_p u_p / V_f,
// and the gas momentum equation gets S - K u on the diagonal side (GasSolver). Because the
// weights are shared, sum_f V_f (K_f u_f - S_f) equals sum_p V_p beta (u_g(x_p) - u_p) exactly
// for the same gas velocity field: the exchange balances to round-off. A stencil node that is a
// ghost is mapped to the node whose image it is (u_ghost = sign u[image] + c U_wall), K with the
// sign, S with the constant folded in, so the balance survives walls; a node that is a fixed
// boundary face (wall-normal velocity, the inlet) is not a gas unknown, and its share is reported
// in `to_boundaries` instead (the wall or the inlet absorbs it).
//
// Sub-cycling (DragAccumulator). The DEM takes n sub-steps of dt_s inside one gas step of
// dt_g = sum dt_s, reading the gas of the previous gas step (a lagged read; the gas is frozen
// during the sub-steps). Each sub-step calls add_substep(), which computes its forces and adds
// its reaction with weight dt_s. average_into() hands the gas the time average
//   K = sum dt_s K_s / sum dt_s,   S = sum dt_s S_s / sum dt_s,
// so that for the frozen gas velocity u^n the gas receives dt_g sum_f V_f (S - K u^n) =
// -sum_s dt_s sum_p F_p,s(drag): the impulse of every sub-step, not just the last one. With the
// implicit reaction the gas evaluates it at u^{n+1}, which is what makes the packed bed stable at
// dt_g = 1e-4 s; make_explicit() turns the average into a pure source at u^n when exact impulse
// balance matters more than stability.
#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "components/gas/boundary.hpp"
#include "components/gas/gas_solver.hpp"
#include "components/coupling/interpolation.hpp"
#include "components/coupling/kernels/drag.hpp"
#include "framework/data/particle_set.hpp"

namespace vb::gas {

struct ParticleView {
  std::span<const Eigen::Vector3d> position;  // m
  std::span<const Eigen::Vector3d> velocity;  // m/s
  std::span<const double> radius;             // m
};

// The owned particles of a vb::ParticleSet (ghost copies belong to their owning rank).
inline ParticleView owned_particles(const ParticleSet& p) {
  return {std::span<const Eigen::Vector3d>(p.position.data(), p.n_owned),
          std::span<const Eigen::Vector3d>(p.velocity.data(), p.n_owned),
          std::span<const double>(p.radius.data(), p.n_owned)};
}

// What a particle next to a no-slip side wall sees of the tangential gas velocity (and pressure
// gradient). The no-slip ghost node makes trilinear interpolation fall linearly to the wall's
// velocity over the half cell next to it (1 mm on the paper's grid, two particle diameters);
// in a packed or fluidized bed the real wall layer is the Brinkman length sqrt(mu eps / beta),
// microns, so the flow is plug-like up to the wall. nearest_interior keeps the value of the
// outermost interior node there, as if the cell-centred value held up to the wall.
enum class NearWallInterpolation { nearest_interior, to_wall };

struct DragSettings {
  DragLaw law = DragLaw::gidaspow;
  bool pressure_gradient_force = true;
  NearWallInterpolation near_walls = NearWallInterpolation::nearest_interior;
  // Gas-to-particle weights (shared by the reaction): 0 = trilinear over the cell; > 0 = a
  // square filter of this width, m (the reference case files: SQUARE_DPVM, 0.5 mm).
  double interpolation_filter_width = 0.0;
  // OpenMP threads for apply(); 0: automatic (coupling/threads.hpp: omp_get_max_threads() for
  // large clouds). Results are bitwise the same for a given thread count; one thread is the
  // plain serial loop.
  int threads = 0;
};

struct CouplingTotals {
  Eigen::Vector3d drag = Eigen::Vector3d::Zero();           // N, sum of V_p beta (u_g - u_p)
  Eigen::Vector3d pressure = Eigen::Vector3d::Zero();       // N, sum of -V_p grad p
  Eigen::Vector3d to_boundaries = Eigen::Vector3d::Zero();  // N, drag reaction on fixed faces
};

class DragCoupling {
 public:
  explicit DragCoupling(const BoundaryLayout& layout);

  // Writes the fluid force on each particle into `force` (overwrites). With `exchange` given,
  // adds the drag reaction to it with the factor `weight`. Threaded (s.threads); not reentrant
  // on one object (the per-thread reaction buffers are members).
  CouplingTotals apply(const GasFields& gas, const GasProperties& props, double wall_velocity_z,
                       const DragSettings& s, const ParticleView& particles,
                       std::span<Eigen::Vector3d> force, InterphaseExchange* exchange,
                       double weight = 1.0) const;

  const BoundaryLayout& layout() const { return layout_; }

 private:
  // The reaction of lattice c as (K, S) pairs (interpolation.hpp ValuePair), in the layout of
  // the exchange's fields.
  using ReactionPairs = std::array<std::vector<ValuePair>, 3>;
  CouplingTotals apply_range(const GasFields& gas, const GasProperties& props,
                             double wall_velocity_z, const DragSettings& s,
                             const ParticleView& particles, std::span<Eigen::Vector3d> force,
                             ReactionPairs* reaction, double weight, std::size_t begin,
                             std::size_t end) const;
  // apply_range's particles with `make`'s stencils (SquareFilter == make.square_filter()).
  template <bool SquareFilter>
  CouplingTotals particle_loop(const GasFields& gas, const GasProperties& props,
                               double wall_velocity_z, const DragSettings& s,
                               const StencilMaker& make, const ParticleView& particles,
                               std::span<Eigen::Vector3d> force, ReactionPairs* reaction,
                               double weight, std::size_t begin, std::size_t end) const;
  // What the particles read, as pairs: (u_c, dp/dx_c) on face lattice c = 0..2 and
  // (eps, rho) on the cells (3); refilled from the gas at every apply().
  mutable std::array<std::vector<ValuePair>, 4> gas_pairs_;
  mutable std::vector<ReactionPairs> reaction_;  // per thread, see apply()
  struct Image {
    int node;
    double sign;
    double wall_factor;
    bool active;  // the image is a momentum unknown along this axis (BoundaryLayout::is_active)
  };
  // Per lattice c and axis d, the image of every node from -halo to nodes + halo - 1.
  std::array<std::array<std::vector<Image>, 3>, 3> images_;
  BoundaryLayout layout_;
};

// Momentum per unit time that the gas receives from `exchange` at its current velocity,
// sum over the active faces of V_f (S - K u), N.
Eigen::Vector3d gas_momentum_from_exchange(const BoundaryLayout& layout,
                                           const InterphaseExchange& e, const GasFields& gas);

// Replaces K u by its value at the given velocity: S <- S - K u, K <- 0.
void make_explicit(InterphaseExchange& e, const GasFields& gas);

class DragAccumulator {
 public:
  explicit DragAccumulator(const StaggeredGrid& g) { sum_.allocate(g); }
  // One DEM sub-step of length dt: forces into `force`, reaction accumulated with weight dt.
  CouplingTotals add_substep(const DragCoupling& coupling, const GasFields& gas,
                             const GasProperties& props, double wall_velocity_z,
                             const DragSettings& s, const ParticleView& particles,
                             std::span<Eigen::Vector3d> force, double dt) {
    time_ += dt;
    return coupling.apply(gas, props, wall_velocity_z, s, particles, force, &sum_, dt);
  }
  double time() const { return time_; }
  // exchange = accumulated / time (cleared when nothing was accumulated).
  void average_into(InterphaseExchange& exchange) const;
  void reset() {
    sum_.clear();
    time_ = 0.0;
  }
  // For checkpoints: the sub-steps accumulated so far in the current gas interval.
  const InterphaseExchange& accumulated() const { return sum_; }
  void restore(const InterphaseExchange& sum, double time) {
    sum_ = sum;
    time_ = time;
  }

 private:
  InterphaseExchange sum_;
  double time_ = 0.0;
};

}  // namespace vb::gas
