#pragma once
// Preconditioners for Eigen's Krylov solvers (they follow Eigen's preconditioner concept:
// compute(A), info(), solve(b)) for the gas's 7-point systems.
//
//   DiluPreconditioner: diagonal ILU (D-ILU, Pommerell 1992): M = (D + L) D^-1 (D + U) with L and
//     U the strict triangles of A and D chosen so that diag(M) = diag(A). O(nnz) set-up, two
//     triangular sweeps per application.
//   AggregationMultigrid: one V-cycle of a Galerkin multigrid with piecewise-constant
//     prolongation over 2x2x2 blocks of the structured grid (axes of one cell are not coarsened),
//     symmetric Gauss-Seidel smoothing and a sparse LU on the coarsest level (Braess 1995;
//     Notay 2010 for aggregation as a preconditioner). Needs the grid dimensions; rows must be
//     ordered i fastest, then j, then k.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <array>
#include <memory>
#include <vector>

namespace vb::gas {

class DiluPreconditioner {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };

  DiluPreconditioner() = default;
  template <class M>
  DiluPreconditioner& analyzePattern(const M&) {
    return *this;
  }
  template <class M>
  DiluPreconditioner& factorize(const M& a) {
    return compute(a);
  }
  DiluPreconditioner& compute(const Matrix& a);
  Eigen::ComputationInfo info() const { return Eigen::Success; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return rows(); }

 private:
  Matrix a_;  // a copy: Eigen hands compute() a temporary
  Eigen::VectorXd inv_d_;
  std::vector<int> diag_pos_;
};

class AggregationMultigrid {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };

  AggregationMultigrid() = default;
  // The structured dimensions of the rows; without them the preconditioner is the identity.
  void set_grid(std::array<int, 3> dims) { dims_ = dims; }
  template <class M>
  AggregationMultigrid& analyzePattern(const M&) {
    return *this;
  }
  template <class M>
  AggregationMultigrid& factorize(const M& a) {
    return compute(a);
  }
  AggregationMultigrid& compute(const Matrix& a);
  Eigen::ComputationInfo info() const { return info_; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  Eigen::Index rows() const { return levels_.empty() ? 0 : levels_[0].a.rows(); }
  Eigen::Index cols() const { return rows(); }
  int levels() const { return int(levels_.size()); }

 private:
  struct Level {
    Matrix a;
    Matrix p;   // prolongation to this level from the next coarser
    Matrix pt;  // its transpose (restriction)
    std::array<int, 3> dims{1, 1, 1};
    Eigen::VectorXd inv_diag;
  };
  bool reuse_structure(const Matrix& a) const;
  void cycle(std::size_t l, const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<Level> levels_;
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<double>>> coarse_;
  std::vector<int> coarse_pattern_;  // outer and inner indices of the analysed coarse matrix
  Eigen::ComputationInfo info_ = Eigen::Success;
  mutable std::vector<Eigen::VectorXd> work_b_, work_x_, work_r_;
};

}  // namespace vb::gas
