// The pressure solve through hypre's Struct interface: BiCGSTAB preconditioned by one PFMG
// V-cycle per application, on MPI_COMM_SELF (one box: this process's whole grid) or over the
// gas's ranks, each rank's slab its box (rank_slabs.hpp).
#include <HYPRE_struct_ls.h>
#include <HYPRE_utilities.h>
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "components/gas/pressure_solver.hpp"

namespace vb::gas {

namespace {

bool g_owns_mpi = false;

void finalise_hypre() {
  HYPRE_Finalize();
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (g_owns_mpi && !finalised) MPI_Finalize();
}

// Stencil entry 0 is the cell itself, entry 1 + l the neighbour across face l.
constexpr HYPRE_Int kOffsets[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                      {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

class HyprePfmg final : public PressureSolver {
 public:
  HyprePfmg(const PressureSolverSettings& s, std::array<int, 3> dims, std::array<bool, 3> periodic)
      : s_(s), dims_(dims), periodic_(periodic), comm_(s.ranks.distributed() ? s.ranks.comm() : MPI_COMM_SELF) {
    // This rank's box and its rows in box order (i fastest): one block of rows (the gas numbers
    // the rows box by box, gas_solver.cpp).
    std::size_t cells = 1;
    for (int d = 0; d < 3; ++d) {
      lo_[d] = s.box_lo[std::size_t(d)];
      hi_[d] = (s.box_hi[std::size_t(d)] < 0 ? dims_[std::size_t(d)] : s.box_hi[std::size_t(d)]) - 1;
      cells *= std::size_t(std::max<HYPRE_Int>(hi_[d] - lo_[d] + 1, 0));
    }
    r0_ = s.box_first_row, r1_ = r0_ + cells;
  }
  ~HyprePfmg() override {
    if (!ready_) return;
    destroy_solver();
    HYPRE_StructVectorDestroy(x_);
    HYPRE_StructVectorDestroy(b_);
    HYPRE_StructMatrixDestroy(a_);
    HYPRE_StructStencilDestroy(stencil_);
    HYPRE_StructGridDestroy(grid_);
  }
  HyprePfmg(const HyprePfmg&) = delete;
  HyprePfmg& operator=(const HyprePfmg&) = delete;

  LinearSolveResult solve(const CellStencil& a, std::vector<double>& x) override {
    LinearSolveResult r;
    const std::size_t n = a.rows();
    if (x.size() != n) x.assign(n, 0.0);
    // This rank's rows: the cells of its slab (all of them on one process).
    const std::size_t r0 = r0_, r1 = r1_;
    double bb = 0.0;
    for (std::size_t q = r0; q < r1; ++q) bb += a.rhs[q] * a.rhs[q];
    bb = s_.ranks.sum(bb);  // every rank takes the same branch
    if (bb == 0.0) {
      std::fill(x.begin() + std::ptrdiff_t(r0), x.begin() + std::ptrdiff_t(r1), 0.0);
      return r;
    }
    auto t0 = std::chrono::steady_clock::now();
    create();  // MPI and the grid on the first solve, so that `vibrobed check` never starts MPI
    // Each stencil entry from its own array of the box's rows (hypre reads one entry's values
    // contiguously): the centre, then the six links. A periodic axis of one cell links a row to
    // itself: that link belongs to the centre, and its entry is zero.
    const bool mine = r1 > r0;  // a rank past the slabs holds no box
    if (mine) {
      const double* centre = a.diag.data() + r0;
      if (self_link_[0] || self_link_[1] || self_link_[2]) {
        vals_.assign(a.diag.begin() + std::ptrdiff_t(r0), a.diag.begin() + std::ptrdiff_t(r1));
        zeros_.assign(r1 - r0, 0.0);
        for (int l = 0; l < 6; ++l)
          if (self_link_[l / 2])
            for (std::size_t q = r0; q < r1; ++q) vals_[q - r0] += a.link[l][q];
        centre = vals_.data();
      }
      HYPRE_Int entry = 0;
      HYPRE_StructMatrixSetBoxValues(a_, lo_, hi_, 1, &entry, const_cast<double*>(centre));
      for (int l = 0; l < 6; ++l) {
        entry = HYPRE_Int(1 + l);
        const double* w = self_link_[l / 2] ? zeros_.data() : a.link[l].data() + r0;
        HYPRE_StructMatrixSetBoxValues(a_, lo_, hi_, 1, &entry, const_cast<double*>(w));
      }
    }
    HYPRE_StructMatrixAssemble(a_);
    if (mine) HYPRE_StructVectorSetBoxValues(b_, lo_, hi_, const_cast<double*>(a.rhs.data() + r0));
    HYPRE_StructVectorAssemble(b_);
    if (mine) HYPRE_StructVectorSetBoxValues(x_, lo_, hi_, x.data() + r0);
    HYPRE_StructVectorAssemble(x_);

    // The preconditioner is built at the first solve of a step and kept for the step's later
    // solves: their matrices differ only through the outer iterations' small changes of d and
    // the density, and BiCGSTAB multiplies by the current matrix whatever the preconditioner.
    // PFMG's finest level reads the current values too (it refers to the matrix, it does not
    // copy it); only its coarse operators are the first solve's. On the paper's grid the
    // iterations per solve stay the same and the set-up (about a third of a solve) goes from
    // every solve to one a step.
    if (!solver_ready_ || rebuild_) {
      build_solver();
      rebuild_ = false;
      r.preconditioner_rebuilt = true;
    }
    auto t1 = std::chrono::steady_clock::now();
    HYPRE_StructBiCGSTABSolve(krylov_, a_, b_, x_);
    HYPRE_Int its = 0;
    double res = 0.0;
    HYPRE_StructBiCGSTABGetNumIterations(krylov_, &its);
    HYPRE_StructBiCGSTABGetFinalRelativeResidualNorm(krylov_, &res);
    if (!(res <= s_.tolerance) && !r.preconditioner_rebuilt) {
      // The kept preconditioner no longer serves: build it on this matrix and go on from where
      // the solve stopped (res is the same on every rank, so every rank takes this branch).
      HYPRE_ClearAllErrors();
      build_solver();
      r.preconditioner_rebuilt = true;
      HYPRE_Int more = 0;
      HYPRE_StructBiCGSTABSolve(krylov_, a_, b_, x_);
      HYPRE_StructBiCGSTABGetNumIterations(krylov_, &more);
      HYPRE_StructBiCGSTABGetFinalRelativeResidualNorm(krylov_, &res);
      its += more;
    }
    if (mine) HYPRE_StructVectorGetBoxValues(x_, lo_, hi_, x.data() + r0);
    const bool rebuilt = r.preconditioner_rebuilt;
    r = hypre_solve_result(int(its), res, s_.tolerance, x.data() + r0, r1 - r0, t0, t1);
    r.preconditioner_rebuilt = rebuilt;
    return r;
  }
  void next_step() override { rebuild_ = true; }
  std::string name() const override { return "bicgstab+pfmg (hypre)"; }

 private:
  // BiCGSTAB preconditioned by one PFMG V-cycle, set up on the matrix's current values.
  void build_solver() {
    destroy_solver();
    HYPRE_StructBiCGSTABCreate(comm_, &krylov_);
    HYPRE_StructBiCGSTABSetTol(krylov_, s_.tolerance);
    HYPRE_StructBiCGSTABSetMaxIter(krylov_, s_.max_iterations);
    HYPRE_StructBiCGSTABSetLogging(krylov_, 1);
    HYPRE_StructPFMGCreate(comm_, &pfmg_);
    HYPRE_StructPFMGSetTol(pfmg_, 0.0);
    HYPRE_StructPFMGSetMaxIter(pfmg_, 1);
    HYPRE_StructPFMGSetZeroGuess(pfmg_);
    // Red-black Gauss-Seidel, red then black both before and after the coarse correction (type
    // 3; BiCGSTAB needs no symmetric preconditioner): on the paper's grid (walls on every side)
    // 2.4 iterations per solve instead of 3 with the symmetric order (type 2), at the same cost
    // per cycle. With a periodic axis it can stall (a 2 x 2 x 12 system periodic in x and y did
    // not converge), so there the symmetric order.
    const bool any_periodic = periodic_[0] || periodic_[1] || periodic_[2];
    HYPRE_StructPFMGSetRelaxType(pfmg_, any_periodic ? 2 : 3);
    HYPRE_StructPFMGSetNumPreRelax(pfmg_, 1);
    HYPRE_StructPFMGSetNumPostRelax(pfmg_, 1);
    HYPRE_StructBiCGSTABSetPrecond(krylov_, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, pfmg_);
    HYPRE_StructBiCGSTABSetup(krylov_, a_, b_, x_);
    solver_ready_ = true;
  }
  void destroy_solver() {
    if (!solver_ready_) return;
    HYPRE_StructBiCGSTABDestroy(krylov_);
    HYPRE_StructPFMGDestroy(pfmg_);
    solver_ready_ = false;
  }

  void create() {
    if (ready_) return;
    ensure_hypre_initialised();
    HYPRE_StructGridCreate(comm_, 3, &grid_);
    if (r1_ > r0_) HYPRE_StructGridSetExtents(grid_, lo_, hi_);
    HYPRE_Int period[3] = {0, 0, 0};
    for (int d = 0; d < 3; ++d) {
      self_link_[d] = periodic_[d] && dims_[d] == 1;
      if (periodic_[d] && dims_[d] > 1) period[d] = dims_[d];
    }
    HYPRE_StructGridSetPeriodic(grid_, period);
    HYPRE_StructGridAssemble(grid_);
    HYPRE_StructStencilCreate(3, 7, &stencil_);
    for (int e = 0; e < 7; ++e)
      HYPRE_StructStencilSetElement(stencil_, e, const_cast<HYPRE_Int*>(kOffsets[e]));
    HYPRE_StructMatrixCreate(comm_, grid_, stencil_, &a_);
    HYPRE_StructMatrixInitialize(a_);
    HYPRE_StructVectorCreate(comm_, grid_, &b_);
    HYPRE_StructVectorInitialize(b_);
    HYPRE_StructVectorCreate(comm_, grid_, &x_);
    HYPRE_StructVectorInitialize(x_);
    ready_ = true;
  }

  PressureSolverSettings s_;
  std::array<int, 3> dims_;
  std::array<bool, 3> periodic_;
  MPI_Comm comm_;
  HYPRE_Int lo_[3], hi_[3];
  std::size_t r0_ = 0, r1_ = 0;  // the box's rows, in box order
  std::array<bool, 3> self_link_{false, false, false};
  bool ready_ = false;
  bool solver_ready_ = false, rebuild_ = true;
  HYPRE_StructSolver krylov_{}, pfmg_{};
  HYPRE_StructGrid grid_{};
  HYPRE_StructStencil stencil_{};
  HYPRE_StructMatrix a_{};
  HYPRE_StructVector b_{}, x_{};
  std::vector<double> vals_, zeros_;  // the centre and a zero entry where a row links to itself
};

}  // namespace

LinearSolveResult hypre_solve_result(int iterations, double relative_residual, double tolerance, const double* x,
                                     std::size_t n, std::chrono::steady_clock::time_point t0,
                                     std::chrono::steady_clock::time_point t1) {
  HYPRE_ClearAllErrors();
  LinearSolveResult r;
  r.setup_s = std::chrono::duration<double>(t1 - t0).count();
  r.iterate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  r.iterations = iterations;
  r.relative_residual = relative_residual;
  bool finite = std::isfinite(relative_residual);
  for (std::size_t q = 0; q < n; ++q) finite = finite && std::isfinite(x[q]);
  r.converged = finite && relative_residual <= tolerance;
  return r;
}

void ensure_hypre_initialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      g_owns_mpi = true;
    }
    HYPRE_Init();
    std::atexit(finalise_hypre);
  });
}

std::unique_ptr<PressureSolver> make_hypre_pfmg(const PressureSolverSettings& s,
                                                std::array<int, 3> dims,
                                                std::array<bool, 3> periodic) {
  return std::make_unique<HyprePfmg>(s, dims, periodic);
}

}  // namespace vb::gas
