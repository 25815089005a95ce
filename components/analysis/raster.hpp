#pragma once
// A small RGB canvas for the pictures the analysis writes as PNG (annotated void-fraction
// frames, the sweep's figures): filled rectangles, lines, discs, polygons and text in a built-in
// 5 x 7 pixel bitmap font (ASCII 32-126, with descenders), drawn at an integer scale. Drawing
// clips at the canvas edge, so callers need not check bounds.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vb::analysis {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{255, 255, 255};
inline Rgb grey(std::uint8_t v) { return {v, v, v}; }

// Row-major, 3 bytes per pixel, row 0 at the top.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill = kWhite);
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  Rgb at(int x, int y) const {
    const std::size_t n = 3 * (std::size_t(y) * width + x);
    return {pixels[n], pixels[n + 1], pixels[n + 2]};
  }
  void set(int x, int y, Rgb c) {  // outside the canvas: nothing
    if (!inside(x, y)) return;
    const std::size_t n = 3 * (std::size_t(y) * width + x);
    pixels[n] = c.r, pixels[n + 1] = c.g, pixels[n + 2] = c.b;
  }
};

// Pixels [x0, x1) x [y0, y1).
void fill_rect(RgbImage& img, int x0, int y0, int x1, int y1, Rgb c);
// The outline of [x0, x1) x [y0, y1), one pixel wide, inside that rectangle.
void stroke_rect(RgbImage& img, int x0, int y0, int x1, int y1, Rgb c);
// A straight line between pixel centres (x0, y0) and (x1, y1), `width` pixels thick.
void draw_line(RgbImage& img, double x0, double y0, double x1, double y1, Rgb c, int width = 1);
// Every pixel whose centre lies within `r` of (cx, cy).
void fill_disc(RgbImage& img, double cx, double cy, double r, Rgb c);
// Every pixel whose centre lies inside the polygon (even-odd rule).
void fill_polygon(RgbImage& img, const std::vector<std::pair<double, double>>& points, Rgb c);

// The font: each glyph is 5 columns x 9 rows (rows 0-6 above the baseline, 7-8 descenders),
// advancing 6 columns; `scale` multiplies everything.
inline constexpr int kGlyphWidth = 5, kGlyphHeight = 9, kGlyphAdvance = 6, kCapHeight = 7;
// Bit 4 of row r is the glyph's leftmost column; nullptr for a character the font lacks
// (drawn as an outlined box).
const std::uint8_t* glyph_rows(char c);
int text_width(const std::string& text, int scale = 1);
inline int text_height(int scale = 1) { return kGlyphHeight * scale; }

enum class Align { left, centre, right };
// Horizontal text: `y` is the top of the capitals, `x` the left end, centre or right end.
void draw_text(RgbImage& img, int x, int y, const std::string& text, Rgb c, int scale = 1, Align align = Align::left);
// Text turned 90 degrees anticlockwise (reading upwards), as a y axis label: `x` is the left
// edge of the capitals (their top once turned), `y` the position along the text per `align`
// (left = the text starts at y and runs up).
void draw_text_up(RgbImage& img, int x, int y, const std::string& text, Rgb c, int scale = 1, Align align = Align::centre);

}  // namespace vb::analysis
