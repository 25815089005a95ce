#include "framework/sweep/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace vb::sweep {

double nice_step(double lo, double hi, int target) {
  if (!(hi > lo)) return 1.0;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw * (1 - 1e-9)) return m * mag;
  return 10.0 * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target) { return ticks_every(lo, hi, nice_step(lo, hi, target)); }

std::vector<double> ticks_every(double lo, double hi, double step) {
  if (!(hi > lo) || !(step > 0)) return {lo};
  std::vector<double> out;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int k = 0;; ++k) {
    double t = first + k * step;
    if (t > hi + 1e-9 * step) break;
    // 0.2 + 2 * 0.2 is 0.6000000000000001: round to 12 digits so ticks are the round numbers.
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", std::abs(t) < 1e-12 * step ? 0.0 : t);
    out.push_back(std::strtod(buf, nullptr));
  }
  return out;
}

const char* series_colour(std::size_t k) {
  static const char* const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return colours[k % 8];
}
const char* series_marker(std::size_t k) {
  static const char* const markers[] = {"circle", "square", "diamond", "triangle"};
  return markers[k % 4];
}

namespace {

// The right margin holds the legend, outside the data.
constexpr double kMarginLeft = 62, kMarginRight = 100, kMarginTop = 30, kMarginBottom = 46;

// Data range of the plot along x (use_x) or y with error bars; NaN values skipped.
void data_range(const LinePlot& p, bool use_x, double& lo, double& hi) {
  lo = INFINITY, hi = -INFINITY;
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double e = i < s.error.size() && std::isfinite(s.error[i]) ? s.error[i] : 0.0;
      const double a = use_x ? s.x[i] : s.y[i] - e, b = use_x ? s.x[i] : s.y[i] + e;
      lo = std::min(lo, a), hi = std::max(hi, b);
    }
  if (!(hi >= lo)) lo = 0.0, hi = 1.0;
  if (hi == lo) lo -= std::max(0.5, std::abs(lo) * 0.1), hi += std::max(0.5, std::abs(hi) * 0.1);
}

void resolve(double want_lo, double want_hi, double data_lo, double data_hi, Axis& a) {
  const double pad = 0.05 * (data_hi - data_lo);
  a.lo = std::isnan(want_lo) ? data_lo - pad : want_lo;
  a.hi = std::isnan(want_hi) ? data_hi + pad : want_hi;
  if (!(a.hi > a.lo)) a.hi = a.lo + 1.0;
  // Widen an automatic end to the next tick, so the axis ends on a labelled value.
  a.tick_step = nice_step(a.lo, a.hi);
  if (std::isnan(want_lo)) a.lo = std::floor(a.lo / a.tick_step + 1e-9) * a.tick_step;
  if (std::isnan(want_hi)) a.hi = std::ceil(a.hi / a.tick_step - 1e-9) * a.tick_step;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}
std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}
std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string marker(const std::string& kind, double x, double y, const char* colour) {
  const double r = 3.5;
  if (kind == "square")
    return "<rect x=\"" + num(x - r) + "\" y=\"" + num(y - r) + "\" width=\"" + num(2 * r) + "\" height=\"" +
           num(2 * r) + "\" fill=\"" + colour + "\"/>\n";
  if (kind == "diamond")
    return "<polygon points=\"" + num(x) + "," + num(y - r - 1) + " " + num(x + r + 1) + "," + num(y) + " " + num(x) +
           "," + num(y + r + 1) + " " + num(x - r - 1) + "," + num(y) + "\" fill=\"" + colour + "\"/>\n";
  if (kind == "triangle")
    return "<polygon points=\"" + num(x) + "," + num(y - r - 1) + " " + num(x + r + 1) + "," + num(y + r) + " " +
           num(x - r - 1) + "," + num(y + r) + "\" fill=\"" + colour + "\"/>\n";
  return "<circle cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"" + num(r) + "\" fill=\"" + colour + "\"/>\n";
}

std::string line(double x1, double y1, double x2, double y2, const std::string& style) {
  return "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" + num(y2) + "\" " + style +
         "/>\n";
}
std::string text(double x, double y, const std::string& s, const std::string& attrs) {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" " + attrs + ">" + escape(s) + "</text>\n";
}

std::string render_panel(const LinePlot& p, double left, double top, double width, double height) {
  const PanelAxes ax = panel_axes(p, left, top, width, height);
  const double x0 = ax.x.p_lo, x1 = ax.x.p_hi, y0 = ax.y.p_lo, y1 = ax.y.p_hi;  // y0 bottom, y1 top
  std::string o;
  o += text(left + width / 2, top + 18, p.title, "text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\"");
  o += "<rect x=\"" + num(x0) + "\" y=\"" + num(y1) + "\" width=\"" + num(x1 - x0) + "\" height=\"" + num(y0 - y1) +
       "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double t : ticks_every(ax.x.lo, ax.x.hi, ax.x.tick_step)) {
    const double px = ax.x.pixel(t);
    o += line(px, y0, px, y0 + 5, "stroke=\"black\"");
    o += text(px, y0 + 18, label(t), "text-anchor=\"middle\" font-size=\"11\"");
  }
  for (double t : ticks_every(ax.y.lo, ax.y.hi, ax.y.tick_step)) {
    const double py = ax.y.pixel(t);
    o += line(x0 - 5, py, x0, py, "stroke=\"black\"");
    o += line(x0, py, x1, py, "stroke=\"#dddddd\" stroke-width=\"0.5\"");
    o += text(x0 - 8, py + 4, label(t), "text-anchor=\"end\" font-size=\"11\"");
  }
  o += text((x0 + x1) / 2, top + height - 8, p.x_label, "text-anchor=\"middle\" font-size=\"12\"");
  const double ly = (y0 + y1) / 2, lx = left + 16;
  o += "<text x=\"" + num(lx) + "\" y=\"" + num(ly) + "\" text-anchor=\"middle\" font-size=\"12\" transform=\"rotate(-90 " +
       num(lx) + " " + num(ly) + ")\">" + escape(p.y_label) + "</text>\n";

  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const Series& s = p.series[k];
    const char* colour = series_colour(k);
    const std::string mk = series_marker(k);
    o += "<g class=\"series\" data-name=\"" + escape(s.name) + "\">\n";
    std::string pts;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      pts += (pts.empty() ? "" : " ") + num(ax.x.pixel(s.x[i])) + "," + num(ax.y.pixel(s.y[i]));
    }
    if (!pts.empty())
      o += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\"/>\n";
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double px = ax.x.pixel(s.x[i]), py = ax.y.pixel(s.y[i]);
      if (i < s.error.size() && std::isfinite(s.error[i]) && s.error[i] > 0) {
        const double a = ax.y.pixel(s.y[i] - s.error[i]), b = ax.y.pixel(s.y[i] + s.error[i]);
        const std::string st = std::string("stroke=\"") + colour + "\" class=\"error-bar\"";
        o += line(px, a, px, b, st);
        o += line(px - 4, a, px + 4, a, st);
        o += line(px - 4, b, px + 4, b, st);
      }
      o += marker(mk, px, py, colour);
    }
    o += "</g>\n";
  }
  // An empty panel says so, rather than looking like a failed drawing.
  bool any_point = false;
  for (const Series& s : p.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) any_point = any_point || (std::isfinite(s.x[i]) && std::isfinite(s.y[i]));
  if (!any_point)
    o += text((x0 + x1) / 2, (y0 + y1) / 2, "no data in any run", "text-anchor=\"middle\" font-size=\"13\" fill=\"#888888\" class=\"no-data\"");
  // Legend, in the right margin.
  double y = y1 + 12;
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const char* colour = series_colour(k);
    o += line(x1 + 8, y - 4, x1 + 28, y - 4, std::string("stroke=\"") + colour + "\" stroke-width=\"1.5\"");
    o += marker(series_marker(k), x1 + 18, y - 4, colour);
    o += text(x1 + 34, y, p.series[k].name, "font-size=\"11\"");
    y += 15;
  }
  return o;
}

}  // namespace

PanelAxes panel_axes(const LinePlot& p, double left, double top, double width, double height) {
  PanelAxes a;
  double lo, hi;
  data_range(p, true, lo, hi);
  resolve(p.x_min, p.x_max, lo, hi, a.x);
  data_range(p, false, lo, hi);
  resolve(p.y_min, p.y_max, lo, hi, a.y);
  a.x.p_lo = left + kMarginLeft;
  a.x.p_hi = left + width - kMarginRight;
  a.y.p_lo = top + height - kMarginBottom;  // the bottom of the panel: y grows downwards in SVG
  a.y.p_hi = top + kMarginTop;
  return a;
}

std::string render_svg(const std::vector<LinePlot>& panels, int panel_width, int height) {
  const int width = panel_width * int(std::max<std::size_t>(1, panels.size()));
  std::string o = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                  std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " +
                  std::to_string(width) + " " + std::to_string(height) + "\" font-family=\"sans-serif\">\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (std::size_t i = 0; i < panels.size(); ++i)
    o += render_panel(panels[i], double(i) * panel_width, 0.0, panel_width, height);
  o += "</svg>\n";
  return o;
}

void write_svg(const std::string& path, const std::vector<LinePlot>& panels, int panel_width, int height) {
  std::ofstream f(path, std::ios::trunc);
  if (!f) throw std::runtime_error("cannot open " + path);
  f << render_svg(panels, panel_width, height);
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace vb::sweep
