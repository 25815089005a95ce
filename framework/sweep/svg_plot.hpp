#pragma once
// Line plots with error bars as SVG, written by hand (no plotting library): axes with ticks and
// labels, one polyline per series with markers and ± error bars, a legend. Enough for the
// sweep's figures (CC against amplitude per method, the paper's Fig. 8; bubble diameter and
// spacing per method, Fig. 9).
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace vb::sweep {

struct Series {
  std::string name;
  std::vector<double> x, y, error;  // error: half-length of the bar (NaN or absent: no bar)
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  // Axis ranges; NaN = from the data (with error bars), padded by 5 % and widened to ticks.
  static constexpr double auto_range = std::numeric_limits<double>::quiet_NaN();
  double x_min = auto_range, x_max = auto_range, y_min = auto_range, y_max = auto_range;
};

// A linear axis: data range [lo, hi] onto pixels [p_lo, p_hi] (p_hi < p_lo for an upward y).
struct Axis {
  double lo = 0.0, hi = 1.0;
  double p_lo = 0.0, p_hi = 1.0;
  double tick_step = 0.2;
  double pixel(double v) const { return p_lo + (v - lo) / (hi - lo) * (p_hi - p_lo); }
};

// Tick values: multiples of 1, 2 or 5 x 10^k, about `target` of them, covering [lo, hi].
double nice_step(double lo, double hi, int target = 5);
std::vector<double> nice_ticks(double lo, double hi, int target = 5);
// The multiples of `step` in [lo, hi], rounded to 12 digits.
std::vector<double> ticks_every(double lo, double hi, double step);

// Series k's colour ("#rrggbb") and marker ("circle", "square", "diamond", "triangle"), shared
// by every rendering of a plot (SVG here, PNG in components/analysis/plot_png.hpp).
const char* series_colour(std::size_t k);
const char* series_marker(std::size_t k);

// The axes a panel of `width` x `height` pixels at (left, top) gets for `plot` (ranges resolved,
// margins for labels taken off).
struct PanelAxes {
  Axis x, y;
};
PanelAxes panel_axes(const LinePlot& plot, double left, double top, double width, double height);

// Panels side by side, each `panel_width` x `height` pixels.
std::string render_svg(const std::vector<LinePlot>& panels, int panel_width = 480, int height = 360);
// Throws std::runtime_error when the file cannot be written.
void write_svg(const std::string& path, const std::vector<LinePlot>& panels, int panel_width = 480, int height = 360);

}  // namespace vb::sweep
