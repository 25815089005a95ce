#pragma once
// Slabs along x for one run over many ranks (issue 13). Rank r owns the free particles whose
// centre lies in [cut[r], cut[r+1]) (the outer cuts are infinite), holds ghost copies of those
// of other ranks within one cutoff of its slab, and every prescribed particle. The cuts follow
// the particles (equal counts), since a bed fills only part of its box: cutting the box itself
// leaves ranks idle.
//
// Pure functions of their arguments: every rank computes the same cuts from the same global
// counts, so no rank needs to be told where the others' slabs are.
#include <cstdint>
#include <vector>

namespace vb::dem {

class SlabCuts {
 public:
  SlabCuts() = default;
  // `interior` are the ranks - 1 inner cuts, non-decreasing.
  explicit SlabCuts(std::vector<double> interior);
  int ranks() const { return int(cut_.size()) + 1; }
  // The rank whose slab holds x (a slab is closed below, open above).
  int owner_of(double x) const;
  // The lower and upper edges of rank r's slab (-inf / +inf at the ends).
  double lo(int r) const;
  double hi(int r) const;
  // Appends the ranks other than `self` whose slab, widened by `reach` on both sides, holds x:
  // where a particle of `self` at x must be a ghost.
  void ranks_within(double x, double reach, int self, std::vector<int>& out) const;
  const std::vector<double>& interior() const { return cut_; }

 private:
  std::vector<double> cut_;
};

// A histogram of the free particles' x over [x_lo, x_hi] in `bins` equal bins (the ends take
// what lies beyond). Counts are integers, so the ranks' histograms add exactly.
std::vector<std::int64_t> x_histogram(const std::vector<double>& x, double x_lo, double x_hi, int bins);

// Cuts that give each of `ranks` slabs about the same count: cut k at the first bin edge where
// the cumulative count reaches k N / ranks (bins as for x_histogram).
SlabCuts balanced_cuts(const std::vector<std::int64_t>& histogram, double x_lo, double x_hi, int ranks);

// True when the busiest rank holds more than (1 + tolerance) x the mean: the cuts are moved.
bool imbalanced(const std::vector<std::int64_t>& counts_per_rank, double tolerance = 0.10);

// A grid of subdomains: columns along x (SlabCuts), each cut along z into rows of its own, rank
// = column x rows + row. One row is the slabs above. Cutting z as well pays when slabs grow
// thinner than a few cutoffs: a slab's ghosts come from two faces of the box's whole height, a
// box's from four shorter ones.
class RankGrid {
 public:
  RankGrid() = default;
  RankGrid(SlabCuts columns, std::vector<SlabCuts> rows);
  int ranks() const { return columns_.ranks() * rows_per_column(); }
  int columns() const { return columns_.ranks(); }
  int rows_per_column() const { return rows_.empty() ? 1 : rows_.front().ranks(); }
  int owner_of(double x, double z) const;
  // The ranks other than `self` whose box, widened by `reach` on every side, holds (x, z).
  void ranks_within(double x, double z, double reach, int self, std::vector<int>& out) const;
  const SlabCuts& column_cuts() const { return columns_; }
  const SlabCuts& row_cuts(int column) const { return rows_[std::size_t(column)]; }

 private:
  SlabCuts columns_;
  std::vector<SlabCuts> rows_;
};

// Columns x rows for `ranks` over a bed `width` wide and `height` high: the factorisation whose
// busiest box holds the fewest ghosts per owned particle for a cutoff `reach` (a box of the
// interior has ghost layers on both sides in each direction cut), ties to more columns.
struct GridShape {
  int columns = 1, rows = 1;
};
GridShape choose_grid_shape(int ranks, double width, double height, double reach);

// Cuts for a grid: columns by the x histogram (as balanced_cuts), then each column's rows by the
// z histogram of that column's particles: `z_histograms` holds one row of `bins_z` counts per
// column, in column order.
RankGrid balanced_grid(const std::vector<std::int64_t>& x_histogram, double x_lo, double x_hi, int columns,
                       const std::vector<std::int64_t>& z_histograms, double z_lo, double z_hi, int rows);

}  // namespace vb::dem
