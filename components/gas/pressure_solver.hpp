#pragma once
// The pressure-correction equation of the gas step as what it is: a 7-point stencil on the cell
// grid (rows i fastest, then j, then k), and the structured solvers for it.
//
//   pfmg       hypre's Struct interface: BiCGSTAB preconditioned by one PFMG V-cycle
//              (semi-coarsening multigrid, Ashby & Falgout 1996; red-black Gauss-Seidel,
//              Galerkin coarse operators). On MPI_COMM_SELF, or over the ranks of the gas's
//              z-slabs with each rank's slab as its box (PressureSolverSettings::ranks).
//   multigrid  BiCGSTAB preconditioned by a geometric multigrid V-cycle of our own on the same
//              stencil arrays (structured_multigrid.hpp): 2x2x2 agglomeration with Galerkin
//              coarse stencils, red-black Gauss-Seidel smoothing.
//   eigen      the matrix in compressed rows for Eigen's BiCGSTAB with the preconditioner of
//              LinearSolverSettings (the solver before the structured ones; kept for comparison).
//
// All three solve A x = b to ||A x - b|| <= tolerance ||b|| from the initial guess in x.
#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "components/gas/linear_solver.hpp"
#include "components/gas/rank_slabs.hpp"

namespace vb::gas {

enum class PressureSolverKind { pfmg, multigrid, eigen };

// A 7-point system on an nx x ny x nz block of cells. link[l][r] is the coefficient of row r's
// neighbour across face l (0: -x, 1: +x, 2: -y, 3: +y, 4: -z, 5: +z); 0 where the face is
// closed or a boundary (its part is in the diagonal). Along a periodic axis the neighbour of the
// first cell across its low face is the last cell, and so on; a periodic axis of one cell links
// a row to itself.
struct CellStencil {
  std::array<int, 3> dims{0, 0, 0};
  std::array<bool, 3> periodic{false, false, false};
  std::vector<double> diag, rhs;
  std::array<std::vector<double>, 6> link;

  void resize(std::array<int, 3> n, std::array<bool, 3> per) {
    dims = n;
    periodic = per;
    const std::size_t rows = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
    diag.assign(rows, 0.0);
    rhs.assign(rows, 0.0);
    for (auto& l : link) l.assign(rows, 0.0);
  }
  std::size_t rows() const { return diag.size(); }
  // The row across face l of row (i, j, k), or -1 where there is none (a non-periodic edge).
  long neighbour(int i, int j, int k, int l) const;
  // y = A x (serial; for tests and residuals).
  void multiply(const std::vector<double>& x, std::vector<double>& y) const;
};

struct PressureSolverSettings {
  PressureSolverKind kind = PressureSolverKind::multigrid;
  // On ||A x - b|| / ||b||. The outer iterations converge the step to the mass and momentum
  // tolerances whatever this is; 1e-3 takes as many of them on the paper's grid as 1e-6 did
  // (two per step in bench_gas_step) with about half the Krylov iterations.
  double tolerance = 1e-3;
  int max_iterations = 200;
  int threads = 1;                         // for the solvers that use threads (multigrid)
  double multigrid_correction_scale = 1.4;  // multigrid: scale of the coarse-grid correction
  LinearSolverSettings eigen{KrylovMethod::bicgstab, Preconditioner::multigrid, 1e-6, 500};
  // pfmg only: the ranks the cells are split over and this rank's box of cells, [box_lo,
  // box_hi) along each axis (rank_slabs.hpp; box_hi -1: to the end), whose rows are the block
  // from box_first_row in box order (i fastest). The solver then reads and writes only the box's
  // rows of the stencil and of x; the caller exchanges x.
  GasRanks ranks{};
  std::array<int, 3> box_lo{0, 0, 0}, box_hi{-1, -1, -1};
  std::size_t box_first_row = 0;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  // x: the initial guess on entry (resized to the rows if its size differs), the solution on
  // return. The stencil's pattern (dims, periodic axes) is fixed for the solver's life.
  virtual LinearSolveResult solve(const CellStencil& a, std::vector<double>& x) = 0;
  // The next solve is the first of a new gas step (or of a step tried again). A solver that
  // keeps its preconditioner between the solves of one step builds it again there.
  virtual void next_step() {}
  virtual std::string name() const = 0;
};

std::unique_ptr<PressureSolver> make_pressure_solver(const PressureSolverSettings& s,
                                                     std::array<int, 3> dims,
                                                     std::array<bool, 3> periodic);

// hypre needs MPI: initialises it (MPI_THREAD_FUNNELED) if no one has, and finalises it at exit
// in that case only; HYPRE_Init once. Safe to call from any number of solvers.
void ensure_hypre_initialised();

// The result of a hypre Krylov solve (the pressure's, the momentum's): its iterations and final
// relative residual, timed from t0 (set-up) and t1 (iterations) to now, converged if the residual
// and the n values of x are finite and the residual at most the tolerance. Clears hypre's error
// flag, which a solve that did not converge sets (`converged` reports it).
LinearSolveResult hypre_solve_result(int iterations, double relative_residual, double tolerance, const double* x,
                                     std::size_t n, std::chrono::steady_clock::time_point t0,
                                     std::chrono::steady_clock::time_point t1);

}  // namespace vb::gas
