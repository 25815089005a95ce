#include "components/analysis/bubbles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vb::analysis {

FrameBubbles detect_bubbles(const Field2D& f, const BubbleOptions& o) {
  if (o.min_cells < 1) throw std::invalid_argument("detect_bubbles: min_cells must be >= 1");
  if (o.row_tolerance < 0.0) throw std::invalid_argument("detect_bubbles: row_tolerance < 0");
  const CellBox b = cells_in(f, o.roi);
  if (b.empty()) throw std::invalid_argument("detect_bubbles: no cell in the region");
  const int rows = b.rows(), cols = b.cols();
  auto local = [&](int k, int i) { return std::size_t(k) * cols + i; };

  std::vector<char> wet(std::size_t(rows) * cols);  // bubble cell?
  for (int k = 0; k < rows; ++k)
    for (int i = 0; i < cols; ++i) wet[local(k, i)] = f(b.k_begin + k, b.i_begin + i) > o.threshold;

  static constexpr int d4[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  static constexpr int d8[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  const int nn = o.connectivity == Connectivity::four ? 4 : 8;
  const auto& dirs = o.connectivity == Connectivity::four ? d4 : d8;

  FrameBubbles out;
  std::vector<char> seen(wet.size(), 0);
  std::vector<std::pair<int, int>> stack;
  for (int k0 = 0; k0 < rows; ++k0)
    for (int i0 = 0; i0 < cols; ++i0) {
      if (!wet[local(k0, i0)] || seen[local(k0, i0)]) continue;
      // Flood fill with an explicit stack (a bubble can be thousands of cells on a fine grid).
      Bubble bub;
      bub.k_min = bub.k_max = k0;
      bub.i_min = bub.i_max = i0;
      double sx = 0.0, sz = 0.0;
      seen[local(k0, i0)] = 1;
      stack.assign(1, {k0, i0});
      while (!stack.empty()) {
        const auto [k, i] = stack.back();
        stack.pop_back();
        ++bub.cells;
        sx += i;
        sz += k;
        bub.k_min = std::min(bub.k_min, k);
        bub.k_max = std::max(bub.k_max, k);
        bub.i_min = std::min(bub.i_min, i);
        bub.i_max = std::max(bub.i_max, i);
        for (int d = 0; d < nn; ++d) {
          const int kk = k + dirs[d][0], ii = i + dirs[d][1];
          if (kk < 0 || kk >= rows || ii < 0 || ii >= cols) continue;
          const std::size_t c = local(kk, ii);
          if (!wet[c] || seen[c]) continue;
          seen[c] = 1;
          stack.push_back({kk, ii});
        }
      }
      const bool touching = bub.k_min == 0 || bub.i_min == 0 || bub.k_max == rows - 1 ||
                            bub.i_max == cols - 1;
      if (o.reject_touching_roi && touching) {
        ++out.rejected_touching;
        continue;
      }
      if (bub.cells < std::size_t(o.min_cells)) {
        ++out.rejected_small;
        continue;
      }
      bub.k_min += b.k_begin;
      bub.k_max += b.k_begin;
      bub.i_min += b.i_begin;
      bub.i_max += b.i_begin;
      bub.area = double(bub.cells) * f.dx * f.dz;
      bub.diameter = std::sqrt(4.0 * bub.area / std::numbers::pi);
      bub.x = f.x_centre(b.i_begin) + sx / double(bub.cells) * f.dx;
      bub.z = f.z_centre(b.k_begin) + sz / double(bub.cells) * f.dz;
      out.bubbles.push_back(bub);
    }

  if (!out.bubbles.empty()) {
    double tol = o.row_tolerance;
    if (tol == 0.0) {
      double sum = 0.0;
      for (const auto& bb : out.bubbles) sum += bb.diameter;
      tol = 0.5 * sum / double(out.bubbles.size());
    }
    out.row_tolerance_used = tol;
    out.rows = group_rows(out.bubbles, tol);
    out.spacings = horizontal_spacings(out.bubbles, out.rows);
  }
  return out;
}

std::vector<BubbleRow> group_rows(std::span<const Bubble> bubbles, double tolerance) {
  if (!(tolerance > 0.0)) throw std::invalid_argument("group_rows: tolerance must be > 0");
  std::vector<std::size_t> order(bubbles.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // Ties in z broken by x, then index, so the grouping never depends on the sort's whims.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (bubbles[a].z != bubbles[b].z) return bubbles[a].z < bubbles[b].z;
    if (bubbles[a].x != bubbles[b].x) return bubbles[a].x < bubbles[b].x;
    return a < b;
  });
  std::vector<BubbleRow> rows;
  double row_base = 0.0;
  for (std::size_t idx : order) {
    // The relative slack absorbs rounding in centroids that are equal on paper.
    if (rows.empty() || bubbles[idx].z - row_base > tolerance * (1.0 + 1e-12)) {
      rows.emplace_back();
      row_base = bubbles[idx].z;
    }
    rows.back().bubbles.push_back(idx);
  }
  for (auto& r : rows) {
    std::sort(r.bubbles.begin(), r.bubbles.end(), [&](std::size_t a, std::size_t b) {
      return bubbles[a].x != bubbles[b].x ? bubbles[a].x < bubbles[b].x : a < b;
    });
    double sz = 0.0;
    for (auto i : r.bubbles) sz += bubbles[i].z;
    r.z = sz / double(r.bubbles.size());
  }
  return rows;
}

std::vector<double> horizontal_spacings(std::span<const Bubble> bubbles,
                                        std::span<const BubbleRow> rows) {
  std::vector<double> out;
  for (const auto& r : rows)
    for (std::size_t n = 1; n < r.bubbles.size(); ++n) {
      const std::size_t a = r.bubbles[n - 1], b = r.bubbles[n];
      if (a >= bubbles.size() || b >= bubbles.size())
        throw std::invalid_argument("horizontal_spacings: row refers to bubble " +
                                    std::to_string(std::max(a, b)) + " of " +
                                    std::to_string(bubbles.size()));
      out.push_back(std::abs(bubbles[b].x - bubbles[a].x));
    }
  return out;
}

BubbleSequenceResult analyse_bubble_sequence(std::span<const Field2D> frames,
                                             std::span<const double> times, double t_start,
                                             double t_end, const BubbleOptions& o) {
  if (frames.size() != times.size())
    throw std::invalid_argument("analyse_bubble_sequence: " + std::to_string(frames.size()) +
                                " frames but " + std::to_string(times.size()) + " times");
  // Times read back from files are rarely exact (2.0 s may read 1.9999999999), hence a slack.
  const double slack = 1e-7 * std::max(1.0, std::abs(t_end));
  std::vector<double> diameters, spacings, per_frame, per_row;
  BubbleSequenceResult r;
  for (std::size_t n = 0; n < frames.size(); ++n) {
    if (times[n] < t_start - slack || times[n] > t_end + slack) continue;
    ++r.frames;
    const FrameBubbles fb = detect_bubbles(frames[n], o);
    for (const auto& b : fb.bubbles) diameters.push_back(b.diameter);
    spacings.insert(spacings.end(), fb.spacings.begin(), fb.spacings.end());
    per_frame.push_back(double(fb.bubbles.size()));
    for (const auto& row : fb.rows) per_row.push_back(double(row.bubbles.size()));
    r.rejected_touching += fb.rejected_touching;
    r.rejected_small += fb.rejected_small;
  }
  r.diameter = describe(diameters);
  r.spacing = describe(spacings);
  r.bubbles_per_frame = describe(per_frame);
  r.bubbles_per_row = describe(per_row);
  return r;
}

}  // namespace vb::analysis
