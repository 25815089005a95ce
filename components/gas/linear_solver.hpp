#pragma once
// The linear solves of the gas step behind a small interface, so that a distributed solver
// (hypre's structured-grid multigrid, PETSc) can replace Eigen's Krylov solvers later without
// touching the assembly. Matrices are compressed row-major; the pattern of a system stays fixed
// for the whole run, only the values change.
#include <Eigen/Sparse>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace vb::gas {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

enum class KrylovMethod {
  bicgstab,  // any matrix; the pressure correction and momentum systems are not symmetric
  cg,        // symmetric positive definite systems only
};
enum class Preconditioner {
  diagonal,   // Jacobi
  ilut,       // Eigen's IncompleteLUT (dual threshold); strong but costly to set up
  dilu,       // diagonal ILU, preconditioners.hpp
  multigrid,  // aggregation multigrid V-cycle on the structured grid, preconditioners.hpp
};

struct LinearSolverSettings {
  KrylovMethod method = KrylovMethod::bicgstab;
  Preconditioner preconditioner = Preconditioner::ilut;
  double tolerance = 1e-8;  // on ||A x - b|| / ||b||
  int max_iterations = 1000;
  double ilut_drop_tolerance = 1e-4;
  int ilut_fill_factor = 10;
};

struct LinearSolveResult {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = true;
  bool preconditioner_rebuilt = false;
  double setup_s = 0.0;    // preconditioner set-up
  double iterate_s = 0.0;  // Krylov iterations
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // x holds the initial guess on entry and the solution on return.
  virtual LinearSolveResult solve(const SparseMatrix& a, const Eigen::VectorXd& b,
                                  Eigen::VectorXd& x) = 0;
  virtual std::string name() const = 0;
};

// `grid` gives the structured dimensions of the rows (i fastest), used by the multigrid.
std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverSettings& s,
                                                 std::array<int, 3> grid = {0, 0, 0});

// A 7-point stencil system with a fixed pattern: each row has its diagonal and up to six links
// (column index or -1). A link to the row itself or two links to the same column share one
// stored entry, which covers periodic axes with one or two cells.
class StencilMatrix {
 public:
  void build(std::size_t rows, const std::vector<std::array<int, 6>>& links);
  void set_zero() {
    std::fill(a_.valuePtr(), a_.valuePtr() + a_.nonZeros(), 0.0);
    rhs_.setZero();
  }
  void add_diagonal(std::size_t row, double v) { a_.valuePtr()[diag_[row]] += v; }
  void add_link(std::size_t row, int link, double v) { a_.valuePtr()[link_slot_[row][link]] += v; }
  double diagonal(std::size_t row) const { return a_.valuePtr()[diag_[row]]; }
  // Where add_diagonal and add_link write (positions in the value array; -1: no entry).
  int diagonal_slot(std::size_t row) const { return diag_[row]; }
  const int* diagonal_slots() const { return diag_.data(); }
  int link_slot(std::size_t row, int link) const { return link_slot_[row][std::size_t(link)]; }
  Eigen::VectorXd& rhs() { return rhs_; }
  const SparseMatrix& matrix() const { return a_; }
  SparseMatrix& matrix_values() { return a_; }  // for writing values in place; keep the pattern
  std::size_t rows() const { return std::size_t(a_.rows()); }

 private:
  SparseMatrix a_;
  Eigen::VectorXd rhs_;
  std::vector<int> diag_;
  std::vector<std::array<int, 6>> link_slot_;
};

}  // namespace vb::gas
