// Bubble detection, rows and horizontal spacing (components/analysis).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "components/analysis/bubbles.hpp"

using namespace vb::analysis;

namespace {

constexpr double kCell = 0.002;  // m, the case's cells
constexpr double kDense = 0.42;  // ε of the emulsion

// 100 × 80 cells of 2 mm (the case's depth-averaged grid), all emulsion.
Field2D bed() { return Field2D::filled(100, 80, 0.0, 0.0, kCell, kCell, kDense); }

// A disc of void: every cell whose centre is within `r` of (xc, zc) gets ε.
void disc(Field2D& f, double xc, double zc, double r, double eps = 0.97) {
  for (int k = 0; k < f.nz; ++k)
    for (int i = 0; i < f.nx; ++i)
      if (std::hypot(f.x_centre(i) - xc, f.z_centre(k) - zc) <= r) f(k, i) = eps;
}

// The rules these tests were written for: the paper's threshold and region of interest
// (z = 64–126 mm), plus the stricter options (not stated by the paper, off by default):
// four-connectivity, at least 3 cells, no bubble cut by the region's edge.
BubbleOptions options() {
  BubbleOptions o;
  o.connectivity = Connectivity::four;
  o.min_cells = 3;
  o.reject_touching_roi = true;
  return o;
}

}  // namespace

TEST(AnalysisBubbles, DiscsOnARowGiveTheirDiameterAndExactPitch) {
  // Four 8 mm discs at x = 41, 81, 121, 161 mm (cell centres), z = 95 mm: pitch 40 mm.
  Field2D f = bed();
  const double r = 0.0041;  // not a lattice distance, so rounding cannot make a disc lopsided
  for (int n = 0; n < 4; ++n) disc(f, 0.041 + n * 0.040, 0.095, r);
  const FrameBubbles fb = detect_bubbles(f, options());
  ASSERT_EQ(fb.bubbles.size(), 4u);
  EXPECT_EQ(fb.rejected_touching, 0u);
  EXPECT_EQ(fb.rejected_small, 0u);
  for (const auto& b : fb.bubbles) {
    EXPECT_NEAR(b.diameter, 2 * r, kCell);
    EXPECT_DOUBLE_EQ(b.area, double(b.cells) * kCell * kCell);
    EXPECT_DOUBLE_EQ(b.diameter, std::sqrt(4.0 * b.area / std::numbers::pi));
    EXPECT_NEAR(b.z, 0.095, 1e-12);  // a disc centred on a cell centre is symmetric
  }
  ASSERT_EQ(fb.rows.size(), 1u);
  ASSERT_EQ(fb.spacings.size(), 3u);
  for (double s : fb.spacings) EXPECT_NEAR(s, 0.040, 1e-12);
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(fb.bubbles[fb.rows[0].bubbles[n]].x, 0.041 + n * 0.040, 1e-12);
}

TEST(AnalysisBubbles, DiameterWithinOneCellOverARangeOfSizes) {
  for (double r = 0.003; r <= 0.012; r += 0.0013) {
    Field2D f = bed();
    disc(f, 0.1003, 0.0951, r);  // off the cell centres on purpose
    const FrameBubbles fb = detect_bubbles(f, options());
    ASSERT_EQ(fb.bubbles.size(), 1u) << "r = " << r;
    EXPECT_NEAR(fb.bubbles[0].diameter, 2 * r, kCell) << "r = " << r;
    EXPECT_NEAR(fb.bubbles[0].x, 0.1003, kCell / 2) << "r = " << r;
    EXPECT_NEAR(fb.bubbles[0].z, 0.0951, kCell / 2) << "r = " << r;
  }
}

TEST(AnalysisBubbles, TwoStaggeredRowsAreSeparatedWithTheirOwnSpacings) {
  // Like the paper's structured bubbling: 4 bubbles in one row, 3 in the next, alternating.
  // The upper row's centres wobble by one cell in z, which must not split it.
  Field2D f = bed();
  for (int n = 0; n < 4; ++n) disc(f, 0.041 + n * 0.040, 0.081, 0.0051);
  const double wobble[3] = {0.0, kCell, -kCell};
  for (int n = 0; n < 3; ++n) disc(f, 0.061 + n * 0.040, 0.103 + wobble[n], 0.0051);
  const FrameBubbles fb = detect_bubbles(f, options());
  ASSERT_EQ(fb.bubbles.size(), 7u);
  ASSERT_EQ(fb.rows.size(), 2u);
  EXPECT_EQ(fb.rows[0].bubbles.size(), 4u);
  EXPECT_EQ(fb.rows[1].bubbles.size(), 3u);
  EXPECT_NEAR(fb.rows[0].z, 0.081, 1e-12);
  EXPECT_NEAR(fb.rows[1].z, 0.103, 1e-12);
  for (auto i : fb.rows[0].bubbles) EXPECT_NEAR(fb.bubbles[i].z, 0.081, 1e-12);
  // Spacings are within rows only: 3 + 2, all 40 mm (never the 20 mm across rows).
  ASSERT_EQ(fb.spacings.size(), 5u);
  for (double s : fb.spacings) EXPECT_NEAR(s, 0.040, 1e-12);
  EXPECT_NEAR(fb.row_tolerance_used, 0.5 * fb.bubbles[0].diameter, 0.5 * kCell);
}

TEST(AnalysisBubbles, GroupRowsBoundsTheRowSpanSoATiltedChainSplits) {
  // Centres climbing 3 mm per bubble: with a 4 mm tolerance the gaps never exceed it, but the
  // row span does, so the chain becomes rows of two.
  std::vector<Bubble> b(6);
  for (int n = 0; n < 6; ++n) {
    b[n].x = 0.25 * n;  // exact in binary, so the spacings are exactly 0.25
    b[n].z = 0.003 * n;
  }
  const auto rows = group_rows(b, 0.004);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) EXPECT_EQ(r.bubbles.size(), 2u);
  EXPECT_THROW(group_rows(b, 0.0), std::invalid_argument);
  const auto one = group_rows(b, 0.1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(horizontal_spacings(b, one), std::vector<double>(5, 0.25));
}

TEST(AnalysisBubbles, RegionsTouchingTheRegionOfInterestOrTooSmallAreNotCounted) {
  Field2D f = bed();
  disc(f, 0.101, 0.095, 0.0051);          // counted
  disc(f, 0.061, 0.065, 0.0051);          // cut by the bottom of the region (64 mm)
  disc(f, 0.141, 0.125, 0.0051);          // cut by the top (126 mm)
  disc(f, 0.001, 0.095, 0.0051);          // against the left wall
  disc(f, 0.199, 0.085, 0.0051);          // against the right wall
  f(50, 20) = f(50, 21) = 0.95;          // a two-cell speck at z = 101 mm
  const FrameBubbles fb = detect_bubbles(f, options());
  ASSERT_EQ(fb.bubbles.size(), 1u);
  EXPECT_NEAR(fb.bubbles[0].x, 0.101, 1e-12);
  EXPECT_EQ(fb.rejected_touching, 4u);
  EXPECT_EQ(fb.rejected_small, 1u);

  BubbleOptions keep = options();
  keep.reject_touching_roi = false;
  keep.min_cells = 2;
  const FrameBubbles all = detect_bubbles(f, keep);
  EXPECT_EQ(all.bubbles.size(), 6u);
  EXPECT_EQ(all.rejected_touching + all.rejected_small, 0u);
}

TEST(AnalysisBubbles, FourConnectivitySplitsCornerContactsEightJoinsThem) {
  // Two 3 × 3 squares that meet at one cell corner, at z ≈ 91–101 mm.
  Field2D f = bed();
  for (int k = 45; k < 48; ++k)
    for (int i = 40; i < 43; ++i) f(k, i) = 0.95;
  for (int k = 48; k < 51; ++k)
    for (int i = 43; i < 46; ++i) f(k, i) = 0.95;
  BubbleOptions o = options();
  EXPECT_EQ(detect_bubbles(f, o).bubbles.size(), 2u);
  o.connectivity = Connectivity::eight;
  const FrameBubbles joined = detect_bubbles(f, o);
  ASSERT_EQ(joined.bubbles.size(), 1u);
  EXPECT_EQ(joined.bubbles[0].cells, 18u);
}

TEST(AnalysisBubbles, ThresholdIsStrictAndSelectsTheContour) {
  // Core ε = 0.95 inside 4 mm, ring ε = 0.85 out to 8 mm: 0.9 sees the core, 0.8 and 0.7 the ring.
  Field2D f = bed();
  disc(f, 0.101, 0.095, 0.0081, 0.85);
  disc(f, 0.101, 0.095, 0.0041, 0.95);
  BubbleOptions o = options();
  o.threshold = 0.9;
  const double d_core = detect_bubbles(f, o).bubbles.at(0).diameter;
  o.threshold = 0.8;
  const double d_ring = detect_bubbles(f, o).bubbles.at(0).diameter;
  o.threshold = 0.7;
  EXPECT_EQ(detect_bubbles(f, o).bubbles.at(0).diameter, d_ring);
  EXPECT_NEAR(d_core, 0.0082, kCell);
  EXPECT_NEAR(d_ring, 0.0162, kCell);
  o.threshold = 0.85;  // ε must exceed it: the ring is not bubble
  EXPECT_EQ(detect_bubbles(f, o).bubbles.at(0).diameter, d_core);
}

TEST(AnalysisBubbles, SequencePoolsFramesInsideTheWindow) {
  std::vector<Field2D> frames;
  std::vector<double> times;
  for (int n = 0; n < 10; ++n) {
    Field2D f = bed();
    // Even frames: 4 bubbles in a row; odd frames: 3. Frames before 2 s have one huge bubble.
    const int count = n % 2 == 0 ? 4 : 3;
    for (int b = 0; b < count; ++b) disc(f, 0.041 + b * 0.040, 0.095, 0.0051);
    if (n < 2) disc(f, 0.101, 0.110, 0.012);
    frames.push_back(f);
    times.push_back(1.0 + n * 0.5);  // 1.0 … 5.5 s
  }
  const BubbleSequenceResult r = analyse_bubble_sequence(frames, times, 2.0, 5.0, options());
  EXPECT_EQ(r.frames, 7u);  // 2.0 … 5.0 s
  EXPECT_EQ(r.diameter.count, 4u * 4 + 3u * 3);
  EXPECT_EQ(r.diameter.std_population, 0.0);  // identical discs
  EXPECT_NEAR(r.diameter.mean, 0.0102, kCell);
  EXPECT_EQ(r.spacing.count, 4u * 3 + 3u * 2);
  EXPECT_NEAR(r.spacing.mean, 0.040, 1e-12);
  EXPECT_NEAR(r.spacing.std_sample, 0.0, 1e-12);
  EXPECT_NEAR(r.bubbles_per_frame.mean, 25.0 / 7.0, 1e-12);
  EXPECT_NEAR(r.bubbles_per_row.mean, 25.0 / 7.0, 1e-12);
  times.pop_back();
  EXPECT_THROW(analyse_bubble_sequence(frames, times, 2.0, 5.0, options()), std::invalid_argument);
}

namespace vb::analysis {
namespace {

// By default only the paper's rules apply (ε > 0.8, equal-area diameter, spacing in a row): a
// one-cell speck, a bubble cut by the region's top edge and two cells that touch at a corner are
// all bubbles (the corner pair one bubble of two cells). Each unstated rule, switched on, removes
// what it is for. Reference: counting the cells by hand.
TEST(AnalysisBubbles, DefaultsApplyOnlyThePapersRulesAndEachOtherRuleIsAnOption) {
  Field2D f = Field2D::filled(100, 80, 0.0, 0.0, 0.002, 0.002, 0.45);
  // Rows 32..62 hold the region of interest z = 64–126 mm (cell k centred at (k + 0.5) 2 mm).
  f(40, 10) = 0.95;                      // a one-cell speck
  f(50, 30) = 0.95, f(51, 31) = 0.95;    // two cells touching at a corner
  for (int i = 60; i < 64; ++i) f(62, i) = f(61, i) = 0.95;  // 8 cells on the region's top row
  const BubbleOptions paper;
  const FrameBubbles d = detect_bubbles(f, paper);
  ASSERT_EQ(d.bubbles.size(), 3u);
  std::vector<std::size_t> cells;
  for (const auto& b : d.bubbles) cells.push_back(b.cells);
  std::sort(cells.begin(), cells.end());
  EXPECT_EQ(cells, (std::vector<std::size_t>{1, 2, 8}));
  EXPECT_NEAR(d.bubbles[0].diameter, std::sqrt(4.0 * 0.002 * 0.002 / std::numbers::pi), 1e-15);

  BubbleOptions four = paper;
  four.connectivity = Connectivity::four;
  EXPECT_EQ(detect_bubbles(f, four).bubbles.size(), 4u);  // the corner pair splits
  BubbleOptions big = paper;
  big.min_cells = 3;
  EXPECT_EQ(detect_bubbles(f, big).bubbles.size(), 1u);  // only the 8-cell one
  BubbleOptions inside = paper;
  inside.reject_touching_roi = true;
  EXPECT_EQ(detect_bubbles(f, inside).bubbles.size(), 2u);  // the cut one goes
}

}  // namespace
}  // namespace vb::analysis
