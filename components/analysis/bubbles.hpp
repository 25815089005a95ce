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

// The defaults are what the paper states (section 2.5): ε > 0.8 on the depth-averaged map, the
// diameter of the circle of equal area, the spacing between neighbours in one row. Everything
// else is an option that the paper does not state, off by default:
//  - connectivity: the paper does not say; eight (cells touching at an edge or a corner) is
//    the usual labelling default. Four joins only through edges: on 2 mm cells a bubble is 3–5
//    cells across, and in a staggered pattern bubbles of neighbouring rows sit diagonally, so
//    eight can join two bubbles that touch at one corner.
//  - min_cells: smaller regions are not counted. 3 cells (d ≈ 3.9 mm, 8 particle diameters)
//    drops the one- and two-cell specks that depth averaging leaves.
//  - reject_touching_roi: a region with a cell in the first or last row or column of the region
//    is cut by it (or by a side wall), so its area and centre are wrong.
//  - roi: detection is restricted to a band of heights (by default the CC region of interest,
//    z = 64–126 mm; the freeboard above the bed would otherwise read as one huge bubble; the
//    paper does not say where it counted bubbles: --bubble-z-min/--bubble-z-max, or the sweep
//    file's bubble_z_min/bubble_z_max, set another band).
enum class Connectivity { four, eight };

struct BubbleOptions {
  Region roi = paper_region_of_interest();
  double threshold = 0.8;  // a cell is bubble when ε > threshold (the paper: 0.8; also 0.7, 0.9)
  Connectivity connectivity = Connectivity::eight;
  int min_cells = 1;
  bool reject_touching_roi = false;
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
