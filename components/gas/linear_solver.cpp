#include "components/gas/linear_solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <chrono>
#include <vector>

#include "components/gas/preconditioners.hpp"

namespace vb::gas {

namespace {

template <class Solver>
class EigenKrylov final : public LinearSolver {
 public:
  EigenKrylov(const LinearSolverSettings& s, std::string name, std::array<int, 3> grid = {0, 0, 0})
      : s_(s), name_(std::move(name)) {
    configure(solver_);
    if constexpr (std::is_same_v<typename Solver::Preconditioner, AggregationMultigrid>)
      solver_.preconditioner().set_grid(grid);
  }
  LinearSolveResult solve(const SparseMatrix& a, const Eigen::VectorXd& b,
                          Eigen::VectorXd& x) override {
    LinearSolveResult r;
    if (x.size() != b.size()) x = Eigen::VectorXd::Zero(b.size());
    if (b.squaredNorm() == 0.0) {
      x.setZero();
      return r;
    }
    auto t0 = std::chrono::steady_clock::now();
    solver_.compute(a);
    auto t1 = std::chrono::steady_clock::now();
    r.setup_s = std::chrono::duration<double>(t1 - t0).count();
    r.preconditioner_rebuilt = true;
    if (solver_.info() != Eigen::Success) {
      r.converged = false;
      r.relative_residual = 1.0;
      return r;
    }
    x = solver_.solveWithGuess(b, x);
    r.iterate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    r.iterations = int(solver_.iterations());
    r.relative_residual = solver_.error();
    r.converged = solver_.info() == Eigen::Success && x.allFinite();
    return r;
  }
  std::string name() const override { return name_; }

 private:
  template <class S>
  void configure(S& solver) {
    solver.setTolerance(s_.tolerance);
    solver.setMaxIterations(s_.max_iterations);
    if constexpr (std::is_same_v<typename S::Preconditioner, Eigen::IncompleteLUT<double>>) {
      solver.preconditioner().setDroptol(s_.ilut_drop_tolerance);
      solver.preconditioner().setFillfactor(s_.ilut_fill_factor);
    }
  }
  LinearSolverSettings s_;
  std::string name_;
  Solver solver_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverSettings& s,
                                                 std::array<int, 3> grid) {
  using Diag = Eigen::DiagonalPreconditioner<double>;
  using Ilut = Eigen::IncompleteLUT<double>;
  if (s.method == KrylovMethod::cg) {
    // Only the diagonal preconditioner keeps CG's operator symmetric.
    return std::make_unique<
        EigenKrylov<Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Diag>>>(
        s, "cg+diagonal");
  }
  if (s.preconditioner == Preconditioner::dilu)
    return std::make_unique<EigenKrylov<Eigen::BiCGSTAB<SparseMatrix, DiluPreconditioner>>>(
        s, "bicgstab+dilu");
  if (s.preconditioner == Preconditioner::multigrid)
    return std::make_unique<EigenKrylov<Eigen::BiCGSTAB<SparseMatrix, AggregationMultigrid>>>(
        s, "bicgstab+multigrid", grid);
  if (s.preconditioner == Preconditioner::ilut)
    return std::make_unique<EigenKrylov<Eigen::BiCGSTAB<SparseMatrix, Ilut>>>(s, "bicgstab+ilut");
  return std::make_unique<EigenKrylov<Eigen::BiCGSTAB<SparseMatrix, Diag>>>(s, "bicgstab+diagonal");
}

void StencilMatrix::build(std::size_t rows, const std::vector<std::array<int, 6>>& links) {
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(rows * 7);
  for (std::size_t r = 0; r < rows; ++r) {
    t.emplace_back(int(r), int(r), 0.0);
    for (int l = 0; l < 6; ++l)
      if (links[r][l] >= 0) t.emplace_back(int(r), links[r][l], 0.0);
  }
  a_.resize(Eigen::Index(rows), Eigen::Index(rows));
  a_.setFromTriplets(t.begin(), t.end());  // duplicates are summed into one entry
  a_.makeCompressed();
  rhs_ = Eigen::VectorXd::Zero(Eigen::Index(rows));
  diag_.assign(rows, -1);
  link_slot_.assign(rows, {-1, -1, -1, -1, -1, -1});
  const int* outer = a_.outerIndexPtr();
  const int* inner = a_.innerIndexPtr();
  auto slot = [&](std::size_t r, int col) {
    const int* b = inner + outer[r];
    const int* e = inner + outer[r + 1];
    const int* p = std::lower_bound(b, e, col);
    return int(p - inner);
  };
  for (std::size_t r = 0; r < rows; ++r) {
    diag_[r] = slot(r, int(r));
    for (int l = 0; l < 6; ++l)
      if (links[r][l] >= 0) link_slot_[r][l] = slot(r, links[r][l]);
  }
}

}  // namespace vb::gas
