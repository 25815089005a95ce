#include "components/gas/pressure_solver.hpp"

#include <stdexcept>

#include "components/gas/structured_multigrid.hpp"

namespace vb::gas {

std::unique_ptr<PressureSolver> make_hypre_pfmg(const PressureSolverSettings& s,
                                                std::array<int, 3> dims,
                                                std::array<bool, 3> periodic);

long CellStencil::neighbour(int i, int j, int k, int l) const {
  int n[3] = {i, j, k};
  const int d = l / 2;
  n[d] += (l % 2) ? 1 : -1;
  if (n[d] < 0 || n[d] >= dims[d]) {
    if (!periodic[d]) return -1;
    n[d] = (n[d] + dims[d]) % dims[d];
  }
  return (long(n[2]) * dims[1] + n[1]) * dims[0] + n[0];
}

void CellStencil::multiply(const std::vector<double>& x, std::vector<double>& y) const {
  y.assign(rows(), 0.0);
  std::size_t r = 0;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i, ++r) {
        double s = diag[r] * x[r];
        for (int l = 0; l < 6; ++l) {
          const long c = neighbour(i, j, k, l);
          if (c >= 0) s += link[l][r] * x[std::size_t(c)];
        }
        y[r] = s;
      }
}

namespace {

LinearSolverSettings krylov_settings(const PressureSolverSettings& s) {
  LinearSolverSettings k = s.eigen;
  k.tolerance = s.tolerance;
  k.max_iterations = s.max_iterations;
  return k;
}

// The stencil in compressed rows for the Eigen solvers (linear_solver.hpp).
class EigenPressure final : public PressureSolver {
 public:
  EigenPressure(const PressureSolverSettings& s, std::array<int, 3> dims, std::array<bool, 3> periodic)
      : solver_(make_linear_solver(krylov_settings(s), dims)) {
    CellStencil pattern;
    pattern.resize(dims, periodic);
    std::vector<std::array<int, 6>> cols(pattern.rows());
    std::size_t r = 0;
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i, ++r)
          for (int l = 0; l < 6; ++l) cols[r][l] = int(pattern.neighbour(i, j, k, l));
    m_.build(pattern.rows(), cols);
  }
  LinearSolveResult solve(const CellStencil& a, std::vector<double>& x) override {
    m_.set_zero();
    const std::size_t n = a.rows();
    Eigen::VectorXd& b = m_.rhs();
    for (std::size_t r = 0; r < n; ++r) {
      m_.add_diagonal(r, a.diag[r]);
      for (int l = 0; l < 6; ++l)
        if (a.link[l][r] != 0.0) m_.add_link(r, l, a.link[l][r]);
      b[Eigen::Index(r)] = a.rhs[r];
    }
    if (x.size() != n) x.assign(n, 0.0);
    xv_ = Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(n));
    const LinearSolveResult res = solver_->solve(m_.matrix(), b, xv_);
    Eigen::Map<Eigen::VectorXd>(x.data(), Eigen::Index(n)) = xv_;
    return res;
  }
  std::string name() const override { return solver_->name(); }

 private:
  std::unique_ptr<LinearSolver> solver_;
  StencilMatrix m_;
  Eigen::VectorXd xv_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_pressure_solver(const PressureSolverSettings& s,
                                                     std::array<int, 3> dims,
                                                     std::array<bool, 3> periodic) {
  switch (s.kind) {
    case PressureSolverKind::pfmg:
      return make_hypre_pfmg(s, dims, periodic);
    case PressureSolverKind::multigrid:
      return std::make_unique<StructuredMultigridSolver>(s, dims, periodic);
    case PressureSolverKind::eigen:
      return std::make_unique<EigenPressure>(s, dims, periodic);
  }
  throw std::logic_error("make_pressure_solver: unknown kind");
}

}  // namespace vb::gas
