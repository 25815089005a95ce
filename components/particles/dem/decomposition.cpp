#include "components/particles/dem/decomposition.hpp"

#include <algorithm>
#include <cmath>

namespace vb::dem {

SlabCuts::SlabCuts(std::vector<double> interior) : cut_(std::move(interior)) {}

int SlabCuts::owner_of(double x) const {
  return int(std::upper_bound(cut_.begin(), cut_.end(), x) - cut_.begin());
}

double SlabCuts::lo(int r) const { return r == 0 ? -INFINITY : cut_[std::size_t(r - 1)]; }
double SlabCuts::hi(int r) const { return r == ranks() - 1 ? INFINITY : cut_[std::size_t(r)]; }

void SlabCuts::ranks_within(double x, double reach, int self, std::vector<int>& out) const {
  // The slabs are ordered: those holding x - reach .. x + reach.
  const int first = owner_of(x - reach), last = owner_of(x + reach);
  for (int r = first; r <= last; ++r)
    if (r != self) out.push_back(r);
}

std::vector<std::int64_t> x_histogram(const std::vector<double>& x, double x_lo, double x_hi, int bins) {
  std::vector<std::int64_t> h(std::size_t(bins), 0);
  const double scale = double(bins) / (x_hi - x_lo);
  for (double v : x) {
    const double b = std::floor((v - x_lo) * scale);
    ++h[std::size_t(std::clamp(b, 0.0, double(bins - 1)))];
  }
  return h;
}

SlabCuts balanced_cuts(const std::vector<std::int64_t>& h, double x_lo, double x_hi, int ranks) {
  std::int64_t total = 0;
  for (std::int64_t c : h) total += c;
  std::vector<double> cuts;
  const double width = (x_hi - x_lo) / double(h.size());
  std::int64_t sum = 0;
  std::size_t b = 0;
  for (int k = 1; k < ranks; ++k) {
    // The first edge e (after bin b - 1) with sum(bins < e) >= k N / ranks, in integers.
    while (b < h.size() && sum * ranks < std::int64_t(k) * total) sum += h[b++];
    cuts.push_back(x_lo + double(b) * width);
  }
  return SlabCuts(std::move(cuts));
}

bool imbalanced(const std::vector<std::int64_t>& counts, double tolerance) {
  if (counts.empty()) return false;
  std::int64_t total = 0, most = 0;
  for (std::int64_t c : counts) total += c, most = std::max(most, c);
  return double(most) * double(counts.size()) > (1.0 + tolerance) * double(total);
}

RankGrid::RankGrid(SlabCuts columns, std::vector<SlabCuts> rows) : columns_(std::move(columns)), rows_(std::move(rows)) {}

int RankGrid::owner_of(double x, double z) const {
  const int c = columns_.owner_of(x);
  return rows_.empty() ? c : c * rows_per_column() + rows_[std::size_t(c)].owner_of(z);
}

void RankGrid::ranks_within(double x, double z, double reach, int self, std::vector<int>& out) const {
  const int nr = rows_per_column();
  const int c0 = columns_.owner_of(x - reach), c1 = columns_.owner_of(x + reach);
  for (int c = c0; c <= c1; ++c) {
    const SlabCuts* rows = rows_.empty() ? nullptr : &rows_[std::size_t(c)];
    const int r0 = rows ? rows->owner_of(z - reach) : 0, r1 = rows ? rows->owner_of(z + reach) : 0;
    for (int r = r0; r <= r1; ++r)
      if (c * nr + r != self) out.push_back(c * nr + r);
  }
}

GridShape choose_grid_shape(int ranks, double width, double height, double reach) {
  GridShape best;
  double best_ghosts = INFINITY;
  for (int columns = ranks; columns >= 1; --columns) {
    if (ranks % columns) continue;
    const int rows = ranks / columns;
    // Ghosts per owned particle of an interior box: 2 reach / side per direction cut.
    const double ghosts = (columns > 1 ? 2.0 * reach * columns / width : 0.0) + (rows > 1 ? 2.0 * reach * rows / height : 0.0);
    if (ghosts < best_ghosts - 1e-12) best_ghosts = ghosts, best = {columns, rows};
  }
  return best;
}

RankGrid balanced_grid(const std::vector<std::int64_t>& xh, double x_lo, double x_hi, int columns,
                       const std::vector<std::int64_t>& zh, double z_lo, double z_hi, int rows) {
  SlabCuts cols = balanced_cuts(xh, x_lo, x_hi, columns);
  if (rows <= 1) return RankGrid(std::move(cols), {});
  const std::size_t bins_z = zh.size() / std::size_t(columns);
  std::vector<SlabCuts> per;
  for (int c = 0; c < columns; ++c)
    per.push_back(balanced_cuts(std::vector<std::int64_t>(zh.begin() + std::ptrdiff_t(c * bins_z),
                                                          zh.begin() + std::ptrdiff_t((c + 1) * bins_z)),
                                z_lo, z_hi, rows));
  return RankGrid(std::move(cols), std::move(per));
}

}  // namespace vb::dem
