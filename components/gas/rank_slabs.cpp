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

std::array<int, 2> gas_rank_grid(int nx, int nz, int ranks, bool x_cut_allowed) {
  // The halo of the busiest box: two cut faces along each cut axis (one at the ends of the row),
  // each as long as the box's side across it. An x-cut costs more per cell of its face than a
  // z-cut: its window's rows come in one short range per lattice line and PFMG's boxes are narrow
  // along x (bench_gas_ranks on 2 ranks, 100 x 5 x 80 cells, 22 Dec: 27.4-27.6 ms a step in
  // x-slabs against 24.3-24.9 in z-slabs, whose cut face is 100 cells long against 80).
  auto halo = [&](int cx, int cz) {
    const double wide = double((nx + cx - 1) / cx), tall = double((nz + cz - 1) / cz);
    return (cx > 1 ? (cx > 2 ? 2.0 : 1.0) * kXCutWeight * tall : 0.0) + (cz > 1 ? (cz > 2 ? 2.0 : 1.0) * wide : 0.0);
  };
  std::array<int, 2> best{1, 1};
  double best_halo = 0.0;
  const int p = std::max(ranks, 1);
  for (int cx = 1; cx <= (x_cut_allowed ? std::min(p, nx) : 1); ++cx)
    for (int cz = std::min(p / cx, nz); cz >= 1; --cz) {
      const int boxes = cx * cz, best_boxes = best[0] * best[1];
      const double h = halo(cx, cz);
      // More boxes first, then less halo, then fewer columns (the loop's order keeps the first).
      if (boxes > best_boxes || (boxes == best_boxes && h < best_halo)) best = {cx, cz}, best_halo = h;
      break;  // the largest cz for this cx: fewer rows give fewer boxes
    }
  return best;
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

RowSet unite(const RowSet& a, const RowSet& b) {
  std::vector<RowRange> all(a.parts);
  all.insert(all.end(), b.parts.begin(), b.parts.end());
  std::sort(all.begin(), all.end(), [](const RowRange& x, const RowRange& y) { return x.begin < y.begin; });
  RowSet out;
  for (const RowRange& r : all) {
    if (!out.parts.empty() && r.begin <= out.parts.back().end) out.parts.back().end = std::max(out.parts.back().end, r.end);
    else out.add(r.begin, r.end);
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
  std::vector<RowSet> send(owned.size()), recv(owned.size());
  for (std::size_t q = 0; q < owned.size(); ++q) {
    send[q] = intersect(owned[std::size_t(rank)], windows[q]);
    recv[q] = intersect(owned[q], windows[std::size_t(rank)]);
  }
  build_links(send, recv, rank);
}

void WindowExchange::build_links(const std::vector<RowSet>& send_to, const std::vector<RowSet>& recv_from, int rank) {
  links_.clear();
  for (int q = 0; q < int(send_to.size()); ++q) {
    if (q == rank) continue;
    Link l;
    l.rank = q;
    l.send = send_to[std::size_t(q)];
    l.recv = recv_from[std::size_t(q)];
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

// y = A x over the rows of `own` (x's halo current), calling after(r) as each row of y is done (the dot products
// that read it, summed in row order).
template <class After>
void multiply_rows(const SparseMatrix& a, const double* x, double* y, const RowSet& own, After&& after) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* val = a.valuePtr();
  own.for_each([&](std::size_t r) {
    double s = 0.0;
    for (int q = outer[r]; q < outer[r + 1]; ++q) s += val[q] * x[inner[q]];
    y[r] = s;
    after(r);
  });
}

}  // namespace

// Every pass over the rows does all that its values allow: the dot products are summed in the
// loops that write their operands (in row order, each sum as a separate pass over the rows
// would add it, so the bits are those of the unfused recurrences), and the Jacobi diagonal is read at
// the stored diagonal's place. Five passes an iteration instead of nine.
LinearSolveResult bicgstab_rows(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                const RowSet& own, const RowHalo& halo, const GasRanks& ranks,
                                double tolerance, int max_iterations, RowKrylovWork& w, const int* diagonal_slot,
                                const double* initial_residual) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  LinearSolveResult res;
  const Eigen::Index n = b.size();
  if (x.size() != n) x = Eigen::VectorXd::Zero(n);
  // The work vectors only grow: the gas's three lattices share them, each with its row count,
  // and a solve reads only the entries of its rows that it has written.
  for (Eigen::VectorXd* v : {&w.r, &w.r0, &w.p, &w.v, &w.s, &w.t, &w.y, &w.z, &w.inv_diag})
    if (v->size() < n) *v = Eigen::VectorXd::Zero(n);
  double* X = x.data();
  const double* B = b.data();
  double *R = w.r.data(), *R0 = w.r0.data(), *P = w.p.data(), *Vv = w.v.data(), *S = w.s.data(), *T = w.t.data(),
         *Y = w.y.data(), *Z = w.z.data(), *D = w.inv_diag.data();
  double rhs_sq = 0.0;
  {
    // Jacobi: 1 / a_ii (1 where a row has no diagonal), as Eigen's DiagonalPreconditioner.
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* val = a.valuePtr();
    own.for_each([&](std::size_t r) {
      rhs_sq += B[r] * B[r];
      double d = 0.0;
      if (diagonal_slot != nullptr) {
        d = diagonal_slot[r] >= 0 ? val[diagonal_slot[r]] : 0.0;
      } else {
        const int* e = inner + outer[r + 1];
        const int* q = std::lower_bound(inner + outer[r], e, int(r));
        if (q != e && std::size_t(*q) == r) d = val[q - inner];
      }
      D[r] = d != 0.0 ? 1.0 / d : 1.0;
    });
  }
  rhs_sq = ranks.sum(rhs_sq);
  if (rhs_sq == 0.0) {
    own.for_each([&](std::size_t r) { X[r] = 0.0; });
    return res;
  }
  // r = b - A x, and r . r.
  auto residual = [&] {
    halo.exchange(X, ranks);
    double rr = 0.0;
    multiply_rows(a, X, T, own, [&](std::size_t r) {
      R[r] = B[r] - T[r];
      rr += R[r] * R[r];
    });
    return ranks.sum(rr);
  };
  double r0_sq = 0.0;
  if (initial_residual == nullptr) {
    r0_sq = residual();
  } else {
    own.for_each([&](std::size_t r) {
      R[r] = initial_residual[r];
      r0_sq += R[r] * R[r];
    });
    r0_sq = ranks.sum(r0_sq);
  }
  own.for_each([&](std::size_t r) {
    R0[r] = R[r];
    P[r] = 0.0;
    Vv[r] = 0.0;
  });
  double r_sq = r0_sq;
  double rho = 1.0, alpha = 1.0, om = 1.0;
  double r0_r = r0_sq;  // r0 . r of the current r (r0 is r here)
  const double tol2 = tolerance * tolerance * rhs_sq;
  const double eps2 = std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon();
  int it = 0, restarts = 0;
  while (r_sq > tol2 && it < max_iterations) {
    const double rho_old = rho;
    rho = r0_r;
    if (std::fabs(rho) < eps2 * r0_sq) {
      // r has become orthogonal to r0: restart from the true residual.
      rho = r0_sq = residual();
      own.for_each([&](std::size_t r) { R0[r] = R[r]; });
      if (restarts++ == 0) it = 0;
    }
    const double beta = (rho / rho_old) * (alpha / om);
    own.for_each([&](std::size_t r) {
      P[r] = R[r] + beta * (P[r] - om * Vv[r]);
      Y[r] = D[r] * P[r];
    });
    halo.exchange(Y, ranks);
    double r0_v = 0.0;
    multiply_rows(a, Y, Vv, own, [&](std::size_t r) { r0_v += R0[r] * Vv[r]; });
    alpha = rho / ranks.sum(r0_v);
    own.for_each([&](std::size_t r) {
      S[r] = R[r] - alpha * Vv[r];
      Z[r] = D[r] * S[r];
    });
    halo.exchange(Z, ranks);
    // Scalar accumulators (an array's address would keep its sums in memory, a store and a load
    // a row); gathered into one array for the one reduction.
    double tt = 0.0, tsum = 0.0;
    multiply_rows(a, Z, T, own, [&](std::size_t r) {
      tt += T[r] * T[r];
      tsum += T[r] * S[r];
    });
    double ts[2] = {tt, tsum};
    ranks.sum(ts, 2);
    om = ts[0] > 0.0 ? ts[1] / ts[0] : 0.0;
    double rr = 0.0, r0r = 0.0;  // r . r and r0 . r of the new r
    own.for_each([&](std::size_t r) {
      X[r] += alpha * Y[r] + om * Z[r];
      R[r] = S[r] - om * T[r];
      rr += R[r] * R[r];
      r0r += R0[r] * R[r];
    });
    double sums[2] = {rr, r0r};
    ranks.sum(sums, 2);
    r_sq = sums[0];
    r0_r = sums[1];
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
