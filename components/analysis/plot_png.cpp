#include "components/analysis/plot_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "components/analysis/image.hpp"

namespace vb::analysis {

Rgb parse_hex_colour(const char* hex) {
  unsigned r = 0, g = 0, b = 0;
  char tail = 0;
  if (!hex || std::strlen(hex) != 7 || std::sscanf(hex, "#%2x%2x%2x%c", &r, &g, &b, &tail) != 3)
    throw std::invalid_argument(std::string("not a #rrggbb colour: '") + (hex ? hex : "") + "'");
  return {std::uint8_t(r), std::uint8_t(g), std::uint8_t(b)};
}

namespace {

constexpr Rgb kGridGrey{221, 221, 221}, kNoDataGrey{136, 136, 136};

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

// The SVG's markers (svg_plot.cpp), radius 3.5 SVG units, at (x, y) in canvas pixels.
void marker(RgbImage& img, const std::string& kind, double x, double y, double z, Rgb c) {
  const double r = 3.5 * z, e = r + z;
  if (kind == "square") fill_rect(img, int(std::lround(x - r)), int(std::lround(y - r)), int(std::lround(x + r)) + 1,
                                  int(std::lround(y + r)) + 1, c);
  else if (kind == "diamond") fill_polygon(img, {{x, y - e}, {x + e, y}, {x, y + e}, {x - e, y}}, c);
  else if (kind == "triangle") fill_polygon(img, {{x, y - e}, {x + e, y + r}, {x - e, y + r}}, c);
  else fill_disc(img, x, y, r, c);
}

void render_panel(RgbImage& img, const sweep::LinePlot& p, double left, double width, double height, int zoom) {
  const double z = zoom;
  const int s = zoom, lw = zoom;  // font scale and line width follow the zoom
  const sweep::PanelAxes ax = sweep::panel_axes(p, left, 0.0, width, height);
  // Panel geometry in SVG units, drawn at z pixels per unit.
  const double x0 = ax.x.p_lo, x1 = ax.x.p_hi, y0 = ax.y.p_lo, y1 = ax.y.p_hi;  // y0 bottom, y1 top
  auto X = [&](double u) { return u * z; };
  const int cap = kCapHeight * s;

  draw_text(img, int(X(left + width / 2)), int(X(7)), p.title, kBlack, s + 1, Align::centre);
  for (double t : sweep::ticks_every(ax.y.lo, ax.y.hi, ax.y.tick_step)) {
    const double py = ax.y.pixel(t);
    draw_line(img, X(x0), X(py), X(x1), X(py), kGridGrey, 1);
    draw_line(img, X(x0 - 5), X(py), X(x0), X(py), kBlack, lw);
    draw_text(img, int(X(x0 - 8)), int(X(py)) - cap / 2, label(t), kBlack, s, Align::right);
  }
  for (double t : sweep::ticks_every(ax.x.lo, ax.x.hi, ax.x.tick_step)) {
    const double px = ax.x.pixel(t);
    draw_line(img, X(px), X(y0), X(px), X(y0 + 5), kBlack, lw);
    draw_text(img, int(X(px)), int(X(y0 + 9)), label(t), kBlack, s, Align::centre);
  }
  stroke_rect(img, int(X(x0)), int(X(y1)), int(X(x1)) + 1, int(X(y0)) + 1, kBlack);
  stroke_rect(img, int(X(x0)) + 1, int(X(y1)) + 1, int(X(x1)), int(X(y0)), kBlack);
  draw_text(img, int(X((x0 + x1) / 2)), int(X(height - 16)), p.x_label, kBlack, s, Align::centre);
  draw_text_up(img, int(X(left + 12)), int(X((y0 + y1) / 2)), p.y_label, kBlack, s, Align::centre);

  bool any_point = false;
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const sweep::Series& sr = p.series[k];
    const Rgb colour = parse_hex_colour(sweep::series_colour(k));
    const std::string mk = sweep::series_marker(k);
    bool have_prev = false;
    double prev_x = 0, prev_y = 0;
    for (std::size_t i = 0; i < sr.x.size() && i < sr.y.size(); ++i) {
      if (!std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i])) continue;
      const double px = X(ax.x.pixel(sr.x[i])), py = X(ax.y.pixel(sr.y[i]));
      if (have_prev) draw_line(img, prev_x, prev_y, px, py, colour, lw + 1);
      have_prev = true, prev_x = px, prev_y = py;
    }
    for (std::size_t i = 0; i < sr.x.size() && i < sr.y.size(); ++i) {
      if (!std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i])) continue;
      any_point = true;
      const double px = X(ax.x.pixel(sr.x[i])), py = X(ax.y.pixel(sr.y[i]));
      if (i < sr.error.size() && std::isfinite(sr.error[i]) && sr.error[i] > 0) {
        const double a = X(ax.y.pixel(sr.y[i] - sr.error[i])), b = X(ax.y.pixel(sr.y[i] + sr.error[i]));
        draw_line(img, px, a, px, b, colour, lw);
        draw_line(img, px - 4 * z, a, px + 4 * z, a, colour, lw);
        draw_line(img, px - 4 * z, b, px + 4 * z, b, colour, lw);
      }
      marker(img, mk, px, py, z, colour);
    }
  }
  if (!any_point)
    draw_text(img, int(X((x0 + x1) / 2)), int(X((y0 + y1) / 2)) - cap / 2, "no data in any run", kNoDataGrey, s,
              Align::centre);
  // Legend, in the right margin, as the SVG's.
  double y = y1 + 12;
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const Rgb colour = parse_hex_colour(sweep::series_colour(k));
    draw_line(img, X(x1 + 8), X(y - 4), X(x1 + 28), X(y - 4), colour, lw + 1);
    marker(img, sweep::series_marker(k), X(x1 + 18), X(y - 4), z, colour);
    draw_text(img, int(X(x1 + 34)), int(X(y - 4)) - cap / 2, p.series[k].name, kBlack, s, Align::left);
    y += 15;
  }
}

}  // namespace

RgbImage render_plot(const std::vector<sweep::LinePlot>& panels, int panel_width, int height, int zoom) {
  if (panel_width < 1 || height < 1 || zoom < 1) throw std::invalid_argument("render_plot: sizes and zoom must be >= 1");
  const int n = int(std::max<std::size_t>(1, panels.size()));
  RgbImage img(panel_width * n * zoom, height * zoom, kWhite);
  for (std::size_t i = 0; i < panels.size(); ++i)
    render_panel(img, panels[i], double(i) * panel_width, panel_width, height, zoom);
  return img;
}

void write_plot_png(const std::filesystem::path& path, const std::vector<sweep::LinePlot>& panels, int panel_width,
                    int height, int zoom) {
  write_png(path, render_plot(panels, panel_width, height, zoom));
}

}  // namespace vb::analysis
