#pragma once
// The gas over ranks (issue 13): the cell grid is cut into boxes, one per rank, in a grid of
// columns along x by rows along z (solver.decomposition: boxes, as the DEM cuts its box on many
// ranks; z_slabs and x_slabs are its 1 x P and P x 1 grids), and each rank assembles and solves
// the rows of its box. y, the thin depth, is never cut.
//
// The rows of every system (the three momentum lattices and the cells) are numbered box by box
// (the boxes row by row along z, each row's boxes along x), i fastest, then j, then k within a
// box (gas_solver.cpp), so a rank owns one contiguous block of rows in each system. With one
// column (z_slabs) that is the plain i, j, k order. A rank's window (its box and layers of its
// neighbours') is not one block in that numbering: the neighbours' layers come in short ranges.
// So a set of rows is a RowSet, its ranges in ascending order, and the loops, the solvers and the
// exchanges below work on such sets. hypre's Struct interface takes the box as the rank's box;
// its values in box order (i fastest) are the block's rows in order. A periodic image along a cut
// axis would lie on another rank: a cut along x refuses a periodic x (z is never periodic).
//
// What is decomposed and what is not. The assembly of the momentum and pressure-correction
// systems (most of the step's arithmetic) and both linear solves run on each rank's rows only;
// the momentum Krylov products exchange one layer of halo rows with the neighbouring boxes
// (RowHalo), the pressure solve is hypre's over the communicator. The light stages (fluxes,
// divergence, corrections, halo fills, density) run on the rank's window: its box and three cell
// layers of its neighbours' along each cut axis (the corners included), which after each solve
// come from their owners (WindowExchange). The fields are made whole on every rank once per
// step, at its end (gather_rows), so the coupling, the probes and the checkpoints read the gas
// as before.
#include <mpi.h>

#include <array>
#include <cstddef>
#include <vector>

#include "components/gas/linear_solver.hpp"

namespace vb::gas {

// Rows [begin, end) of one system.
struct RowRange {
  std::size_t begin = 0, end = 0;
  std::size_t size() const { return end - begin; }
};

// Rows of one system as ascending, disjoint, non-empty ranges (adjacent ones merged).
struct RowSet {
  std::vector<RowRange> parts;
  RowSet() = default;
  RowSet(std::size_t begin, std::size_t end) { add(begin, end); }
  void add(std::size_t begin, std::size_t end) {
    if (end <= begin) return;
    if (!parts.empty() && parts.back().end == begin) parts.back().end = end;
    else parts.push_back({begin, end});
  }
  std::size_t size() const {
    std::size_t n = 0;
    for (const RowRange& p : parts) n += p.size();
    return n;
  }
  bool empty() const { return parts.empty(); }
  template <class F>
  void for_each(F&& f) const {
    for (const RowRange& p : parts)
      for (std::size_t r = p.begin; r < p.end; ++r) f(r);
  }
};
RowSet intersect(const RowSet& a, const RowSet& b);
RowSet unite(const RowSet& a, const RowSet& b);

// Cells [k0, k1) of part r of P along an axis of n cells: n r / P to n (r + 1) / P.
struct ZSlab {
  int k0 = 0, k1 = 0;
};
ZSlab z_slab(int nz, int rank, int ranks);

// The grid of boxes, [columns along x, rows along z], for `ranks` ranks over nx x nz cells: the
// most boxes (at most one cell wide along each axis, at most `ranks`), and among those the shape
// whose busiest box has the least halo, a cut along x counting kXCutWeight times a cut along z.
// x_cut_allowed false (a periodic x) keeps one column.
constexpr double kXCutWeight = 1.5;
std::array<int, 2> gas_rank_grid(int nx, int nz, int ranks, bool x_cut_allowed);

// The ranks the gas is split over; default-constructed it is one process and every call below is
// local (no MPI call), so one code path serves one and many ranks.
class GasRanks {
 public:
  GasRanks() = default;
  GasRanks(MPI_Comm comm, int rank, int size) : comm_(comm), rank_(rank), size_(size) {}
  bool distributed() const { return size_ > 1; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }

  double max(double v) const;
  double sum(double v) const;
  void sum(double* v, int n) const;  // element-wise over ranks, in place
  // values[owned[r]] of every rank r onto every rank (each rank's own rows are current on entry,
  // the others' are overwritten).
  void gather_rows(double* values, const std::vector<RowSet>& owned) const;

 private:
  MPI_Comm comm_ = MPI_COMM_SELF;
  int rank_ = 0, size_ = 1;
};

// Each rank's window (the rows its light stages read: its own and a few layers of its
// neighbours') made current from their owners: values[owned[q] ∩ windows[me]] from every other
// rank q, values[owned[me] ∩ windows[q]] to it. The overlaps are worked out once (build), from
// the sets every rank holds.
class WindowExchange {
 public:
  void build(const std::vector<RowSet>& owned, const std::vector<RowSet>& windows, int rank);
  // The same from the rows this rank sends to each rank and receives from each (by rank).
  void build_links(const std::vector<RowSet>& send_to, const std::vector<RowSet>& recv_from, int rank);
  void exchange(double* values, const GasRanks& ranks) const;

 private:
  struct Link {
    int rank = 0;
    RowSet send, recv;
  };
  std::vector<Link> links_;
  mutable std::vector<std::vector<double>> send_buf_, recv_buf_;
};

// For a matrix whose rows are shared among the ranks as the sets `owned`, the entries of a
// vector each rank reads from the others in its rows' products. Every rank holds the whole
// pattern, so each works out both what it sends and what it receives without asking.
class RowHalo {
 public:
  void build(const SparseMatrix& a, const std::vector<RowSet>& owned, int rank);
  // Fills this rank's halo entries of x (a vector over all rows) from their owners.
  void exchange(double* x, const GasRanks& ranks) const;
  std::size_t halo_size() const;

 private:
  struct Link {
    int rank = 0;
    std::vector<int> send, recv;  // rows: this rank's read by `rank`; `rank`'s read by this one
  };
  std::vector<Link> links_;
  mutable std::vector<double> send_buf_, recv_buf_;
};

// Work vectors of bicgstab_rows (kept between solves, so a solve allocates nothing; at least as
// long as the largest system solved with them).
struct RowKrylovWork {
  Eigen::VectorXd r, r0, p, v, s, t, y, z, inv_diag;
};

// BiCGSTAB with the diagonal (Jacobi) preconditioner on the rows `own` of a system shared among
// the ranks (van der Vorst 1992; the same recurrences and restart rule as Eigen's BiCGSTAB, so
// one rank gives what Eigen's diagonal-preconditioned solve gives, to round-off). Stops at
// ||b - A x|| <= tolerance ||b|| over all rows. x: the guess on entry in the owned rows, the
// solution on return in the owned rows (the halo rows hold the last exchange). The Jacobi
// preconditioner does not depend on the split, so the iterates on any rank count differ only
// by the order of the dot products' sums.
// diagonal_slot: where each row's diagonal is in a's values (StencilMatrix::diagonal_slots), or
// nullptr to look for it. initial_residual: b - A x of the guess in the owned rows, as a
// compressed-row product sums it (the momentum assembly's), or nullptr to compute it.
LinearSolveResult bicgstab_rows(const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                                const RowSet& own, const RowHalo& halo, const GasRanks& ranks,
                                double tolerance, int max_iterations, RowKrylovWork& w,
                                const int* diagonal_slot = nullptr, const double* initial_residual = nullptr);

}  // namespace vb::gas
