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

RowSet intersect(const RowSet& a, const RowSet& b) {
  RowSet out;
  std::size_t i = 0, j = 0;
  while (i < a.parts.size() && j < b.parts.size()) {
    const RowRange x = a.parts[i], y = b.parts[j];
    out.add(std::max(x.begin, y.begin), std::min(x.end, y.end));
    (x.end < y.end ? i : j) += 1;
  }
  return out;
}

void GasRanks::gather_rows(double* values, const std::vector<RowSet>& owned) const {
  if (!distributed()) return;
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    counts[std::size_t(r)] = int(owned[std::size_t(r)].size());
    displs[std::size_t(r)] = total;
    total += counts[std::size_t(r)];
  }
  // A rank's rows packed in ascending order, every rank's one after the other.
  std::vector<double> mine, all(static_cast<std::size_t>(total));
  mine.reserve(std::size_t(counts[std::size_t(rank_)]));
  owned[std::size_t(rank_)].for_each([&](std::size_t q) { mine.push_back(values[q]); });
  MPI_Allgatherv(mine.data(), int(mine.size()), MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 comm_);
  for (int r = 0; r < size_; ++r) {
    const double* v = all.data() + displs[std::size_t(r)];
    owned[std::size_t(r)].for_each([&](std::size_t q) { values[q] = *v++; });
  }
}

void WindowExchange::build(const std::vector<RowSet>& owned, const std::vector<RowSet>& windows, int rank) {
  links_.clear();
  for (int q = 0; q < int(owned.size()); ++q) {
    if (q == rank) continue;
    Link l;
    l.rank = q;
    l.send = intersect(owned[std::size_t(rank)], windows[std::size_t(q)]);
    l.recv = intersect(owned[std::size_t(q)], windows[std::size_t(rank)]);
    if (!l.send.empty() || !l.recv.empty()) links_.push_back(std::move(l));
  }
  send_buf_.assign(links_.size(), {});
  recv_buf_.assign(links_.size(), {});
}

void WindowExchange::exchange(double* values, const GasRanks& ranks) const {
  if (!ranks.distributed() || links_.empty()) return;
  std::vector<MPI_Request> req;
  req.reserve(2 * links_.size());
  for (std::size_t n = 0; n < links_.size(); ++n) {
    const Link& l = links_[n];
    if (l.recv.empty()) continue;
    recv_buf_[n].resize(l.recv.size());
    req.emplace_back();
    MPI_Irecv(recv_buf_[n].data(), int(recv_buf_[n].size()), MPI_DOUBLE, l.rank, 719, ranks.comm(), &req.back());
  }
  for (std::size_t n = 0; n < links_.size(); ++n) {
    const Link& l = links_[n];
    if (l.send.empty()) continue;
    std::vector<double>& b = send_buf_[n];
    b.clear();
    l.send.for_each([&](std::size_t q) { b.push_back(values[q]); });
    req.emplace_back();
    MPI_Isend(b.data(), int(b.size()), MPI_DOUBLE, l.rank, 719, ranks.comm(), &req.back());
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
  for (std::size_t n = 0; n < links_.size(); ++n) {
    const double* v = recv_buf_[n].data();
    links_[n].recv.for_each([&](std::size_t q) { values[q] = *v++; });
  }
}

void RowHalo::build(const SparseMatrix& a, const std::vector<RowSet>& owned, int rank) {
  links_.clear();
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  std::vector<int> owner(std::size_t(a.rows()), -1);
  for (std::size_t r = 0; r < owned.size(); ++r) owned[r].for_each([&](std::size_t q) { owner[q] = int(r); });
  // The rows of `from` that the rows of `to` read, ascending and once each.
  auto reads = [&](int to, int from) {
    std::vector<int> cols;
    owned[std::size_t(to)].for_each([&](std::size_t row) {
      for (int q = outer[row]; q < outer[row + 1]; ++q)
        if (owner[std::size_t(inner[q])] == from) cols.push_back(inner[q]);
    });
    std::sort(cols.begin(), cols.end());
    cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
    return cols;
  };
  for (int other = 0; other < int(owned.size()); ++other) {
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
void multiply_rows(const SparseMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y, const RowSet& own) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* val = a.valuePtr();
  const double* xv = x.data();
  own.for_each([&](std::size_t r) {
    double s = 0.0;
    for (int q = outer[r]; q < outer[r + 1]; ++q) s += val[q] * xv[inner[q]];
    y[Eigen::Index(r)] = s;
  });
}

double dot_rows(const Eigen::VectorXd& u, const Eigen::VectorXd& v, const RowSet& own) {
  double s = 0.0;
  own.for_each([&](std::size_t r) { s += u[Eigen::Index(r)] * v[Eigen::Index(r)]; });
  return s;
}

}  // namespace

LinearSolveResult bicgstab_rows(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                const RowSet& own, const RowHalo& halo, const GasRanks& ranks,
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
    own.for_each([&](std::size_t r) { x[Eigen::Index(r)] = 0.0; });
    return res;
  }
  // Jacobi: 1 / a_ii (1 where a row has no diagonal), as Eigen's DiagonalPreconditioner.
  {
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* val = a.valuePtr();
    own.for_each([&](std::size_t r) {
      double d = 0.0;
      for (int q = outer[r]; q < outer[r + 1]; ++q)
        if (std::size_t(inner[q]) == r) d = val[q];
      w.inv_diag[Eigen::Index(r)] = d != 0.0 ? 1.0 / d : 1.0;
    });
  }
  auto residual = [&] {  // r = b - A x
    halo.exchange(x.data(), ranks);
    multiply_rows(a, x, w.t, own);
    own.for_each([&](std::size_t r) {
      const Eigen::Index i = Eigen::Index(r);
      w.r[i] = b[i] - w.t[i];
    });
  };
  residual();
  own.for_each([&](std::size_t r) {
    const Eigen::Index i = Eigen::Index(r);
    w.r0[i] = w.r[i];
    w.p[i] = 0.0;
    w.v[i] = 0.0;
  });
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
      own.for_each([&](std::size_t r) { w.r0[Eigen::Index(r)] = w.r[Eigen::Index(r)]; });
      rho = r0_sq = ranks.sum(dot_rows(w.r, w.r, own));
      if (restarts++ == 0) it = 0;
    }
    const double beta = (rho / rho_old) * (alpha / om);
    own.for_each([&](std::size_t r) {
      const Eigen::Index i = Eigen::Index(r);
      w.p[i] = w.r[i] + beta * (w.p[i] - om * w.v[i]);
      w.y[i] = w.inv_diag[i] * w.p[i];
    });
    halo.exchange(w.y.data(), ranks);
    multiply_rows(a, w.y, w.v, own);
    alpha = rho / ranks.sum(dot_rows(w.r0, w.v, own));
    own.for_each([&](std::size_t r) {
      const Eigen::Index i = Eigen::Index(r);
      w.s[i] = w.r[i] - alpha * w.v[i];
      w.z[i] = w.inv_diag[i] * w.s[i];
    });
    halo.exchange(w.z.data(), ranks);
    multiply_rows(a, w.z, w.t, own);
    double ts[2] = {dot_rows(w.t, w.t, own), dot_rows(w.t, w.s, own)};
    ranks.sum(ts, 2);
    om = ts[0] > 0.0 ? ts[1] / ts[0] : 0.0;
    double rr = 0.0;
    own.for_each([&](std::size_t r) {
      const Eigen::Index i = Eigen::Index(r);
      x[i] += alpha * w.y[i] + om * w.z[i];
      w.r[i] = w.s[i] - om * w.t[i];
      rr += w.r[i] * w.r[i];
    });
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
