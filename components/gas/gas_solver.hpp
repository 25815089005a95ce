#pragma once
// Volume-averaged, isothermal, weakly compressible gas (paper eqs. 1-4) on a staggered grid.
//
//   d(eps rho)/dt + div(eps rho u) = 0
//   d(eps rho u)/dt + div(eps rho u u) = -eps grad p + div tau + eps rho g + S - K u
//   rho = p M / (R T),  tau = mu (grad u + grad u^T) - 2/3 mu (div u) I
//
// S - K u is the interphase momentum from the particles per unit volume (K = sum beta V_p/V_c,
// S = sum beta V_p u_p / V_c, paper eq. 2), K implicit on the diagonal.
//
// Discretisation: finite volumes, implicit Euler in time; momentum convection by first-order
// upwind plus, optionally, a limited higher-order face value (van Leer, SMART, minmod) by
// deferred correction; the Laplacian part of the stress implicit, its remainder (for constant
// mu: mu/3 grad(div u)) explicit from the current iterate. Pressure-velocity coupling: SIMPLEC
// with outer iterations (optionally several pressure correctors per iteration), the density
// correction rho' = p' M/(R T) in the pressure equation (compressible SIMPLE, Van Doormaal,
// Raithby & McDonald 1987, J. Turbomach. 109:268), upwinded in its convective part; the
// pressure equation is a 7-point cell stencil solved by BiCGSTAB with our own geometric
// multigrid (default) or with hypre's structured multigrid PFMG (pressure_solver.hpp). Face values of eps and rho are the means of the two cells; the ghost cells above the
// outlet carry p_g = 2 p_out - p, which puts p_out exactly on the top face. As in paper eq. 2 the
// viscous stress carries no eps.
//
// One step (try_step) runs its stages in gas_solver.cpp: the start-of-step state, then per
// outer iteration the face fluxes and divergence, the momentum assembly with the residuals of
// the current iterate (convergence test), the momentum predictor with the SIMPLEC coefficients,
// and per pressure corrector the pressure-correction assembly, its solve and the correction of
// velocity, pressure and density. The coefficients are the pure functions of
// kernels/finite_volume.hpp. The loops run over rows with OpenMP (SolverSettings::threads);
// every row is computed alone and the residuals are maxima, so a step gives the same bits for
// any thread count.
//
// A step is converged when, at the start of an outer iteration, both
//   max over cells |mass imbalance| / (rho_ref U_ref A_z)   < mass_tolerance and
//   max over faces |momentum residual| / (a_P U_ref)         < momentum_tolerance,
// U_ref = max(|U_inlet|, max |u|, velocity_scale). A step that does not converge within
// max_iterations (or produces a non-finite value) throws vb::RunError with the time and the
// residuals, after restoring the state of the start of the step; advance() first retries with
// halved steps down to dt_min.
#include <Eigen/Core>
#include <array>
#include <vector>
#include <functional>
#include <memory>
#include <string>

#include "components/gas/boundary.hpp"
#include "components/gas/fields.hpp"
#include "components/gas/kernels/ideal_gas.hpp"
#include "components/gas/kernels/tvd.hpp"
#include "components/gas/linear_solver.hpp"
#include "components/gas/pressure_solver.hpp"
#include "framework/core/state_archive.hpp"
#include "framework/motion/vector_law.hpp"

namespace vb::gas {

class HypreMomentumSolver;

enum class PressureCoupling {
  simplec,  // d = eps A / (a_P - sum a_nb): no pressure relaxation needed when a_P is dominated
            // by the time and drag terms (dt ~ 1e-4 s, packed beds)
  simple,   // d = eps A / a_P: better when viscous links dominate a_P; in several dimensions it
            // needs pressure_relaxation < 1 (about 0.3)
};

// How the gas runs over the ranks of one run (rank_slabs.hpp): a grid of boxes of cells, columns
// along x by rows along z (y is never cut), one per rank.
enum class GasDecomposition {
  none,     // whole on every rank (each rank solves the same gas, bitwise)
  z_slabs,  // one slab of cells along z per rank (the 1 x P grid); the pressure solve is hypre's
            // PFMG over the ranks (on one rank too), the momentum solve bicgstab_rows over the
            // ranks' rows
  x_slabs,  // the same with slabs along x (the P x 1 grid; no periodic x)
  boxes,    // boxes along x and z, as the DEM cuts its box on many ranks: rank_grid, or the
            // shape with the least halo (gas_rank_grid, rank_slabs.hpp; no periodic x if cut)
};

// The momentum systems' solve: BiCGSTAB with the diagonal (Jacobi) preconditioner on the rows a
// process owns (bicgstab_rows, rank_slabs.hpp), whole or split into slabs. The systems are
// strongly diagonal at the gas step (on the paper's grid two iterations take the residual from
// 1e-2 to 1e-9 of ||b||).
enum class MomentumSolverKind {
  jacobi_bicgstab,  // bicgstab_rows (rank_slabs.hpp): ours, the rows' halo exchanged in its products
  hypre_bicgstab,   // hypre's Struct BiCGSTAB with diagonal scaling (hypre_momentum.hpp): the same method
};
struct MomentumSolveSettings {
  MomentumSolverKind kind = MomentumSolverKind::jacobi_bicgstab;
  double tolerance = 1e-8;  // on ||b - A u|| / ||b||
  int max_iterations = 500;
};

struct SolverSettings {
  ConvectionScheme convection = ConvectionScheme::smart;
  GasDecomposition decomposition = GasDecomposition::none;
  std::array<int, 2> rank_grid{0, 0};  // boxes: [columns along x, rows along z]; 0: chosen
  PressureCoupling coupling = PressureCoupling::simplec;
  int max_iterations = 40;      // outer iterations per step
  int pressure_correctors = 1;  // pressure corrections per outer iteration
  double mass_tolerance = 1e-6;
  double momentum_tolerance = 1e-4;
  double velocity_scale = 0.01;      // m/s, lower bound of U_ref in the residuals
  double divergence_residual = 1e6;  // a residual above this ends the step early as diverged
  // OpenMP threads of the assembly, corrections and the multigrid pressure solve; 0 takes
  // omp_get_max_threads(). A grid with fewer than 8192 cells per thread uses fewer threads.
  // 1 by default: a step opens some hundred parallel regions, and on a shared, loaded machine
  // each one can wait for a descheduled thread (measured: 2 threads 10x slower than 1 at a load
  // of 10 on 2 cores). The result is the same for any count.
  int threads = 1;
  // Threads Eigen may use inside a step (its OpenMP sparse products); 0 leaves Eigen's setting.
  // 1 by default: on a shared or oversubscribed machine the per-product parallel regions cost
  // far more than they save on these systems (measured 10x slower on 2 loaded cores).
  int eigen_threads = 1;
  bool log_iterations = false;       // print the residuals of every outer iteration to stdout
  // The momentum assembly's plain rows several at a time (row_kernels.hpp): auto (the widest
  // the CPU has), scalar, sse2, avx2 or avx512. Every choice gives the same bits.
  std::string simd = "auto";
  double momentum_relaxation = 1.0;  // implicit under-relaxation of the momentum predictor
  double pressure_relaxation = 1.0;
  PressureSolverSettings pressure_solver{};  // multigrid, to a relative residual of 1e-3
  MomentumSolveSettings momentum_solver{};
  // advance(): steps between dt_min and dt_max, halved on failure, grown by 1.5 after easy steps.
  double dt_min = 1e-6;
  double dt_max = 1e-4;
};

// Gravity from a framework vector law, e.g. vb::MovingFrameGravity for the paper's Method 1.
inline std::function<Eigen::Vector3d(double)> gravity_from(VectorLawPtr law) {
  return [law = std::move(law)](double t) { return law->at(t); };
}

struct GasConfig {
  GridSpec grid;
  GasProperties gas;
  BoundaryConditions boundaries;
  std::function<Eigen::Vector3d(double)> gravity;  // m/s^2 at time t; empty = (0, 0, -9.81)
  SolverSettings solver;
};

// The grid of boxes [columns along x, rows along z] a decomposition takes on `ranks` ranks over
// nx x nz cells: z_slabs 1 x P, x_slabs P x 1, boxes s.rank_grid (one box on one rank) or
// gas_rank_grid's choice (rank_slabs.hpp); at most one slab a cell layer; none: 1 x 1.
std::array<int, 2> decomposition_grid(const SolverSettings& s, int nx, int nz, int ranks, bool periodic_x);

// Which rank owns which nodes of a gas split over ranks (solver.decomposition): a node whose
// indices along the three axes are n (a cell or a face of any lattice) belongs to the rank r with
// box[r][d][0] <= n[d] < box[r][d][1] along every axis d (the ends of the grid unbounded; ranks
// past the boxes own nothing). The gas reads the interphase exchange only at the nodes it owns.
struct RankBoxes {
  std::vector<std::array<std::array<int, 2>, 3>> box;
};

// Momentum from the particles, on the face lattices of the velocity: the gas receives
// source - coefficient * u per unit volume (N/m^3). Written by coupling/drag_coupling.hpp.
struct InterphaseExchange {
  std::array<GridField, 3> coefficient;  // K, kg/(m^3 s)
  std::array<GridField, 3> source;       // S, N/m^3
  void allocate(const StaggeredGrid& g) {
    for (int a = 0; a < 3; ++a) {
      coefficient[a].allocate(g.faces(a), 1, 0.0);
      source[a].allocate(g.faces(a), 1, 0.0);
    }
  }
  void clear() {
    for (int a = 0; a < 3; ++a) {
      std::fill(coefficient[a].values.begin(), coefficient[a].values.end(), 0.0);
      std::fill(source[a].values.begin(), source[a].values.end(), 0.0);
    }
  }
};

struct StepTimings {
  double assemble_s = 0.0;  // momentum and pressure-equation assembly, residuals
  double solve_s = 0.0;     // linear solves (incl. preconditioner set-up)
  double pressure_solve_s = 0.0;  // of solve_s, the pressure-correction solves
  double other_s = 0.0;     // halo fills, corrections, fluxes
  // Of other_s, what every rank of a split into slabs does on the whole grid whatever its share:
  // the start-of-step copies, and at the end the gather of the fields onto every rank and their
  // halos, density and gradients (the light stages between run on each rank's window).
  double whole_s = 0.0;
};

struct StepReport {
  double t_end = 0.0;
  double dt = 0.0;
  int iterations = 0;
  double mass_residual = 0.0;
  double momentum_residual = 0.0;
  bool converged = false;
  int pressure_iterations = 0;  // Krylov iterations, summed over the step
  int pressure_solves = 0;
  int momentum_iterations = 0;
  StepTimings timings;
};

struct AdvanceReport {
  int steps = 0;
  int rejected = 0;
  double dt_last = 0.0;
  int iterations = 0;           // outer iterations, rejected tries included
  int pressure_iterations = 0;  // Krylov iterations of the pressure solves
  int pressure_solves = 0;
  StepTimings timings;
};

class GasSolver {
 public:
  explicit GasSolver(GasConfig config);
  ~GasSolver();
  GasSolver(const GasSolver&) = delete;
  GasSolver& operator=(const GasSolver&) = delete;

  // Hydrostatic pressure below the outlet for gravity(t0), plug flow U(t0)/eps along z, and the
  // current void fraction taken as the previous one as well.
  void initialise(double t0);

  const GasConfig& config() const { return config_; }
  const StaggeredGrid& grid() const { return grid_; }
  const BoundaryLayout& layout() const { return layout_; }
  const GasFields& fields() const { return fields_; }
  GasFields& fields() { return fields_; }

  // The void fraction of the coming step; write the owned cells, the solver fills the halo.
  GridField& void_fraction() { return fields_.void_fraction; }
  // Make the current void fraction also the previous one (no d eps/dt in the next step).
  void commit_void_fraction_history();
  InterphaseExchange& exchange() { return exchange_; }
  const InterphaseExchange& exchange() const { return exchange_; }
  // The gas's split over ranks, or nullptr where every rank holds the whole gas: the nodes each
  // rank owns, and the windows its light stages read (its box and kWindowLayers cell layers of
  // its neighbours' along each cut axis). A split step reads the void fraction only on its rank's
  // window and makes it whole again at its end with the rest of the fields.
  const RankBoxes* rank_boxes() const;
  const RankBoxes* rank_windows() const;
  // Over ranks (a split gas): the cells each rank reads from the gas beyond its window (the
  // coupling's particles), a box of cells [x0, x1) x [z0, z1) per rank (y whole; every rank
  // passes the same list). A step then ends with the fields (velocities, pressure, void
  // fraction) current on each rank's window and box only, from their owners, instead of whole
  // on every rank, unless it is to end whole (set_whole_at_end). Collective: the fields are made
  // current in the new boxes at once. An empty list: whole again.
  // Each reader (any address naming it) keeps its own list; a rank reads the smallest box holding
  // all of its readers' boxes.
  void read_boxes(const void* reader, const std::vector<std::array<int, 4>>& boxes);
  void set_whole_at_end(bool whole);
  // Over ranks: how many steps ended with the fields whole on every rank, and how many on the
  // ranks' windows and read boxes only.
  std::array<std::int64_t, 2> step_ends() const;
  // The fields whole on every rank now (collective; nothing to do on one rank or whole already).
  void make_whole();

  // One implicit step from t to t + dt. Throws RunError (state restored) if it does not converge.
  StepReport step(double t, double dt);
  // As step(), but returns converged = false instead of throwing (state restored).
  StepReport try_step(double t, double dt);
  // From t0 to t1 with adaptive steps in [dt_min, dt_max]; throws RunError below dt_min, and
  // at once (naming the cell or face and the time) when the void fraction or the interphase
  // exchange it was given holds a NaN or Inf.
  AdvanceReport advance(double t0, double t1);
  void check_inputs(double t) const;

  // Diagnostics of the current state.
  double gas_mass() const;          // sum eps rho V over the owned cells, kg
  double inlet_mass_flow() const;   // kg/s into the domain through the bottom
  double outlet_mass_flow() const;  // kg/s out of the domain through the top
  // Fills the halos and the face pressure gradient from the owned values (after external edits).
  void refresh(double t);

  // Checkpoint: everything a later step reads (fields with their halos, the previous void
  // fraction, the momentum solver's starting guesses and face fluxes, the adaptive step and the
  // interphase exchange), so a restarted run continues bitwise. Keys start with `prefix`.
  void save_state(StateArchive& out, const std::string& prefix = "gas.") const;
  void load_state(const StateArchive& in, const std::string& prefix = "gas.");

 private:
  // Everything a later step reads, by checkpoint key: one list for save_state and load_state,
  // so neither can miss a field the other has (gas_state.cpp).
  template <class Solver>
  static auto state_fields(Solver& solver);
  void gather_fields(bool whole);  // read_boxes, make_whole
  HypreMomentumSolver& hypre_momentum(int lattice);  // made at its first solve
  class Step;  // the stages of one step (gas_solver.cpp)
  friend class Step;
  struct Impl;
  GasConfig config_;
  StaggeredGrid grid_;
  BoundaryLayout layout_;
  GasFields fields_;
  InterphaseExchange exchange_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vb::gas
