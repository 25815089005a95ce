#pragma once
// Gas quantities at particle positions by trilinear interpolation on the staggered lattices:
// velocity component a and pressure-gradient component a from the faces normal to a, void
// fraction and density from the cell centres. The fields' halos must hold the boundary ghost
// values (GasSolver keeps them filled), so a particle next to a no-slip wall sees the velocity
// going to zero at the wall. Trilinear interpolation reproduces linear fields exactly.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "components/gas/fields.hpp"
#include "components/coupling/kernels/interpolation.hpp"

namespace vb::gas {

struct GasSample {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();           // m/s, interstitial
  Eigen::Vector3d pressure_gradient = Eigen::Vector3d::Zero();  // Pa/m
  double void_fraction = 1.0;
  double density = 0.0;  // kg/m^3
};

// Lattice coordinates of x on the face lattice of component c (c = -1: cell centres), clamped
// so that the 2x2x2 stencil stays inside the halo.
TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x);
// As above, but along the axes marked in `interior_only` the stencil stops at the outermost
// interior node: a particle within half a cell of such a wall sees that node's value (constant
// to the wall) instead of a value interpolated towards the wall's ghost node.
TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x,
                                 const std::array<bool, 3>& interior_only);
// The same stencil with square-filter weights of width `filter_width` (m; must be narrower than
// a cell; kernels/interpolation.hpp square_filter_weights) instead of trilinear ones;
// filter_width = 0 gives the trilinear weights.
TrilinearWeights lattice_weights(const StaggeredGrid& g, int c, const Eigen::Vector3d& x,
                                 const std::array<bool, 3>& interior_only, double filter_width);

// The 2x2x2 stencil of lattice weights as flat offsets into a field (all fields of one lattice
// share the layout).
struct FlatStencil {
  std::size_t base = 0;
  std::array<std::ptrdiff_t, 8> offset{};
  std::array<double, 8> weight{};
};

inline FlatStencil flat_stencil(const GridField& f, const TrilinearWeights& w) {
  FlatStencil s;
  s.base = f.index(w.first[0], w.first[1], w.first[2]);
  const std::ptrdiff_t sy = f.stride(0), sz = std::ptrdiff_t(f.stride(0)) * f.stride(1);
  int q = 0;
  for (int kc = 0; kc < 2; ++kc)
    for (int jb = 0; jb < 2; ++jb)
      for (int ia = 0; ia < 2; ++ia, ++q) {
        s.offset[std::size_t(q)] = ia + jb * sy + kc * sz;
        s.weight[std::size_t(q)] = w.w[0][ia] * w.w[1][jb] * w.w[2][kc];
      }
  return s;
}

inline double apply_stencil(const double* v, const FlatStencil& s) {
  double r = 0.0;
  for (std::size_t q = 0; q < 8; ++q) r += s.weight[q] * v[std::ptrdiff_t(s.base) + s.offset[q]];
  return r;
}

// The four stencils of one particle (the three face lattices, then the cell centres), bitwise
// what lattice_weights() and flat_stencil() give, but with the per-axis work done once: along
// axis d the face lattice d is node-aligned and the other three are centre-aligned, so a
// particle needs two lattice coordinates per axis, not four, and three to six 1-D weight pairs
// instead of twelve. What only the grid and the settings decide (clamps, strides) is computed
// once, at construction; a stencil is its first node's index and its eight weights, the offsets
// being the lattice's (LatticeStrides).
struct Stencil8 {
  std::size_t base;
  double weight[8];  // (i, j, k) = (q & 1, q >> 1 & 1, q >> 2), the order of FlatStencil
};

struct LatticeStrides {
  std::ptrdiff_t y, z;  // index steps of j and k (i steps by 1)
};

struct ParticleStencils {
  Stencil8 face[3];
  int face_first[3][3];  // the stencil's first node (i, j, k) on face lattice c
  Stencil8 cell;
};

// sum_q w_q v[base + offset_q] in the order of apply_stencil(), so bitwise the same. V is double,
// or a ValuePair (below) of two fields, each lane the double sum.
template <class V>
inline V apply_stencil(const V* v, const Stencil8& s, LatticeStrides d) {
  const V* p = v + s.base;
  V r{};  // +0 (in each lane)
  r += s.weight[0] * p[0];
  r += s.weight[1] * p[1];
  r += s.weight[2] * p[d.y];
  r += s.weight[3] * p[d.y + 1];
  r += s.weight[4] * p[d.z];
  r += s.weight[5] * p[d.z + 1];
  r += s.weight[6] * p[d.z + d.y];
  r += s.weight[7] * p[d.z + d.y + 1];
  return r;
}

// Two fields of one lattice stored node by node as a pair (a, b), e.g. (u_c, dp/dx_c) or the
// drag reaction's (K, S). A node's two values then share a cache line, and one two-lane multiply
// and add gathers (or deposits) both: half the loads and half the lines of two separate fields.
// Each lane does exactly the scalar operations, so the results are bitwise those of
// apply_stencil() on the fields one at a time (GCC's vector extensions, SSE2 on x86-64).
using ValuePair = double __attribute__((vector_size(16)));

// apply_stencil() above gathers both fields of the pairs: lane 0 is apply_stencil(a), lane 1
// apply_stencil(b).

// The fields a and b of one layout, interleaved into pairs (out is resized).
void interleave(std::span<const double> a, std::span<const double> b, std::vector<ValuePair>& out);

// The transpose of the gather: node q of the stencil receives amount * weight[q] (both lanes),
// in the order of apply_stencil(); all eight nodes (a zero weight adds +0, which changes no sum).
inline void deposit_stencil(ValuePair* v, const Stencil8& s, LatticeStrides d, ValuePair amount) {
  ValuePair* p = v + s.base;
  p[0] += amount * s.weight[0];
  p[1] += amount * s.weight[1];
  p[d.y] += amount * s.weight[2];
  p[d.y + 1] += amount * s.weight[3];
  p[d.z] += amount * s.weight[4];
  p[d.z + 1] += amount * s.weight[5];
  p[d.z + d.y] += amount * s.weight[6];
  p[d.z + d.y + 1] += amount * s.weight[7];
}

class StencilMaker {
 public:
  // interior_only[c]: the axes along which face lattice c stops at its interior nodes (see
  // lattice_weights); it must be false along c and the same for both lattices centred along an
  // axis (as DragSettings::near_walls makes it). The cell lattice never stops early.
  // filter_width as in lattice_weights.
  StencilMaker(const StaggeredGrid& g, const std::array<std::array<bool, 3>, 3>& interior_only,
               double filter_width);

  // Square-filter weights (filter_width > 0) rather than trilinear ones.
  bool square_filter() const { return square_filter_; }
  // Strides of the face lattice c (0..2) or of the cells (3).
  LatticeStrides strides(int lattice) const { return {lattice_[lattice].sx, lattice_[lattice].sx * lattice_[lattice].sy}; }

  void operator()(const Eigen::Vector3d& x, ParticleStencils& out) const {
    if (square_filter_)
      make<true>(x, out);
    else
      make<false>(x, out);
  }
  // The same with the kind of weights known at compile time (SquareFilter == square_filter()).
  template <bool SquareFilter>
  void make(const Eigen::Vector3d& x, ParticleStencils& out) const {
    // Per axis: 0 node-aligned (face lattice d), 1 centre-aligned for the face lattices,
    // 2 centre-aligned for the cells (differs from 1 only where 1 stops at interior nodes).
    Axis1 w[3][3];
    double s[3];
    for (int d = 0; d < 3; ++d) s[d] = (x[d] - origin_[d]) / spacing_[d];
#if defined(__SSE2__) && defined(__x86_64__)
    // Two variants at a time, each lane the scalar axis_weights() (bitwise: the same operations).
    for (int d = 0; d < 3; ++d)
      axis_weights2<SquareFilter>(_mm_set_pd(s[d] - 0.5, s[d] - 0.0), axis_[d].v[0], axis_[d].v[1], w[d][0], w[d][1]);
    // The cells' variants of x and y together (where an axis has one centre variant, v[2] is v[1]'s
    // settings and gives its weights).
    axis_weights2<SquareFilter>(_mm_set_pd(s[1] - 0.5, s[0] - 0.5), axis_[0].v[2], axis_[1].v[2], w[0][2], w[1][2]);
    w[2][2] = axis_[2].same_centre ? w[2][1] : axis_weights<SquareFilter>(s[2] - 0.5, axis_[2].v[2]);
#else
    for (int d = 0; d < 3; ++d) {
      const Axis& a = axis_[d];
      w[d][0] = axis_weights<SquareFilter>(s[d] - 0.0, a.v[0]);
      w[d][1] = axis_weights<SquareFilter>(s[d] - 0.5, a.v[1]);
      w[d][2] = a.same_centre ? w[d][1] : axis_weights<SquareFilter>(s[d] - 0.5, a.v[2]);
    }
#endif
    for (int c = 0; c < 3; ++c) {
      const Axis1& wx = w[0][c == 0 ? 0 : 1];
      const Axis1& wy = w[1][c == 1 ? 0 : 1];
      const Axis1& wz = w[2][c == 2 ? 0 : 1];
      out.face_first[c][0] = wx.first;
      out.face_first[c][1] = wy.first;
      out.face_first[c][2] = wz.first;
      fill(lattice_[c], wx, wy, wz, out.face[c]);
    }
    fill(lattice_[3], w[0][2], w[1][2], w[2][2], out.cell);
  }

 private:
  struct Axis1 {  // LinearWeights without its initialisers (filled for every particle)
    int first;
    double w0, w1;
  };
  struct Variant {
    double lo, hi;       // clamp of the lattice coordinate
    double half_width;   // square filter, lattice units; 0: trilinear
    int last_first;      // square filter: the highest first node of the two-node stencil
  };
  struct Axis {
    Variant v[3];
    bool same_centre;
  };
  struct Lattice {
    std::ptrdiff_t halo, sx, sy;  // field layout: index = ((k+h) sy + (j+h)) sx + (i+h)
  };
  template <bool SquareFilter>
  static Axis1 axis_weights(double s, const Variant& v) {
    s = std::clamp(s, v.lo, v.hi);
    if constexpr (!SquareFilter) {
      const LinearWeights l = linear_weights(s);
      return {l.first, l.w[0], l.w[1]};
    }
    const LinearWeights l = square_filter_weights(s, v.half_width);
    if (l.first > v.last_first) return {v.last_first, l.w[1], l.w[0]};  // all weight on the upper node
    return {l.first, l.w[0], l.w[1]};
  }
#if defined(__SSE2__) && defined(__x86_64__)
  // axis_weights() of lane 0 of s with variant a into wa and of lane 1 with b into wb.
  template <bool SquareFilter>
  static void axis_weights2(__m128d s, const Variant& a, const Variant& b, Axis1& wa, Axis1& wb) {
    const __m128d one = _mm_set1_pd(1.0);
    // std::clamp(s, lo, hi): max(lo, s) is "s < lo ? lo : s" and min(hi, s) "hi < s ? hi : s",
    // NaN and signed zeros included (SSE returns the second operand when the test fails).
    s = _mm_min_pd(_mm_set_pd(b.hi, a.hi), _mm_max_pd(_mm_set_pd(b.lo, a.lo), s));
    auto floor2 = [&](__m128d v) {  // floor_small() per lane (|v| < 2^31: clamped coordinates)
      const __m128d t = _mm_cvtepi32_pd(_mm_cvttpd_epi32(v));
      return _mm_sub_pd(t, _mm_and_pd(_mm_cmpgt_pd(t, v), one));
    };
    __m128d f, w0, w1;
    if constexpr (!SquareFilter) {  // linear_weights(): w = {1 - t, t}, t = s - floor(s)
      f = floor2(s);
      w1 = _mm_sub_pd(s, f);
      w0 = _mm_sub_pd(one, w1);
    } else {  // square_filter_weights(): w = {w0, 1 - w0}
      const __m128d hw = _mm_set_pd(b.half_width, a.half_width);
      const __m128d centre = _mm_add_pd(s, _mm_set1_pd(0.5));
      const __m128d lo = _mm_sub_pd(centre, hw), hi = _mm_add_pd(centre, hw);
      f = floor2(lo);
      const __m128d f1 = _mm_add_pd(f, one);
      const __m128d blend = _mm_div_pd(_mm_sub_pd(f1, lo), _mm_sub_pd(hi, lo));
      w0 = select_mask(_mm_cmpgt_pd(hi, f1), blend, one);
      w1 = _mm_sub_pd(one, w0);
    }
    const __m128i first = _mm_cvttpd_epi32(f);
    wa = {_mm_cvtsi128_si32(first), _mm_cvtsd_f64(w0), _mm_cvtsd_f64(w1)};
    wb = {_mm_cvtsi128_si32(_mm_shuffle_epi32(first, 1)), _mm_cvtsd_f64(_mm_unpackhi_pd(w0, w0)),
          _mm_cvtsd_f64(_mm_unpackhi_pd(w1, w1))};
    if constexpr (SquareFilter) {
      // All weight on the upper node past the last two-node stencil, as axis_weights().
      if (wa.first > a.last_first) wa = {a.last_first, wa.w1, wa.w0};
      if (wb.first > b.last_first) wb = {b.last_first, wb.w1, wb.w0};
    }
  }
#endif
  static void fill(const Lattice& l, const Axis1& wx, const Axis1& wy, const Axis1& wz, Stencil8& s) {
    s.base = std::size_t(((wz.first + l.halo) * l.sy + (wy.first + l.halo)) * l.sx + wx.first + l.halo);
    const double xy[4] = {wx.w0 * wy.w0, wx.w1 * wy.w0, wx.w0 * wy.w1, wx.w1 * wy.w1};
    for (int q = 0; q < 4; ++q) {
      s.weight[q] = xy[q] * wz.w0;
      s.weight[q + 4] = xy[q] * wz.w1;
    }
  }
  Eigen::Vector3d origin_, spacing_;
  Axis axis_[3];
  Lattice lattice_[4];
  bool square_filter_ = false;
};

GasSample sample_gas(const StaggeredGrid& g, const GasFields& f, const Eigen::Vector3d& x);
// All particles, with `threads` OpenMP threads (0: automatic, coupling/threads.hpp).
void sample_gas(const StaggeredGrid& g, const GasFields& f, std::span<const Eigen::Vector3d> x,
                std::span<GasSample> out, int threads = 0);

}  // namespace vb::gas
