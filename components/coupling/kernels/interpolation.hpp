#pragma once
// Weights for moving data between particles and a uniform lattice. Lattice coordinates are in
// units of the spacing, with node n at s = n (for cell centres: s = (x - origin)/h - 0.5).
//
// The same weights serve interpolation (lattice -> particle) and deposition (particle ->
// lattice); using one set for both is what makes the particle-gas momentum exchange balance to
// round-off (coupling/drag_coupling.hpp).
#include <array>
#include <bit>
#include <cstdint>
#include <cmath>
#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

namespace vb::gas {

// std::floor(x), exact, for |x| < 2^62 (lattice coordinates are far below): SSE2, the baseline
// this builds for, has no rounding instruction, and GCC's inline std::floor is a long sequence.
// Written with SSE2's compare masks where there are: GCC compiles the plain form's "t > x" to a
// branch.
inline double floor_small(double x) {
#if defined(__SSE2__) && defined(__x86_64__)
  const __m128d v = _mm_set_sd(x);
  const __m128d t = _mm_cvtsi64_sd(_mm_setzero_pd(), _mm_cvttsd_si64(v));  // truncation towards zero
  return _mm_cvtsd_f64(_mm_sub_sd(t, _mm_and_pd(_mm_cmpgt_sd(t, v), _mm_set_sd(1.0))));
#else
  const double t = double(static_cast<long long>(x));  // truncation towards zero
  return t - double(t > x);
#endif
}

#if defined(__SSE2__) && defined(__x86_64__)
// Per lane m ? a : b, m a compare mask (all ones or all zeros).
inline __m128d select_mask(__m128d m, __m128d a, __m128d b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }
#endif

// a > b ? x : y without a branch (GCC turns a plain select of doubles into one, which mispredicts
// where the comparison is random from one particle to the next). NaNs compare false, as in C++.
inline double select_greater(double a, double b, double x, double y) {
#if defined(__SSE2__) && defined(__x86_64__)
  return _mm_cvtsd_f64(select_mask(_mm_cmpgt_sd(_mm_set_sd(a), _mm_set_sd(b)), _mm_set_sd(x), _mm_set_sd(y)));
#else
  const std::uint64_t m = std::uint64_t(0) - std::uint64_t(a > b);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(x) & m) | (std::bit_cast<std::uint64_t>(y) & ~m));
#endif
}

// Linear weights along one axis: value = w[0] f(first) + w[1] f(first + 1).
struct LinearWeights {
  int first = 0;
  std::array<double, 2> w{1.0, 0.0};
};

inline LinearWeights linear_weights(double s) {
  const double f = floor_small(s);
  const double t = s - f;
  return {int(f), {1.0 - t, t}};
}

// Trilinear weights on a 2x2x2 stencil; weight(a,b,c) multiplies node (first+a, first+b, first+c).
struct TrilinearWeights {
  std::array<int, 3> first{0, 0, 0};
  std::array<std::array<double, 2>, 3> w{};
  double weight(int a, int b, int c) const { return w[0][a] * w[1][b] * w[2][c]; }
};

inline TrilinearWeights trilinear_weights(double sx, double sy, double sz) {
  TrilinearWeights t;
  const LinearWeights l[3] = {linear_weights(sx), linear_weights(sy), linear_weights(sz)};
  for (int a = 0; a < 3; ++a) {
    t.first[a] = l[a].first;
    t.w[a] = l[a].w;
  }
  return t;
}

// Divided particle volume, square filter: the fraction of the interval
// [x - width/2, x + width/2] that lies in each cell [n h, (n+1) h] (x measured from the grid
// origin). Writes up to max_cells fractions (cells first .. first+count-1), returns count. The
// fractions sum to one to round-off. width <= 0 puts everything in the cell containing x
// (centroid deposition).
inline int box_filter_fractions(double x, double width, double h, int& first, double* fraction,
                                int max_cells) {
  if (width <= 0.0) {
    first = int(floor_small(x / h));
    fraction[0] = 1.0;
    return 1;
  }
  const double lo = (x - 0.5 * width) / h;
  const double hi = (x + 0.5 * width) / h;
  first = int(floor_small(lo));
  int last = int(floor_small(hi));
  if (last > first && double(last) == hi) --last;  // the right end on a face adds nothing
  int count = last - first + 1;
  if (count > max_cells) count = max_cells;  // caller sized max_cells from width/h; guard only
  const double inv = h / width;
  if (count == 1) {
    fraction[0] = 1.0;
    return 1;
  }
  double sum = 0.0;
  for (int n = 0; n < count - 1; ++n) {
    const double a = n == 0 ? lo : double(first + n);
    const double b = double(first + n + 1);
    fraction[n] = (b - a) * inv;
    sum += fraction[n];
  }
  fraction[count - 1] = 1.0 - sum;  // the remainder, so the sum is one to round-off
  return count;
}

// box_filter_fractions() for a filter no wider than a cell (width <= h), which covers one or
// two cells: always two fractions, the second zero where the filter lies in one cell, without a
// branch on which (random from particle to particle). Bitwise box_filter_fractions()'s
// fractions (its remainder rule included); first as there.
inline void box_filter_two_cells(double x, double width, double h, int& first, double& f0, double& f1) {
  const double lo = (x - 0.5 * width) / h;
  const double hi = (x + 0.5 * width) / h;
  const double f = floor_small(lo);
  // Two cells where last > f and hi is not on last's lower face (the right end on a face adds
  // nothing); last <= f + 1 for a filter no wider than a cell, so "two" is hi > f + 1.
  const double inv = h / width;  // unused (maybe inf) where one cell holds the filter
  const double below = (f + 1.0 - lo) * inv;
  first = int(f);
  f0 = select_greater(hi, f + 1.0, below, 1.0);
  f1 = select_greater(hi, f + 1.0, 1.0 - below, 0.0);
}

// Square-filter weights along one axis of a lattice (node n at s = n): the fraction of the
// interval [s - half_width, s + half_width] that lies in each node's dual cell [n - 1/2, n + 1/2].
// This is the reference case files' interpolation (MFiX SQUARE_DPVM, a 0.5 mm filter on 2 mm
// cells): the node's own value except within half_width of a dual-cell face, where it blends
// linearly with the neighbour. Needs half_width <= 1/2 (a filter narrower than a cell), so at
// most two nodes carry weight; half_width = 0 is nearest-node sampling.
inline LinearWeights square_filter_weights(double s, double half_width) {
  const double lo = s + 0.5 - half_width;  // in dual-cell units, dual cell n is [n, n + 1)
  const double hi = s + 0.5 + half_width;
  const double f = floor_small(lo);
  // The interval reaches into dual cell f + 1 only if hi > f + 1 (hi < f + 2: the filter is
  // narrower than a cell). A select, not a branch: where the interval straddles a face is
  // random from particle to particle, and the mispredictions cost more than the division.
  const double blend = (f + 1.0 - lo) / (hi - lo);  // unused (and maybe 0/0) where it does not
  const double w0 = select_greater(hi, f + 1.0, blend, 1.0);
  return {int(f), {w0, 1.0 - w0}};
}

// How many cells a filter of this width can touch along one axis.
inline int box_filter_max_cells(double width, double h) {
  return width <= 0.0 ? 1 : int(std::ceil(width / h)) + 1;
}

}  // namespace vb::gas
