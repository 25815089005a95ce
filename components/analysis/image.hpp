#pragma once
// Pictures of depth-averaged void fraction that look like the experiment's photographs
// (bubbles bright, particles dark, z up), annotated so a person can read them: axes in mm with
// tick labels, a colour bar with its scale, the time over each frame; several frames side by
// side make a strip like the paper's Figs. 3-7. PNGs are zlib-compressed (8-bit greyscale or
// RGB, filter 0).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "components/analysis/field2d.hpp"
#include "components/analysis/raster.hpp"

namespace vb::analysis {

// 8-bit greyscale, row-major, row 0 at the top of the picture.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t operator()(int row, int col) const { return pixels[std::size_t(row) * width + col]; }
};

// The grey of void fraction `eps`: eps_min maps to 0 (black), 1 to 255 (white), linearly,
// clamped; NaN is black.
std::uint8_t grey_level(double eps, double eps_min);

struct GreyscaleOptions {
  // 0.37 is the densest packing the solver allows (solids fraction capped at 0.63).
  double eps_min = 0.37;
  int upscale = 1;        // each cell becomes upscale × upscale pixels
  Region region = {};     // cells drawn (centre inside); default the whole field
};

// The cells alone, one grey per cell (grey_level), upscaled.
GreyImage greyscale_image(const Field2D& void_fraction, const GreyscaleOptions& options = {});

struct FrameFigureOptions {
  double eps_min = 0.37;
  // Pixels per cell; 0: the largest that keeps the frame's longer side within 400 px, at
  // most 16 (the mini scene's 10 x 20 cells become 160 x 320 px, the paper's 100 x 80 cells
  // 400 x 320 px).
  int upscale = 0;
  Region region = {};
};

// Where frame_figure put things (pixels; plot areas hold the cells only, their black
// borders lie just outside).
struct FrameFigureLayout {
  int upscale = 1, text_scale = 1;
  std::vector<int> plot_left;  // per frame
  int plot_top = 0, plot_width = 0, plot_height = 0;
  int bar_left = 0, bar_width = 0;  // the colour bar spans the plots' rows
  double x_lo_mm = 0, x_hi_mm = 0, z_lo_mm = 0, z_hi_mm = 0;  // edges of the cells drawn
  std::vector<double> x_ticks_mm, z_ticks_mm, bar_ticks;
};

// Frames side by side on white, each with the time over it ("t = 0.12 s", or "0.12 s" where the
// plots are too narrow for the long form; one form for all) and x ticks in mm
// under it, z ticks in mm left of the first, one colour bar (void fraction, eps_min to 1)
// right of the last. Frames must share one grid. Pure grey, so it is stored as greyscale.
GreyImage frame_figure(std::span<const Field2D> frames, std::span<const double> times,
                       const FrameFigureOptions& options = {}, FrameFigureLayout* layout = nullptr);

// "t = 0.12 s": the time to 1e-9 s, shortest form; time_value_label without the "t = ".
std::string time_label(double t);
std::string time_value_label(double t);

// The bytes of a PNG file (zlib-compressed IDAT).
std::vector<std::uint8_t> encode_png(const GreyImage& image);
std::vector<std::uint8_t> encode_png(const RgbImage& image);
// Throws std::runtime_error when the file cannot be written.
void write_png(const std::filesystem::path& path, const GreyImage& image);
void write_png(const std::filesystem::path& path, const RgbImage& image);

}  // namespace vb::analysis
