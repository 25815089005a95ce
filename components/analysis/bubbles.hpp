#pragma once
// Bubble size and horizontal spacing from depth-averaged void fraction (Guo et al., 2024,
// section 2.5): binarize at ε > 0.8, take the diameter of the circle of equal area, and the
// horizontal distance between the centres of neighbouring bubbles in one row.
#include <cstddef>
#include <span>
#include <vector>

#include "components/analysis/field2d.hpp"
#include "components/analysis/stats.hpp"

namespace vb::analysis {

// Four-connectivity (cells sharing an edge) is the default. On the paper's 2 mm cells a bubble
// is only 3–5 cells across, and in a staggered pattern the bubbles of neighbouring rows sit
// diagonally to each other; eight-connectivity would join two bubbles that merely touch at a
// cell corner, i.e. through one depth-averaged cell pair, into one. Eight stays selectable.
enum class Connectivity { four, eight };

struct BubbleOptions {
  Region roi = paper_region_of_interest();
  double threshold = 0.8;  // a cell is bubble when ε > threshold (the paper: 0.8; also 0.7, 0.9)
  Connectivity connectivity = Connectivity::four;
  // Smaller regions are not counted. 3 cells (d ≈ 3.9 mm on 2 mm cells, 8 particle
  // diameters) drops the one- and two-cell specks that depth averaging leaves, while keeping
  // the small end of the paper's free-bubbling sizes (7.8 ± 2.9 mm).
  int min_cells = 3;
  // A region with a cell in the first or last row or column of the region of interest is cut
  // by it (or by a side wall), so its area and centre are wrong: not counted.
  bool reject_touching_roi = true;
  // Bubbles whose vertical centres lie within this of the lowest bubble of a row join that
  // row (rows are built bottom-up over bubbles sorted by z). Bounding the row's span rather
  // than the gap between neighbours keeps a tilted chain of bubbles from becoming one row.
  // 0 = half the mean equivalent diameter of the frame's counted bubbles.
  double row_tolerance = 0.0;  // m
};

struct Bubble {
  std::size_t cells = 0;
  double area = 0.0;      // m²
  double diameter = 0.0;  // m, sqrt(4 area / π)
  double x = 0.0, z = 0.0;  // m, centroid (mean of the cell centres)
  int k_min = 0, k_max = 0, i_min = 0, i_max = 0;  // bounding box, inclusive, field indices
};

struct BubbleRow {
  double z = 0.0;                    // m, mean centroid height of the row's bubbles
  std::vector<std::size_t> bubbles;  // indices into FrameBubbles::bubbles, by increasing x
};

struct FrameBubbles {
  std::vector<Bubble> bubbles;  // counted bubbles, in label order (scan from bottom-left)
  std::vector<BubbleRow> rows;  // by increasing z
  std::vector<double> spacings;  // m, x distance between neighbours within each row
  std::size_t rejected_touching = 0;
  std::size_t rejected_small = 0;
  double row_tolerance_used = 0.0;  // m
};

// Connected regions with ε > threshold inside the region of interest, with their area,
// equivalent diameter and centroid; touching and small regions counted but not returned.
FrameBubbles detect_bubbles(const Field2D& f, const BubbleOptions& options = {});

// Group bubbles into rows by vertical centroid (see BubbleOptions::row_tolerance; here the
// tolerance is explicit and must be > 0).
std::vector<BubbleRow> group_rows(std::span<const Bubble> bubbles, double tolerance);

// x distances between neighbouring bubbles of each row (a row of n gives n − 1).
std::vector<double> horizontal_spacings(std::span<const Bubble> bubbles,
                                        std::span<const BubbleRow> rows);

struct BubbleSequenceResult {
  std::size_t frames = 0;  // frames in [t_start, t_end]
  Stats diameter;          // m, over every counted bubble of every frame
  Stats spacing;           // m, over every neighbour pair of every row of every frame
  Stats bubbles_per_frame;
  Stats bubbles_per_row;   // rows of at least one bubble
  std::size_t rejected_touching = 0, rejected_small = 0;
};

// detect_bubbles on every frame with t_start ≤ t ≤ t_end (the paper analyses t = 2–8 s), pooled.
BubbleSequenceResult analyse_bubble_sequence(std::span<const Field2D> frames,
                                             std::span<const double> times, double t_start,
                                             double t_end, const BubbleOptions& options = {});

}  // namespace vb::analysis
