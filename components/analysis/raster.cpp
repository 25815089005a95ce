#include "components/analysis/raster.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vb::analysis {

RgbImage::RgbImage(int w, int h, Rgb fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("RgbImage: negative size");
  pixels.resize(3 * std::size_t(w) * std::size_t(h));
  for (std::size_t n = 0; n < pixels.size(); n += 3) pixels[n] = fill.r, pixels[n + 1] = fill.g, pixels[n + 2] = fill.b;
}

void fill_rect(RgbImage& img, int x0, int y0, int x1, int y1, Rgb c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, img.width), y1 = std::min(y1, img.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) img.set(x, y, c);
}

void stroke_rect(RgbImage& img, int x0, int y0, int x1, int y1, Rgb c) {
  if (x1 <= x0 || y1 <= y0) return;
  fill_rect(img, x0, y0, x1, y0 + 1, c);
  fill_rect(img, x0, y1 - 1, x1, y1, c);
  fill_rect(img, x0, y0, x0 + 1, y1, c);
  fill_rect(img, x1 - 1, y0, x1, y1, c);
}

void draw_line(RgbImage& img, double x0, double y0, double x1, double y1, Rgb c, int width) {
  // Sample the segment at least once per pixel along its longer extent and stamp a square of
  // `width` pixels at each sample: thick lines without gaps, no anti-aliasing (exact greys).
  const double len = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  const int steps = std::max(1, int(std::ceil(len)));
  const int lo = -(width - 1) / 2, hi = width / 2;
  for (int s = 0; s <= steps; ++s) {
    const double f = double(s) / steps;
    const int x = int(std::lround(x0 + f * (x1 - x0))), y = int(std::lround(y0 + f * (y1 - y0)));
    for (int dy = lo; dy <= hi; ++dy)
      for (int dx = lo; dx <= hi; ++dx) img.set(x + dx, y + dy, c);
  }
}

void fill_disc(RgbImage& img, double cx, double cy, double r, Rgb c) {
  // Coordinates are pixel indices, as draw_line's, so a marker sits centred on its line.
  for (int y = int(std::floor(cy - r)); y <= int(std::ceil(cy + r)); ++y)
    for (int x = int(std::floor(cx - r)); x <= int(std::ceil(cx + r)); ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) img.set(x, y, c);
}

void fill_polygon(RgbImage& img, const std::vector<std::pair<double, double>>& p, Rgb c) {
  if (p.size() < 3) return;
  double xlo = p[0].first, xhi = xlo, ylo = p[0].second, yhi = ylo;
  for (const auto& [x, y] : p) xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
  for (int y = int(std::floor(ylo)); y <= int(std::ceil(yhi)); ++y)
    for (int x = int(std::floor(xlo)); x <= int(std::ceil(xhi)); ++x) {
      bool in = false;
      for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
        const auto [xi, yi] = p[i];
        const auto [xj, yj] = p[j];
        if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
      }
      if (in) img.set(x, y, c);
    }
}

int text_width(const std::string& text, int scale) {
  if (text.empty()) return 0;
  return (int(text.size()) * kGlyphAdvance - 1) * scale;
}

namespace {

// Calls ink(gx, gy) for every inked pixel of `text` in text coordinates (gx along the text,
// gy down from the top of the capitals), each font pixel a scale x scale block.
template <class Ink>
void for_each_ink(const std::string& text, int scale, Ink ink) {
  for (std::size_t n = 0; n < text.size(); ++n) {
    const int left = int(n) * kGlyphAdvance * scale;
    const std::uint8_t* rows = glyph_rows(text[n]);
    for (int r = 0; r < kGlyphHeight; ++r)
      for (int col = 0; col < kGlyphWidth; ++col) {
        // A character the font lacks is drawn as the outline of a box, visibly not a space.
        const bool on = rows ? (rows[r] >> (kGlyphWidth - 1 - col)) & 1u
                             : (r < kCapHeight && (r == 0 || r == kCapHeight - 1 || col == 0 || col == kGlyphWidth - 1));
        if (!on) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) ink(left + col * scale + dx, r * scale + dy);
      }
  }
}

int aligned_start(int at, int width, Align a) {
  return a == Align::left ? at : a == Align::centre ? at - width / 2 : at - width;
}

}  // namespace

void draw_text(RgbImage& img, int x, int y, const std::string& text, Rgb c, int scale, Align align) {
  const int x0 = aligned_start(x, text_width(text, scale), align);
  for_each_ink(text, scale, [&](int gx, int gy) { img.set(x0 + gx, y + gy, c); });
}

void draw_text_up(RgbImage& img, int x, int y, const std::string& text, Rgb c, int scale, Align align) {
  // Turned anticlockwise: along the text is up the image, down the glyph is right.
  const int w = text_width(text, scale);
  const int y0 = align == Align::left ? y : align == Align::centre ? y + w / 2 : y + w;
  for_each_ink(text, scale, [&](int gx, int gy) { img.set(x + gy, y0 - gx, c); });
}

}  // namespace vb::analysis
