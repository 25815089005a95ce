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

}  // namespace vb::dem
