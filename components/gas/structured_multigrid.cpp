#include "components/gas/structured_multigrid.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace vb::gas {

namespace {

// Below this many rows per thread a level runs serially: a parallel region costs more than the
// sweep it would share (and on a loaded machine much more).
constexpr std::size_t kRowsPerThread = 4096;
// Dot products are summed per block of this many rows, then over blocks in order.
constexpr std::size_t kDotBlock = 4096;

int threads_for(std::size_t rows, int requested) {
  const std::size_t most = std::max<std::size_t>(1, rows / kRowsPerThread);
  return int(std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(std::max(1, requested)), most)));
}

// Flat indices of the six neighbours of row r = (i, j, k). A missing neighbour (non-periodic
// edge) is the row itself: its coefficient is zero there, so the sum needs no branch.
struct Neighbours {
  std::size_t n[6];
};
inline Neighbours neighbours(const CellStencil& a, std::size_t r, int i, int j, int k) {
  const int nx = a.dims[0], ny = a.dims[1], nz = a.dims[2];
  const std::size_t sy = std::size_t(nx), sz = std::size_t(nx) * std::size_t(ny);
  Neighbours q;
  q.n[0] = i > 0 ? r - 1 : (a.periodic[0] ? r + std::size_t(nx - 1) : r);
  q.n[1] = i < nx - 1 ? r + 1 : (a.periodic[0] ? r - std::size_t(nx - 1) : r);
  q.n[2] = j > 0 ? r - sy : (a.periodic[1] ? r + std::size_t(ny - 1) * sy : r);
  q.n[3] = j < ny - 1 ? r + sy : (a.periodic[1] ? r - std::size_t(ny - 1) * sy : r);
  q.n[4] = k > 0 ? r - sz : (a.periodic[2] ? r + std::size_t(nz - 1) * sz : r);
  q.n[5] = k < nz - 1 ? r + sz : (a.periodic[2] ? r - std::size_t(nz - 1) * sz : r);
  return q;
}

// Offsets of the y and z neighbours, fixed along a line of constant (j, k); 0 where there is
// none (the coefficient is zero there).
struct LineOffsets {
  std::ptrdiff_t ym, yp, zm, zp;
};
inline LineOffsets line_offsets(const CellStencil& a, int j, int k) {
  const int nx = a.dims[0], ny = a.dims[1], nz = a.dims[2];
  const std::ptrdiff_t sy = nx, sz = std::ptrdiff_t(nx) * ny;
  LineOffsets o;
  o.ym = j > 0 ? -sy : (a.periodic[1] ? (ny - 1) * sy : 0);
  o.yp = j < ny - 1 ? sy : (a.periodic[1] ? -(ny - 1) * sy : 0);
  o.zm = k > 0 ? -sz : (a.periodic[2] ? (nz - 1) * sz : 0);
  o.zp = k < nz - 1 ? sz : (a.periodic[2] ? -(nz - 1) * sz : 0);
  return o;
}

// The Gauss-Seidel update of row r, whose x neighbours are r + xm and r + xp.
inline double relaxed(const CellStencil& a, const double* inv_diag, const double* b, const double* x,
                      std::size_t r, std::ptrdiff_t xm, std::ptrdiff_t xp, const LineOffsets& o) {
  const double s = a.link[0][r] * x[std::ptrdiff_t(r) + xm] + a.link[1][r] * x[std::ptrdiff_t(r) + xp] +
                   a.link[2][r] * x[std::ptrdiff_t(r) + o.ym] + a.link[3][r] * x[std::ptrdiff_t(r) + o.yp] +
                   a.link[4][r] * x[std::ptrdiff_t(r) + o.zm] + a.link[5][r] * x[std::ptrdiff_t(r) + o.zp];
  return (b[r] - s) * inv_diag[r];
}

inline double off_diagonal(const CellStencil& a, std::size_t r, const Neighbours& q,
                           const double* x) {
  return a.link[0][r] * x[q.n[0]] + a.link[1][r] * x[q.n[1]] + a.link[2][r] * x[q.n[2]] +
         a.link[3][r] * x[q.n[3]] + a.link[4][r] * x[q.n[4]] + a.link[5][r] * x[q.n[5]];
}

// The row's coefficients with self links (periodic axes of one cell) folded into the diagonal.
void fold_self_links(CellStencil& a) {
  for (int d = 0; d < 3; ++d) {
    if (!(a.periodic[d] && a.dims[d] == 1)) continue;
    for (std::size_t r = 0; r < a.rows(); ++r) {
      a.diag[r] += a.link[2 * d][r] + a.link[2 * d + 1][r];
      a.link[2 * d][r] = a.link[2 * d + 1][r] = 0.0;
    }
  }
}

}  // namespace

void stencil_multiply(const CellStencil& a, const std::vector<double>& x, std::vector<double>& y,
                      int threads) {
  y.resize(a.rows());
  const int nx = a.dims[0], ny = a.dims[1], nz = a.dims[2];
  const int nt = threads_for(a.rows(), threads);
  const double* xp = x.data();
  const std::ptrdiff_t first_xm = a.periodic[0] ? nx - 1 : 0, last_xp = a.periodic[0] ? -(nx - 1) : 0;
  auto row = [&](std::size_t r, std::ptrdiff_t xm, std::ptrdiff_t xq, const LineOffsets& o) {
    const std::ptrdiff_t q = std::ptrdiff_t(r);
    return a.diag[r] * xp[r] + (a.link[0][r] * xp[q + xm] + a.link[1][r] * xp[q + xq] + a.link[2][r] * xp[q + o.ym] +
                                a.link[3][r] * xp[q + o.yp] + a.link[4][r] * xp[q + o.zm] + a.link[5][r] * xp[q + o.zp]);
  };
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const LineOffsets o = line_offsets(a, j, k);
      const std::size_t line = (std::size_t(k) * std::size_t(ny) + std::size_t(j)) * std::size_t(nx);
      if (nx == 1) {
        y[line] = row(line, 0, 0, o);
        continue;
      }
      y[line] = row(line, first_xm, 1, o);
      for (int i = 1; i < nx - 1; ++i) y[line + std::size_t(i)] = row(line + std::size_t(i), -1, 1, o);
      y[line + std::size_t(nx - 1)] = row(line + std::size_t(nx - 1), -1, last_xp, o);
    }
}

void StructuredMultigrid::setup(const CellStencil& fine) {
  // The levels of the last set-up keep their storage: the gas solves one pattern many times,
  // and fresh vectors every solve cost page faults and zeroing (the values are all rewritten).
  // Enough levels are reserved that the references below stay valid.
  levels_.reserve(64);
  if (levels_.empty()) levels_.emplace_back();
  levels_[0].a = fine;
  fold_self_links(levels_[0].a);
  std::size_t l = 0;
  while (true) {
    Level& lv = levels_[l];
    const CellStencil& a = lv.a;
    lv.inv_diag.resize(a.rows());
    for (std::size_t r = 0; r < a.rows(); ++r) lv.inv_diag[r] = 1.0 / a.diag[r];
    lv.colourable = true;
    for (int d = 0; d < 3; ++d)
      if (a.periodic[d] && a.dims[d] > 1 && a.dims[d] % 2 == 1) lv.colourable = false;
    lv.x.assign(a.rows(), 0.0);
    lv.b.assign(a.rows(), 0.0);
    lv.r.assign(a.rows(), 0.0);
    std::array<int, 3> nc{};
    bool coarsens = false;
    for (int d = 0; d < 3; ++d) {
      lv.factor[d] = a.dims[d] > 1 ? 2 : 1;
      nc[d] = (a.dims[d] + lv.factor[d] - 1) / lv.factor[d];
      coarsens = coarsens || lv.factor[d] > 1;
    }
    if (a.rows() <= o_.coarsest_rows || !coarsens || l + 1 >= levels_.capacity()) break;
    // Galerkin product with piecewise-constant transfer, in the order of the fine rows.
    if (l + 1 == levels_.size()) levels_.emplace_back();
    Level& next = levels_[l + 1];
    next.a.resize(nc, a.periodic);
    const std::array<int, 3> f = lv.factor;
    std::size_t r = 0;
    for (int k = 0; k < a.dims[2]; ++k)
      for (int j = 0; j < a.dims[1]; ++j)
        for (int i = 0; i < a.dims[0]; ++i, ++r) {
          const int ci[3] = {i / f[0], j / f[1], k / f[2]};
          const std::size_t I =
              (std::size_t(ci[2]) * std::size_t(nc[1]) + std::size_t(ci[1])) * std::size_t(nc[0]) +
              std::size_t(ci[0]);
          next.a.diag[I] += a.diag[r];
          next.a.rhs[I] = 0.0;
          for (int l = 0; l < 6; ++l) {
            const double w = a.link[l][r];
            if (w == 0.0) continue;
            const int d = l / 2;
            int n[3] = {i, j, k};
            n[d] += (l % 2) ? 1 : -1;
            n[d] = (n[d] + a.dims[d]) % a.dims[d];  // only periodic axes have links at an edge
            const int cn[3] = {n[0] / f[0], n[1] / f[1], n[2] / f[2]};
            if (cn[0] == ci[0] && cn[1] == ci[1] && cn[2] == ci[2]) next.a.diag[I] += w;
            else next.a.link[l][I] += w;
          }
        }
    fold_self_links(next.a);
    ++l;
  }
  levels_.resize(l + 1);
  // Exact solve on the coarsest level.
  const CellStencil& c = levels_.back().a;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(Eigen::Index(c.rows()), Eigen::Index(c.rows()));
  std::size_t r = 0;
  for (int k = 0; k < c.dims[2]; ++k)
    for (int j = 0; j < c.dims[1]; ++j)
      for (int i = 0; i < c.dims[0]; ++i, ++r) {
        dense(Eigen::Index(r), Eigen::Index(r)) += c.diag[r];
        for (int l = 0; l < 6; ++l) {
          const long n = c.neighbour(i, j, k, l);
          if (n >= 0) dense(Eigen::Index(r), Eigen::Index(n)) += c.link[l][r];
        }
      }
  coarse_.compute(dense);
}

void StructuredMultigrid::smooth(const Level& lv, std::vector<double>& x, const std::vector<double>& b,
                                 int sweeps, bool reverse) const {
  const CellStencil& a = lv.a;
  const int nx = a.dims[0], ny = a.dims[1], nz = a.dims[2];
  double* xp = x.data();
  if (!lv.colourable) {
    for (int s = 0; s < sweeps; ++s) {
      std::size_t r = 0;
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i, ++r) {
            const Neighbours q = neighbours(a, r, i, j, k);
            xp[r] = (b[r] - off_diagonal(a, r, q, xp)) * lv.inv_diag[r];
          }
    }
    return;
  }
  const int nt = threads_for(a.rows(), o_.threads);
  const double* id = lv.inv_diag.data();
  const double* bp = b.data();
  // x neighbours of the first and last cell of a line (periodic wrap, or none).
  const std::ptrdiff_t first_xm = a.periodic[0] ? nx - 1 : 0, last_xp = a.periodic[0] ? -(nx - 1) : 0;
  for (int s = 0; s < sweeps; ++s)
    for (int c = 0; c < 2; ++c) {
      const int colour = reverse ? 1 - c : c;
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
          const LineOffsets o = line_offsets(a, j, k);
          const int i0 = (colour + j + k) & 1;
          const std::size_t line = (std::size_t(k) * std::size_t(ny) + std::size_t(j)) * std::size_t(nx);
          if (nx == 1) {
            if (i0 == 0) xp[line] = relaxed(a, id, bp, xp, line, 0, 0, o);
            continue;
          }
          int i = i0;
          if (i == 0) {
            xp[line] = relaxed(a, id, bp, xp, line, first_xm, 1, o);
            i += 2;
          }
          for (; i < nx - 1; i += 2) xp[line + std::size_t(i)] = relaxed(a, id, bp, xp, line + std::size_t(i), -1, 1, o);
          if (i == nx - 1) xp[line + std::size_t(i)] = relaxed(a, id, bp, xp, line + std::size_t(i), -1, last_xp, o);
        }
    }
}

void StructuredMultigrid::residual(const Level& lv, const std::vector<double>& x,
                                   const std::vector<double>& b, std::vector<double>& r) const {
  stencil_multiply(lv.a, x, r, o_.threads);
  for (std::size_t q = 0; q < r.size(); ++q) r[q] = b[q] - r[q];
}

void StructuredMultigrid::cycle(std::size_t l, const std::vector<double>& b, std::vector<double>& x) const {
  const Level& lv = levels_[l];
  if (l + 1 == levels_.size()) {
    const Eigen::Map<const Eigen::VectorXd> bv(b.data(), Eigen::Index(b.size()));
    Eigen::Map<Eigen::VectorXd>(x.data(), Eigen::Index(x.size())) = coarse_.solve(bv);
    return;
  }
  std::fill(x.begin(), x.end(), 0.0);
  smooth(lv, x, b, o_.pre_sweeps, false);
  residual(lv, x, b, lv.r);
  const Level& cv = levels_[l + 1];
  std::fill(cv.b.begin(), cv.b.end(), 0.0);
  const CellStencil& a = lv.a;
  const std::array<int, 3> f = lv.factor;
  const std::array<int, 3> nc = cv.a.dims;
  std::size_t r = 0;
  for (int k = 0; k < a.dims[2]; ++k)
    for (int j = 0; j < a.dims[1]; ++j) {
      const std::size_t row = (std::size_t(k / f[2]) * std::size_t(nc[1]) + std::size_t(j / f[1])) *
                              std::size_t(nc[0]);
      for (int i = 0; i < a.dims[0]; ++i, ++r) cv.b[row + std::size_t(i / f[0])] += lv.r[r];
    }
  cycle(l + 1, cv.b, cv.x);
  r = 0;
  const double scale = o_.correction_scale;
  for (int k = 0; k < a.dims[2]; ++k)
    for (int j = 0; j < a.dims[1]; ++j) {
      const std::size_t row = (std::size_t(k / f[2]) * std::size_t(nc[1]) + std::size_t(j / f[1])) *
                              std::size_t(nc[0]);
      for (int i = 0; i < a.dims[0]; ++i, ++r) x[r] += scale * cv.x[row + std::size_t(i / f[0])];
    }
  // The reverse colour order after the correction keeps the cycle symmetric for symmetric A.
  smooth(lv, x, b, o_.post_sweeps, true);
}

void StructuredMultigrid::apply(const std::vector<double>& r, std::vector<double>& z) const {
  // The finest level works on r and z themselves (a copy of each per cycle saved).
  z.resize(r.size());
  cycle(0, r, z);
}

StructuredMultigridSolver::StructuredMultigridSolver(const PressureSolverSettings& s,
                                                     std::array<int, 3>, std::array<bool, 3>)
    : s_(s) {
  StructuredMultigrid::Options o;
  o.threads = s.threads;
  o.correction_scale = s.multigrid_correction_scale;
  mg_ = StructuredMultigrid(o);
}

namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& part,
           int threads) {
  const std::size_t n = a.size();
  const std::size_t blocks = (n + kDotBlock - 1) / kDotBlock;
  part.assign(blocks, 0.0);
  const int nt = threads_for(n, threads);
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1)
  for (std::size_t q = 0; q < blocks; ++q) {
    const std::size_t e = std::min(n, (q + 1) * kDotBlock);
    double s = 0.0;
    for (std::size_t i = q * kDotBlock; i < e; ++i) s += a[i] * b[i];
    part[q] = s;
  }
  double s = 0.0;
  for (double v : part) s += v;
  return s;
}

}  // namespace

LinearSolveResult StructuredMultigridSolver::solve(const CellStencil& a, std::vector<double>& x) {
  LinearSolveResult res;
  const std::size_t n = a.rows();
  if (x.size() != n) x.assign(n, 0.0);
  std::vector<double> part;
  const int th = s_.threads;
  const double bnorm = std::sqrt(dot(a.rhs, a.rhs, part, th));
  if (bnorm == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    return res;
  }
  auto t0 = std::chrono::steady_clock::now();
  mg_.setup(a);
  auto t1 = std::chrono::steady_clock::now();
  res.setup_s = std::chrono::duration<double>(t1 - t0).count();
  res.preconditioner_rebuilt = true;

  stencil_multiply(a, x, r_, th);
  for (std::size_t q = 0; q < n; ++q) r_[q] = a.rhs[q] - r_[q];
  r0_ = r_;
  p_.assign(n, 0.0);
  v_.assign(n, 0.0);
  s_vec_.assign(n, 0.0);
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  double rnorm = std::sqrt(dot(r_, r_, part, th));
  const double target = s_.tolerance * bnorm;
  int it = 0;
  while (rnorm > target && it < s_.max_iterations) {
    const double rho_new = dot(r0_, r_, part, th);
    if (rho_new == 0.0 || !std::isfinite(rho_new)) break;
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    for (std::size_t q = 0; q < n; ++q) p_[q] = r_[q] + beta * (p_[q] - omega * v_[q]);
    mg_.apply(p_, y_);
    stencil_multiply(a, y_, v_, th);
    alpha = rho / dot(r0_, v_, part, th);
    for (std::size_t q = 0; q < n; ++q) s_vec_[q] = r_[q] - alpha * v_[q];
    ++it;
    const double snorm = std::sqrt(dot(s_vec_, s_vec_, part, th));
    if (snorm <= target) {
      for (std::size_t q = 0; q < n; ++q) x[q] += alpha * y_[q];
      r_.swap(s_vec_);
      rnorm = snorm;
      break;
    }
    mg_.apply(s_vec_, z_);
    stencil_multiply(a, z_, t_, th);
    const double tt = dot(t_, t_, part, th);
    omega = tt > 0.0 ? dot(t_, s_vec_, part, th) / tt : 0.0;
    for (std::size_t q = 0; q < n; ++q) {
      x[q] += alpha * y_[q] + omega * z_[q];
      r_[q] = s_vec_[q] - omega * t_[q];
    }
    rnorm = std::sqrt(dot(r_, r_, part, th));
    if (omega == 0.0) break;
  }
  res.iterate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  res.iterations = it;
  res.relative_residual = rnorm / bnorm;
  bool finite = std::isfinite(rnorm);
  res.converged = finite && rnorm <= target;
  return res;
}

}  // namespace vb::gas
