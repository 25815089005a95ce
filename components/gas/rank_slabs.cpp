#include "components/gas/rank_slabs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace vb::gas {

ZSlab z_slab(int nz, int rank, int ranks) {
  const long n = nz, r = rank, p = std::max(ranks, 1);
  return {int(n * r / p), int(n * (r + 1) / p)};
}

double GasRanks::max(double v) const {
  if (!distributed()) return v;
  double out = v;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return out;
}

double GasRanks::sum(double v) const {
  if (!distributed()) return v;
  double out = v;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return out;
}

void GasRanks::sum(double* v, int n) const {
  if (!distributed()) return;
  MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, comm_);
}

void GasRanks::gather_rows(double* values, const std::vector<RowRange>& ranges) const {
  if (!distributed()) return;
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    counts[std::size_t(r)] = int(ranges[std::size_t(r)].size());
    displs[std::size_t(r)] = int(ranges[std::size_t(r)].begin);
  }
  MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values, counts.data(), displs.data(), MPI_DOUBLE, comm_);
}

void GasRanks::exchange_windows(double* values, const std::vector<RowRange>& owned,
                                const std::vector<RowRange>& windows) const {
  if (!distributed()) return;
  auto overlap = [](RowRange a, RowRange b) {
    RowRange o{std::max(a.begin, b.begin), std::min(a.end, b.end)};
    return o.end > o.begin ? o : RowRange{0, 0};
  };
  const RowRange mine = owned[std::size_t(rank_)], seen = windows[std::size_t(rank_)];
  std::vector<MPI_Request> req;
  req.reserve(2 * std::size_t(size_));
  for (int q = 0; q < size_; ++q) {
    if (q == rank_) continue;
    const RowRange in = overlap(owned[std::size_t(q)], seen);
    if (in.size() == 0) continue;
    req.emplace_back();
    MPI_Irecv(values + in.begin, int(in.size()), MPI_DOUBLE, q, 719, comm_, &req.back());
  }
  for (int q = 0; q < size_; ++q) {
    if (q == rank_) continue;
    const RowRange out = overlap(mine, windows[std::size_t(q)]);
    if (out.size() == 0) continue;
    req.emplace_back();
    MPI_Isend(values + out.begin, int(out.size()), MPI_DOUBLE, q, 719, comm_, &req.back());
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
}

void RowHalo::build(const SparseMatrix& a, const std::vector<RowRange>& ranges, int rank) {
  links_.clear();
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  auto owner = [&](int col) {
    for (std::size_t r = 0; r < ranges.size(); ++r)
      if (std::size_t(col) >= ranges[r].begin && std::size_t(col) < ranges[r].end) return int(r);
    return -1;
  };
  // The rows of `from` that the rows of `to` read, ascending and once each.
  auto reads = [&](int to, int from) {
    std::vector<int> cols;
    const RowRange& rows = ranges[std::size_t(to)];
    for (std::size_t row = rows.begin; row < rows.end; ++row)
      for (int q = outer[row]; q < outer[row + 1]; ++q)
        if (owner(inner[q]) == from) cols.push_back(inner[q]);
    std::sort(cols.begin(), cols.end());
    cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
    return cols;
  };
  for (int other = 0; other < int(ranges.size()); ++other) {
    if (other == rank) continue;
    Link l;
    l.rank = other;
    l.send = reads(other, rank);
    l.recv = reads(rank, other);
    if (!l.send.empty() || !l.recv.empty()) links_.push_back(std::move(l));
  }
}

std::size_t RowHalo::halo_size() const {
  std::size_t n = 0;
  for (const Link& l : links_) n += l.recv.size();
  return n;
}

void RowHalo::exchange(double* x, const GasRanks& ranks) const {
  if (!ranks.distributed() || links_.empty()) return;
  std::size_t ns = 0, nr = 0;
  for (const Link& l : links_) ns += l.send.size(), nr += l.recv.size();
  send_buf_.resize(ns);
  recv_buf_.resize(nr);
  std::vector<MPI_Request> req;
  req.reserve(2 * links_.size());
  std::size_t so = 0, ro = 0;
  for (const Link& l : links_) {
    if (!l.recv.empty()) {
      req.emplace_back();
      MPI_Irecv(recv_buf_.data() + ro, int(l.recv.size()), MPI_DOUBLE, l.rank, 717, ranks.comm(), &req.back());
      ro += l.recv.size();
    }
  }
  for (const Link& l : links_) {
    if (l.send.empty()) continue;
    double* buf = send_buf_.data() + so;
    for (std::size_t k = 0; k < l.send.size(); ++k) buf[k] = x[l.send[k]];
    req.emplace_back();
    MPI_Isend(buf, int(l.send.size()), MPI_DOUBLE, l.rank, 717, ranks.comm(), &req.back());
    so += l.send.size();
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
  ro = 0;
  for (const Link& l : links_) {
    for (std::size_t k = 0; k < l.recv.size(); ++k) x[l.recv[k]] = recv_buf_[ro + k];
    ro += l.recv.size();
  }
}

namespace {

// y[own] = A x over the owned rows (x's halo current).
void multiply_rows(const SparseMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y, RowRange own) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* val = a.valuePtr();
  const double* xv = x.data();
  for (std::size_t r = own.begin; r < own.end; ++r) {
    double s = 0.0;
    for (int q = outer[r]; q < outer[r + 1]; ++q) s += val[q] * xv[inner[q]];
    y[Eigen::Index(r)] = s;
  }
}

double dot_rows(const Eigen::VectorXd& u, const Eigen::VectorXd& v, RowRange own) {
  double s = 0.0;
  for (std::size_t r = own.begin; r < own.end; ++r) s += u[Eigen::Index(r)] * v[Eigen::Index(r)];
  return s;
}

}  // namespace

LinearSolveResult bicgstab_rows(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                RowRange own, const RowHalo& halo, const GasRanks& ranks,
                                double tolerance, int max_iterations, RowKrylovWork& w) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  LinearSolveResult res;
  const Eigen::Index n = b.size();
  if (x.size() != n) x = Eigen::VectorXd::Zero(n);
  for (Eigen::VectorXd* v : {&w.r, &w.r0, &w.p, &w.v, &w.s, &w.t, &w.y, &w.z, &w.inv_diag})
    if (v->size() != n) *v = Eigen::VectorXd::Zero(n);
  const double rhs_sq = ranks.sum(dot_rows(b, b, own));
  if (rhs_sq == 0.0) {
    for (std::size_t r = own.begin; r < own.end; ++r) x[Eigen::Index(r)] = 0.0;
    return res;
  }
  // Jacobi: 1 / a_ii (1 where a row has no diagonal), as Eigen's DiagonalPreconditioner.
  {
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* val = a.valuePtr();
    for (std::size_t r = own.begin; r < own.end; ++r) {
      double d = 0.0;
      for (int q = outer[r]; q < outer[r + 1]; ++q)
        if (std::size_t(inner[q]) == r) d = val[q];
      w.inv_diag[Eigen::Index(r)] = d != 0.0 ? 1.0 / d : 1.0;
    }
  }
  auto residual = [&] {  // r = b - A x
    halo.exchange(x.data(), ranks);
    multiply_rows(a, x, w.t, own);
    for (std::size_t r = own.begin; r < own.end; ++r) {
      const Eigen::Index i = Eigen::Index(r);
      w.r[i] = b[i] - w.t[i];
    }
  };
  residual();
  for (std::size_t r = own.begin; r < own.end; ++r) {
    const Eigen::Index i = Eigen::Index(r);
    w.r0[i] = w.r[i];
    w.p[i] = 0.0;
    w.v[i] = 0.0;
  }
  double r0_sq = ranks.sum(dot_rows(w.r0, w.r0, own));
  double r_sq = r0_sq;
  double rho = 1.0, alpha = 1.0, om = 1.0;
  const double tol2 = tolerance * tolerance * rhs_sq;
  const double eps2 = std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon();
  int it = 0, restarts = 0;
  while (r_sq > tol2 && it < max_iterations) {
    const double rho_old = rho;
    rho = ranks.sum(dot_rows(w.r0, w.r, own));
    if (std::fabs(rho) < eps2 * r0_sq) {
      // r has become orthogonal to r0: restart from the true residual.
      residual();
      for (std::size_t r = own.begin; r < own.end; ++r) w.r0[Eigen::Index(r)] = w.r[Eigen::Index(r)];
      rho = r0_sq = ranks.sum(dot_rows(w.r, w.r, own));
      if (restarts++ == 0) it = 0;
    }
    const double beta = (rho / rho_old) * (alpha / om);
    for (std::size_t r = own.begin; r < own.end; ++r) {
      const Eigen::Index i = Eigen::Index(r);
      w.p[i] = w.r[i] + beta * (w.p[i] - om * w.v[i]);
      w.y[i] = w.inv_diag[i] * w.p[i];
    }
    halo.exchange(w.y.data(), ranks);
    multiply_rows(a, w.y, w.v, own);
    alpha = rho / ranks.sum(dot_rows(w.r0, w.v, own));
    for (std::size_t r = own.begin; r < own.end; ++r) {
      const Eigen::Index i = Eigen::Index(r);
      w.s[i] = w.r[i] - alpha * w.v[i];
      w.z[i] = w.inv_diag[i] * w.s[i];
    }
    halo.exchange(w.z.data(), ranks);
    multiply_rows(a, w.z, w.t, own);
    double ts[2] = {dot_rows(w.t, w.t, own), dot_rows(w.t, w.s, own)};
    ranks.sum(ts, 2);
    om = ts[0] > 0.0 ? ts[1] / ts[0] : 0.0;
    double rr = 0.0;
    for (std::size_t r = own.begin; r < own.end; ++r) {
      const Eigen::Index i = Eigen::Index(r);
      x[i] += alpha * w.y[i] + om * w.z[i];
      w.r[i] = w.s[i] - om * w.t[i];
      rr += w.r[i] * w.r[i];
    }
    r_sq = ranks.sum(rr);
    ++it;
  }
  res.iterations = it;
  res.relative_residual = std::sqrt(r_sq / rhs_sq);
  bool finite = std::isfinite(r_sq);
  res.converged = finite && r_sq <= tol2;
  res.iterate_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace vb::gas
