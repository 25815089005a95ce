#include "components/gas/preconditioners.hpp"

#include <algorithm>

namespace vb::gas {

DiluPreconditioner& DiluPreconditioner::compute(const Matrix& a) {
  a_ = a;
  a_.makeCompressed();
  const int n = int(a_.rows());
  const int* outer = a_.outerIndexPtr();
  const int* inner = a_.innerIndexPtr();
  const double* val = a_.valuePtr();
  diag_pos_.assign(std::size_t(n), -1);
  for (int r = 0; r < n; ++r)
    for (int q = outer[r]; q < outer[r + 1]; ++q)
      if (inner[q] == r) diag_pos_[std::size_t(r)] = q;
  Eigen::VectorXd d(n);
  // d_i = a_ii - sum_{j < i} a_ij a_ji / d_j; a_ji is found in row j (the pattern is symmetric).
  for (int i = 0; i < n; ++i) {
    double di = diag_pos_[std::size_t(i)] >= 0 ? val[diag_pos_[std::size_t(i)]] : 1.0;
    for (int q = outer[i]; q < outer[i + 1]; ++q) {
      const int j = inner[q];
      if (j >= i) continue;
      const int* b = inner + outer[j];
      const int* e = inner + outer[j + 1];
      const int* p = std::lower_bound(b, e, i);
      if (p != e && *p == i) di -= val[q] * val[p - inner] / d[j];
    }
    d[i] = di != 0.0 ? di : 1.0;
  }
  inv_d_ = d.cwiseInverse();
  return *this;
}

Eigen::VectorXd DiluPreconditioner::solve(const Eigen::VectorXd& b) const {
  const int n = int(b.size());
  Eigen::VectorXd y(n);
  if (a_.rows() != b.size()) return b;
  const int* outer = a_.outerIndexPtr();
  const int* inner = a_.innerIndexPtr();
  const double* val = a_.valuePtr();
  // (D + L) y = b
  for (int i = 0; i < n; ++i) {
    double s = b[i];
    for (int q = outer[i]; q < outer[i + 1]; ++q)
      if (inner[q] < i) s -= val[q] * y[inner[q]];
    y[i] = s * inv_d_[i];
  }
  // (I + D^-1 U) x = y
  for (int i = n - 1; i >= 0; --i) {
    double s = 0.0;
    for (int q = outer[i]; q < outer[i + 1]; ++q)
      if (inner[q] > i) s += val[q] * y[inner[q]];
    y[i] -= s * inv_d_[i];
  }
  return y;
}

namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

// Gauss-Seidel sweep on CSR, forward or backward.
void gauss_seidel(const RowMatrix& a, const Eigen::VectorXd& inv_diag, const Eigen::VectorXd& b,
                  Eigen::VectorXd& x, bool forward) {
  const int n = int(a.rows());
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* val = a.valuePtr();
  for (int t = 0; t < n; ++t) {
    const int i = forward ? t : n - 1 - t;
    double s = b[i];
    for (int q = outer[i]; q < outer[i + 1]; ++q) s -= val[q] * x[inner[q]];
    x[i] += s * inv_diag[i];
  }
}

}  // namespace

bool AggregationMultigrid::reuse_structure(const Matrix& a) const {
  return !levels_.empty() && levels_[0].a.rows() == a.rows() &&
         levels_[0].a.nonZeros() == a.nonZeros();
}

AggregationMultigrid& AggregationMultigrid::compute(const Matrix& a) {
  info_ = Eigen::Success;
  if (reuse_structure(a)) {
    // Same pattern as before (the gas systems keep theirs): keep the aggregates and the
    // prolongations, redo the Galerkin products and the coarse factorisation.
    levels_[0].a = a;
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
      const RowMatrix ap = levels_[l].a * levels_[l].p;
      levels_[l + 1].a = levels_[l].pt * ap;
    }
  } else {
    levels_.clear();
    coarse_.reset();
    Level l0;
    l0.a = a;
    l0.dims = dims_;
    if (std::size_t(dims_[0]) * dims_[1] * dims_[2] != std::size_t(a.rows()))
      l0.dims = {int(a.rows()), 1, 1};
    levels_.push_back(std::move(l0));
    constexpr Eigen::Index coarsest = 400;
    while (levels_.back().a.rows() > coarsest) {
      Level& f = levels_.back();
      std::array<int, 3> cd;
      for (int d = 0; d < 3; ++d) cd[d] = f.dims[d] > 1 ? (f.dims[d] + 1) / 2 : 1;
      const Eigen::Index nc = Eigen::Index(cd[0]) * cd[1] * cd[2];
      if (nc == f.a.rows()) break;
      std::vector<Eigen::Triplet<double, int>> t;
      t.reserve(std::size_t(f.a.rows()));
      for (int k = 0; k < f.dims[2]; ++k)
        for (int j = 0; j < f.dims[1]; ++j)
          for (int i = 0; i < f.dims[0]; ++i) {
            const int row = (k * f.dims[1] + j) * f.dims[0] + i;
            const int ci = f.dims[0] > 1 ? i / 2 : 0, cj = f.dims[1] > 1 ? j / 2 : 0,
                      ck = f.dims[2] > 1 ? k / 2 : 0;
            t.emplace_back(row, (ck * cd[1] + cj) * cd[0] + ci, 1.0);
          }
      f.p.resize(f.a.rows(), nc);
      f.p.setFromTriplets(t.begin(), t.end());
      f.pt = RowMatrix(f.p.transpose());
      Level c;
      const RowMatrix ap = f.a * f.p;
      c.a = f.pt * ap;
      c.dims = cd;
      levels_.push_back(std::move(c));
    }
  }
  for (Level& l : levels_) {
    l.a.makeCompressed();
    l.inv_diag = l.a.diagonal();
    for (Eigen::Index i = 0; i < l.inv_diag.size(); ++i)
      l.inv_diag[i] = l.inv_diag[i] != 0.0 ? 1.0 / l.inv_diag[i] : 0.0;
  }
  Eigen::SparseMatrix<double> ac(levels_.back().a);
  ac.makeCompressed();
  std::vector<int> pattern(ac.outerIndexPtr(), ac.outerIndexPtr() + ac.outerSize() + 1);
  pattern.insert(pattern.end(), ac.innerIndexPtr(), ac.innerIndexPtr() + ac.nonZeros());
  if (!coarse_ || pattern != coarse_pattern_) {
    coarse_ = std::make_unique<Eigen::SparseLU<Eigen::SparseMatrix<double>>>();
    coarse_->analyzePattern(ac);
    coarse_pattern_ = std::move(pattern);
  }
  coarse_->factorize(ac);
  if (coarse_->info() != Eigen::Success) info_ = Eigen::NumericalIssue;
  work_b_.assign(levels_.size(), {});
  work_x_.assign(levels_.size(), {});
  work_r_.assign(levels_.size(), {});
  return *this;
}

void AggregationMultigrid::cycle(std::size_t l, const Eigen::VectorXd& b,
                                 Eigen::VectorXd& x) const {
  const Level& L = levels_[l];
  if (l + 1 == levels_.size()) {
    x = coarse_->solve(b);
    return;
  }
  x.setZero(b.size());
  gauss_seidel(L.a, L.inv_diag, b, x, true);
  Eigen::VectorXd& r = work_r_[l];
  r = b - L.a * x;
  Eigen::VectorXd& bc = work_b_[l + 1];
  bc = L.pt * r;
  Eigen::VectorXd& xc = work_x_[l + 1];
  cycle(l + 1, bc, xc);
  x += L.p * xc;
  gauss_seidel(L.a, L.inv_diag, b, x, false);
}

Eigen::VectorXd AggregationMultigrid::solve(const Eigen::VectorXd& b) const {
  if (levels_.empty()) return b;
  Eigen::VectorXd x;
  cycle(0, b, x);
  return x;
}

}  // namespace vb::gas
