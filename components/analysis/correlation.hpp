#pragma once
// The paper's measure of ordered bubbling (Guo et al., 2024, section 2.5, eq. 12): Pearson's
// correlation coefficient CC of the depth-averaged void fraction over the region of interest,
// between two instants two vibration periods apart.
#include <cstddef>
#include <span>
#include <vector>

#include "components/analysis/field2d.hpp"
#include "components/analysis/stats.hpp"

namespace vb::analysis {

// Eq. 12 over paired samples. NaN when either sample is uniform (CC is undefined; "uniform"
// includes variation at rounding level: rms deviation ≤ 16 ulp of the largest magnitude) or
// when there are fewer than 2 samples. Identical samples give exactly 1 and
// a sample and its negative exactly −1 (the two-pass sums are then equal up to sign and the
// denominator is sqrt(s·s) = s).
double pearson(std::span<const double> a, std::span<const double> b);

// Eq. 12 over the cells of `roi` (cell centre inside) of two fields on the same grid.
double correlation_coefficient(const Field2D& a, const Field2D& b, const Region& roi);

// The paper's protocol; the defaults are the paper's values.
struct CcProtocol {
  double lag = 0.4;      // s: two periods at 5 Hz
  double t_start = 2.0;  // s: analysis window; both frames of a pair lie inside it
  double t_end = 8.0;    // s
  int segments = 3;      // equal parts of [t_start, t_end]; a pair belongs to the part that
                         // holds its earlier frame (the last part is closed at t_end)
  Region roi = paper_region_of_interest();
  // A pair (t, t') is made with the frame nearest to t + lag, if |t' − (t + lag)| ≤ this.
  // 0 = half the median sampling interval of the frames in the window. Otherwise the earlier
  // frame is skipped and counted in skipped_no_partner.
  double match_tolerance = 0.0;  // s
};

struct CcPair {
  std::size_t first = 0, second = 0;  // frame indices
  double t_first = 0.0, t_second = 0.0;
  double cc = 0.0;
  int segment = 0;
};

struct CcSegment {
  double t_begin = 0.0, t_end = 0.0;  // s, span of the earlier frames' times
  std::size_t pairs = 0;
  double mean = 0.0;  // NaN when the segment has no pair
};

struct CcResult {
  std::vector<CcPair> pairs;
  std::vector<CcSegment> segments;
  // Over the means of the segments that have at least one pair: the paper's "CC" is
  // summary.mean, its error bar summary.std_sample (see Stats for why sample std).
  Stats summary;
  std::size_t frames_in_window = 0;
  std::size_t skipped_no_partner = 0;  // t + lag ≤ t_end but no frame close enough to it
  std::size_t skipped_degenerate = 0;  // a frame with zero variance in the region (CC undefined)
  double match_tolerance_used = 0.0;   // s
};

// `times` must be strictly increasing and as long as `frames`; every frame on the first
// frame's grid. Frames outside the window are ignored. Throws std::invalid_argument on bad
// input (including a region with no cell).
CcResult correlation_protocol(std::span<const Field2D> frames, std::span<const double> times,
                              const CcProtocol& protocol = {});

}  // namespace vb::analysis
