// Greyscale pictures, annotated frames and strips, the raster canvas and its font, the PNG
// encoder and the PNG figures (components/analysis).
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/analysis/image.hpp"
#include "components/analysis/paper_table.hpp"
#include "components/analysis/plot_png.hpp"
#include "components/analysis/raster.hpp"

using namespace vb::analysis;
namespace fs = std::filesystem;

namespace {

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t(b.at(at)) << 24 | std::uint32_t(b.at(at + 1)) << 16 |
         std::uint32_t(b.at(at + 2)) << 8 | std::uint32_t(b.at(at + 3));
}

struct Decoded {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;  // channels bytes per pixel
  std::size_t idat_bytes = 0;
};

// A reader for what encode_png writes, on zlib's own inflate: it checks the signature, every
// chunk's CRC, IHDR, inflates the IDAT stream (zlib checks its header and Adler-32) and undoes
// filter 0.
Decoded decode(const std::vector<std::uint8_t>& png) {
  const std::vector<std::uint8_t> sig = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_TRUE(std::equal(sig.begin(), sig.end(), png.begin()));
  Decoded img;
  std::vector<std::uint8_t> z;
  std::vector<std::string> order;
  std::size_t pos = 8;
  while (pos < png.size()) {
    const std::uint32_t len = be32(png, pos);
    const std::string type(png.begin() + pos + 4, png.begin() + pos + 8);
    order.push_back(type);
    EXPECT_EQ(be32(png, pos + 8 + len), ::crc32(0L, png.data() + pos + 4, len + 4)) << type;
    const std::uint8_t* d = png.data() + pos + 8;
    if (type == "IHDR") {
      EXPECT_EQ(len, 13u);
      img.width = int(be32(png, pos + 8));
      img.height = int(be32(png, pos + 12));
      EXPECT_EQ(d[8], 8);  // bit depth
      EXPECT_TRUE(d[9] == 0 || d[9] == 2) << "colour type " << int(d[9]);
      img.channels = d[9] == 2 ? 3 : 1;
      EXPECT_EQ(d[10], 0);  // deflate
      EXPECT_EQ(d[11], 0);  // adaptive filtering
      EXPECT_EQ(d[12], 0);  // no interlace
    } else if (type == "IDAT") {
      z.insert(z.end(), d, d + len);
    }
    pos += 12 + len;
  }
  EXPECT_EQ(pos, png.size());
  EXPECT_EQ(order.front(), "IHDR");
  EXPECT_EQ(order.back(), "IEND");
  img.idat_bytes = z.size();

  const std::size_t row = std::size_t(img.width) * img.channels;
  std::vector<std::uint8_t> raw((row + 1) * img.height + 1);  // one spare byte: a longer stream fails below
  uLongf got = raw.size();
  EXPECT_EQ(uncompress(raw.data(), &got, z.data(), uLong(z.size())), Z_OK);
  EXPECT_EQ(got, (row + 1) * img.height);
  for (int r = 0; r < img.height; ++r) {
    EXPECT_EQ(raw.at(std::size_t(r) * (row + 1)), 0) << "filter type of row " << r;
    auto first = raw.begin() + std::ptrdiff_t(r * (row + 1) + 1);
    img.pixels.insert(img.pixels.end(), first, first + std::ptrdiff_t(row));
  }
  return img;
}

Field2D ramp(double x0 = 0.0, double z0 = 0.0) {
  // 5 × 4 cells of 2 mm; ε rises with z and with x.
  Field2D f = Field2D::filled(5, 4, x0, z0, 0.002, 0.002);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 5; ++i) f(k, i) = 0.4 + 0.15 * k + 0.01 * i;
  return f;
}

// The grey the picture must show for ε, written from the definition (ε_min black, 1 white).
int expected_grey(double e, double eps_min) {
  const double s = std::min(1.0, std::max(0.0, (e - eps_min) / (1.0 - eps_min)));
  return int(std::floor(255.0 * s + 0.5));
}

int ink_count(const GreyImage& g, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int r = y0; r < y1; ++r)
    for (int c = x0; c < x1; ++c) n += g(r, c) == 0;
  return n;
}

}  // namespace

TEST(AnalysisImage, VoidFractionMapsToGreyWithBubblesBrightAndZUp) {
  Field2D f = Field2D::filled(3, 2, 0.0, 0.0, 0.002, 0.002, 0.5);
  f(1, 0) = 1.0;   // top-left in the picture
  f(0, 2) = 0.75;  // bottom-right: halfway → 128 (127.5 rounded away from zero)
  f(1, 2) = 0.2;   // below eps_min: clamped to black
  f(1, 1) = 1.3;   // above 1: clamped to white
  GreyscaleOptions o;
  o.eps_min = 0.5;
  const GreyImage img = greyscale_image(f, o);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(img(0, 0), 255);
  EXPECT_EQ(img(0, 1), 255);
  EXPECT_EQ(img(0, 2), 0);
  EXPECT_EQ(img(1, 0), 0);
  EXPECT_EQ(img(1, 2), 128);
  EXPECT_EQ(grey_level(std::nan(""), 0.5), 0);
}

TEST(AnalysisImage, UpscaleAndRegionSelectCellsAndReplicatePixels) {
  const Field2D f = ramp();
  GreyscaleOptions o;
  o.upscale = 3;
  o.region = Region{0.002, 0.006};  // rows k = 1, 2
  const GreyImage img = greyscale_image(f, o);
  ASSERT_EQ(img.width, 15);
  ASSERT_EQ(img.height, 6);
  const GreyImage one = greyscale_image(f, GreyscaleOptions{o.eps_min, 1, o.region});
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 15; ++c) EXPECT_EQ(img(r, c), one(r / 3, c / 3));
  EXPECT_GT(one(0, 0), one(1, 0));  // top row is the higher, more void one
  EXPECT_THROW(greyscale_image(f, GreyscaleOptions{0.37, 0, {}}), std::invalid_argument);
}

TEST(AnalysisImage, FontHasEveryPrintableCharacterAndTheyDiffer) {
  std::set<std::vector<std::uint8_t>> seen;
  for (int c = 32; c < 127; ++c) {
    const std::uint8_t* rows = glyph_rows(char(c));
    ASSERT_NE(rows, nullptr) << "no glyph for '" << char(c) << "'";
    std::vector<std::uint8_t> bits(rows, rows + kGlyphHeight);
    for (auto b : bits) EXPECT_LT(b, 1u << kGlyphWidth) << char(c);
    EXPECT_TRUE(seen.insert(bits).second) << "glyph of '" << char(c) << "' repeats another";
  }
  EXPECT_EQ(glyph_rows('\t'), nullptr);
  EXPECT_EQ(text_width("ab", 2), (2 * 6 - 1) * 2);
}

TEST(AnalysisImage, TextDrawsTheGlyphScaledAndTurned) {
  // 'L' is a vertical stroke with a foot: columns 0 of rows 0-6 and row 6 of every column.
  RgbImage img(20, 20, kWhite);
  draw_text(img, 2, 3, "L", kBlack, 2);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      const int gx = (x - 2) / 2, gy = (y - 3) / 2;
      const bool in = x >= 2 && y >= 3 && gx < 5 && gy < 7;
      const bool ink = in && (gx == 0 || gy == 6);
      EXPECT_EQ(img.at(x, y) == kBlack, ink) << x << "," << y;
    }
  // Turned anticlockwise, reading upwards: glyph rows run rightwards from x = 4, glyph
  // columns upwards from y = 15.
  RgbImage up(20, 20, kWhite);
  draw_text_up(up, 4, 15, "L", kBlack, 1, Align::left);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      const int gy = x - 4, gx = 15 - y;  // glyph row from the left edge, glyph column up from y = 15
      const bool ink = gy >= 0 && gy < 7 && gx >= 0 && gx < 5 && (gx == 0 || gy == 6);
      EXPECT_EQ(up.at(x, y) == kBlack, ink) << x << "," << y;
    }
}

TEST(AnalysisImage, CanvasShapesCoverTheirPixelsAndClip) {
  RgbImage img(10, 8, kWhite);
  const Rgb red{255, 0, 0};
  fill_rect(img, -3, 2, 4, 100, red);  // clipped to x 0-3, y 2-7
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_EQ(img.at(x, y) == red, x < 4 && y >= 2) << x << "," << y;
  RgbImage d(11, 11, kWhite);
  fill_disc(d, 5, 5, 2.0, red);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 11; ++x) EXPECT_EQ(d.at(x, y) == red, (x - 5) * (x - 5) + (y - 5) * (y - 5) <= 4);
  RgbImage l(10, 10, kWhite);
  draw_line(l, 1, 1, 8, 8, red, 1);
  for (int k = 1; k <= 8; ++k) EXPECT_EQ(l.at(k, k), red);
  EXPECT_EQ(l.at(8, 1), kWhite);
  EXPECT_EQ(parse_hex_colour("#1f77b4"), (Rgb{0x1f, 0x77, 0xb4}));
  EXPECT_THROW(parse_hex_colour("1f77b4"), std::invalid_argument);
  EXPECT_THROW(parse_hex_colour("#1f77b"), std::invalid_argument);
}

TEST(AnalysisImage, FrameShowsTheCellsScaledUpInsideABlackBorder) {
  const Field2D f = ramp(0.100, 0.064);
  const double t = 0.12;
  FrameFigureLayout L;
  const GreyImage img = frame_figure(std::span(&f, 1), std::span(&t, 1), {}, &L);
  // Automatic: the longer side (5 cells) within 400 px, at most 16 px per cell.
  ASSERT_EQ(L.upscale, 16);
  ASSERT_EQ(L.plot_width, 80);
  ASSERT_EQ(L.plot_height, 64);
  const int left = L.plot_left.at(0), top = L.plot_top;
  for (int r = 0; r < 64; ++r)
    for (int c = 0; c < 80; ++c) {
      const int k = 3 - r / 16, i = c / 16;
      ASSERT_EQ(img(top + r, left + c), expected_grey(0.4 + 0.15 * k + 0.01 * i, 0.37)) << r << "," << c;
    }
  for (int c = left - 1; c <= left + 80; ++c) {
    EXPECT_EQ(img(top - 1, c), 0);
    EXPECT_EQ(img(top + 64, c), 0);
  }
  for (int r = top - 1; r <= top + 64; ++r) {
    EXPECT_EQ(img(r, left - 1), 0);
    EXPECT_EQ(img(r, left + 80), 0);
  }
  // An explicit scale is kept.
  FrameFigureOptions o;
  o.upscale = 3;
  EXPECT_EQ(frame_figure(std::span(&f, 1), std::span(&t, 1), o, &L).width > 0, true);
  EXPECT_EQ(L.plot_width, 15);
}

TEST(AnalysisImage, FrameAxesAreInMillimetresWithTicksWhereTheValuesLie) {
  // x from 100 to 110 mm, z from 64 to 72 mm on 80 x 64 px.
  const Field2D f = ramp(0.100, 0.064);
  const double t = 0.12;
  FrameFigureLayout L;
  const GreyImage img = frame_figure(std::span(&f, 1), std::span(&t, 1), {}, &L);
  EXPECT_DOUBLE_EQ(L.x_lo_mm, 100.0);
  EXPECT_DOUBLE_EQ(L.x_hi_mm, 110.0);
  EXPECT_DOUBLE_EQ(L.z_lo_mm, 64.0);
  EXPECT_DOUBLE_EQ(L.z_hi_mm, 72.0);
  EXPECT_EQ(L.x_ticks_mm, (std::vector<double>{100, 105, 110}));
  ASSERT_GE(L.z_ticks_mm.size(), 2u);
  const int left = L.plot_left[0], below = L.plot_top + L.plot_height + 1;  // first row under the border
  for (double v : L.x_ticks_mm) {
    const int c = left + int(std::lround((v - 100.0) / 10.0 * 80));  // 8 px per mm
    EXPECT_EQ(img(below, c), 0) << "x tick at " << v << " mm";
    EXPECT_EQ(img(below, c + 2), 255) << "beside the x tick at " << v << " mm";
  }
  for (double v : L.z_ticks_mm) {
    EXPECT_GE(v, 64.0);
    EXPECT_LE(v, 72.0);
    const int r = L.plot_top + L.plot_height - 1 - int(std::lround((v - 64.0) / 8.0 * 64));
    EXPECT_EQ(img(r, left - 2), 0) << "z tick at " << v << " mm";
    EXPECT_EQ(img(r + 2, left - 2), 255) << "beside the z tick at " << v << " mm";
  }
  // Tick labels and axis titles are drawn: ink under the x axis and left of the z axis.
  EXPECT_GT(ink_count(img, left, below + 4, left + 80, img.height), 30);
  EXPECT_GT(ink_count(img, 0, L.plot_top, left - 6, L.plot_top + L.plot_height), 30);
}

TEST(AnalysisImage, ColourBarShowsTheGreyScaleWithItsValues) {
  const Field2D f = ramp();
  const double t = 0.0;
  FrameFigureLayout L;
  const GreyImage img = frame_figure(std::span(&f, 1), std::span(&t, 1), {}, &L);
  const int c = L.bar_left + L.bar_width / 2;
  for (int r = 0; r < L.plot_height; ++r) {
    const double eps = 1.0 - (r + 0.5) / L.plot_height * (1.0 - 0.37);
    EXPECT_EQ(img(L.plot_top + r, c), expected_grey(eps, 0.37)) << "bar row " << r;
  }
  EXPECT_GE(img(L.plot_top, c), 250);                     // white at the top (ε = 1)
  EXPECT_LE(img(L.plot_top + L.plot_height - 1, c), 5);  // black at the bottom (ε = ε_min)
  ASSERT_GE(L.bar_ticks.size(), 2u);
  for (double v : L.bar_ticks) EXPECT_TRUE(v >= 0.37 && v <= 1.0) << v;
  // Its tick labels: ink right of the bar.
  const int right = L.bar_left + L.bar_width + 1;
  EXPECT_GT(ink_count(img, right + 4, L.plot_top - 8, img.width, L.plot_top + L.plot_height + 8), 30);
}

TEST(AnalysisImage, EachFrameCarriesItsTime) {
  const Field2D f = ramp();
  const double t1 = 0.1 + 0.02, t2 = 0.14;
  EXPECT_EQ(time_label(t1), "t = 0.12 s");
  EXPECT_EQ(time_label(2.0), "t = 2 s");
  FrameFigureLayout L;
  const GreyImage a = frame_figure(std::span(&f, 1), std::span(&t1, 1), {}, &L);
  const GreyImage b = frame_figure(std::span(&f, 1), std::span(&t2, 1));
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  // The pictures differ, and only above the plot, where the time is written.
  int differ = 0;
  for (int r = 0; r < a.height; ++r)
    for (int c = 0; c < a.width; ++c)
      if (a(r, c) != b(r, c)) {
        ++differ;
        EXPECT_LT(r, L.plot_top - 1) << "pixel " << r << "," << c;
      }
  EXPECT_GT(differ, 0);
  EXPECT_GT(ink_count(a, L.plot_left[0], 0, L.plot_left[0] + L.plot_width, L.plot_top - 1), 20);
}

// On narrow plots (the column's 15 cells across) the times stay within their plots' pitch: a
// white column of pixels separates every two neighbours' times, and each still has its ink.
TEST(AnalysisImage, TimesOfNarrowFramesDoNotRunTogether) {
  std::vector<Field2D> frames(8, Field2D::filled(15, 80, 0.0, 0.0, 0.002, 0.002, 0.5));
  const std::vector<double> times = {0.0, 0.02, 0.04, 0.08, 0.1, 0.12, 0.16, 0.18};
  FrameFigureLayout L;
  const GreyImage s = frame_figure(frames, times, {}, &L);
  for (std::size_t n = 0; n < frames.size(); ++n)
    EXPECT_GT(ink_count(s, L.plot_left[n], 0, L.plot_left[n] + L.plot_width, L.plot_top - 1), 10) << n;
  for (std::size_t n = 1; n < frames.size(); ++n) {
    bool white_column = false;
    for (int c = L.plot_left[n - 1] + L.plot_width / 2; c < L.plot_left[n] + L.plot_width / 2 && !white_column; ++c)
      white_column = ink_count(s, c, 0, c + 1, L.plot_top - 1) == 0;
    EXPECT_TRUE(white_column) << "the times over frames " << n - 1 << " and " << n << " touch";
  }
}

TEST(AnalysisImage, StripPutsFramesSideBySideEachWithItsCellsAndTime) {
  std::vector<Field2D> frames = {ramp(), ramp(), ramp()};
  for (auto& v : frames[1].values) v = 1.0;  // white
  for (auto& v : frames[2].values) v = 0.0;  // black
  const std::vector<double> times = {0.0, 0.02, 0.04};
  FrameFigureLayout L;
  const GreyImage s = frame_figure(frames, times, {}, &L);
  ASSERT_EQ(L.plot_left.size(), 3u);
  for (int n = 1; n < 3; ++n) EXPECT_GT(L.plot_left[n], L.plot_left[n - 1] + L.plot_width + 1);
  EXPECT_GT(L.bar_left, L.plot_left[2] + L.plot_width);
  const int r = L.plot_top + 5;
  EXPECT_EQ(s(r, L.plot_left[0] + 2), expected_grey(0.85, 0.37));  // frame 0, top row, cell i = 0
  EXPECT_EQ(s(r, L.plot_left[1] + 2), 255);
  EXPECT_EQ(s(r, L.plot_left[2] + 2), 0);
  for (int n = 0; n < 3; ++n)  // a time over every frame
    EXPECT_GT(ink_count(s, L.plot_left[n], 0, L.plot_left[n] + L.plot_width, L.plot_top - 1), 20) << n;
  Field2D other = Field2D::filled(5, 5, 0.0, 0.0, 0.002, 0.002, 0.5);
  const std::vector<Field2D> mixed = {ramp(), other};
  EXPECT_THROW(frame_figure(mixed, std::vector<double>{0, 1}), std::invalid_argument);
  EXPECT_THROW(frame_figure(frames, std::vector<double>{0, 1}), std::invalid_argument);
}

TEST(AnalysisImage, GreyPngRoundTripsThroughZlibInflate) {
  const Field2D f = ramp();
  const double t = 0.5;
  const GreyImage img = frame_figure(std::span(&f, 1), std::span(&t, 1));
  const Decoded back = decode(encode_png(img));
  EXPECT_EQ(back.channels, 1);
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_EQ(back.pixels, img.pixels);
}

TEST(AnalysisImage, RgbPngRoundTripsThroughZlibInflate) {
  RgbImage img(7, 5, kWhite);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) img.set(x, y, Rgb{std::uint8_t(30 * x), std::uint8_t(40 * y), std::uint8_t(x * y)});
  const Decoded back = decode(encode_png(img));
  EXPECT_EQ(back.channels, 3);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.pixels, img.pixels);
}

TEST(AnalysisImage, LargeStripIsCompressed) {
  // A strip like the paper's figures: 8 frames of the case's region (100 × 31 cells), 4 px per
  // cell: about 0.5 MB of scanlines, mostly repeated rows and runs.
  Field2D f = Field2D::filled(100, 31, 0.0, 0.064, 0.002, 0.002);
  for (std::size_t n = 0; n < f.values.size(); ++n) f.values[n] = 0.4 + 0.6 * double(n % 97) / 96.0;
  const std::vector<Field2D> frames(8, f);
  std::vector<double> times;
  for (int k = 0; k < 8; ++k) times.push_back(2.0 + 0.05 * k);
  FrameFigureLayout L;
  const GreyImage strip = frame_figure(frames, times, {}, &L);
  EXPECT_EQ(L.upscale, 4);
  EXPECT_GT(strip.width, 8 * 400);
  const std::size_t raw = std::size_t(strip.width + 1) * strip.height;
  const auto png = encode_png(strip);
  const Decoded back = decode(png);
  EXPECT_EQ(back.pixels, strip.pixels);
  EXPECT_LT(back.idat_bytes * 10, raw) << back.idat_bytes << " of " << raw << " bytes";
}

TEST(AnalysisImage, PlotPngDrawsTheSvgsSeriesAndAxes) {
  vb::sweep::LinePlot p;
  p.title = "CC against amplitude";
  p.x_label = "A, mm";
  p.y_label = "CC";
  p.series = {{"method3", {1.0, 3.0}, {0.2, 0.6}, {0.05, 0.0}}, {"method4", {1.0, 3.0}, {0.4, 0.3}, {}}};
  const RgbImage img = render_plot({p, p});  // two panels, zoom 2
  ASSERT_EQ(img.width, 2 * 480 * 2);
  ASSERT_EQ(img.height, 360 * 2);
  const auto ax = vb::sweep::panel_axes(p, 0.0, 0.0, 480, 360);
  for (std::size_t k = 0; k < 2; ++k) {
    const Rgb colour = parse_hex_colour(vb::sweep::series_colour(k));
    for (std::size_t i = 0; i < 2; ++i) {
      const int x = int(std::lround(2 * ax.x.pixel(p.series[k].x[i]))), y = int(std::lround(2 * ax.y.pixel(p.series[k].y[i])));
      EXPECT_EQ(img.at(x, y), colour) << "series " << k << " point " << i;
      EXPECT_EQ(img.at(x + 960, y), colour) << "second panel, series " << k << " point " << i;
    }
  }
  // The error bar of method3's first point: its caps at y ± 0.05.
  const Rgb c0 = parse_hex_colour(vb::sweep::series_colour(0));
  const int xb = int(std::lround(2 * ax.x.pixel(1.0)));
  EXPECT_EQ(img.at(xb, int(std::lround(2 * ax.y.pixel(0.25)))), c0);
  EXPECT_EQ(img.at(xb + 6, int(std::lround(2 * ax.y.pixel(0.15)))), c0);
  // The frame of the axes is black; the corner of the canvas white.
  EXPECT_EQ(img.at(int(2 * ax.x.p_lo), int(2 * (ax.y.p_lo + ax.y.p_hi) / 2)), kBlack);
  EXPECT_EQ(img.at(1, 1), kWhite);
  // A plot without data says so in grey, with no series colour anywhere.
  vb::sweep::LinePlot empty = p;
  for (auto& s : empty.series) s.y = {NAN, NAN};
  const RgbImage e = render_plot({empty});
  int no_data = 0, coloured = 0;
  for (int y = 0; y < e.height; ++y)
    for (int x = 0; x < e.width; ++x) {
      no_data += e.at(x, y) == (Rgb{136, 136, 136});
      coloured += e.at(x, y) == c0 && x < int(2 * ax.x.p_hi);  // the legend (right of the axes) keeps its colour
    }
  EXPECT_GT(no_data, 50);
  EXPECT_EQ(coloured, 0);
}

TEST(AnalysisImage, PaperFiguresComeAsSvgAndPng) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_PaperFigures_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  vb::sweep::SweepRow a;
  a.name = "m4_A3mm", a.method = "method4", a.amplitude = 3e-3, a.status = "ok";
  a.values = {{"cc_mean", 0.5}, {"cc_std", 0.1}, {"diameter_mean", 4e-3}, {"diameter_std", 1e-3},
              {"spacing_mean", 1e-2}, {"spacing_std", 2e-3}};
  const auto names = write_paper_figures(dir, {a});
  EXPECT_EQ(names, (std::vector<std::string>{"fig8_cc.svg", "fig9_bubbles.svg", "fig8_cc.png", "fig9_bubbles.png"}));
  for (const char* png : {"fig8_cc.png", "fig9_bubbles.png"}) {
    std::ifstream in(dir / png, std::ios::binary);
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
    const Decoded d = decode(bytes);
    EXPECT_EQ(d.channels, 3) << png;
    EXPECT_EQ(d.height, 720) << png;
    EXPECT_EQ(d.width, std::string(png) == "fig8_cc.png" ? 960 : 1920) << png;
  }
  fs::remove_all(dir);
}

TEST(AnalysisImage, WritePngWritesTheEncodedBytes) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_AnalysisImage_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const GreyImage img = greyscale_image(ramp());
  write_png(dir / "ramp.png", img);
  std::ifstream in(dir / "ramp.png", std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
  EXPECT_EQ(bytes, encode_png(img));
  EXPECT_THROW(write_png(dir / "no_such_dir" / "x.png", img), std::runtime_error);
  fs::remove_all(dir);
}
