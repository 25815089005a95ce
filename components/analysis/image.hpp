#pragma once
// Greyscale pictures of depth-averaged void fraction that look like the experiment's
// photographs (bubbles bright, particles dark, z up), and strips of frames like the paper's
// Figs. 3–7. PNGs are written by a small self-contained encoder (no libpng, no zlib): 8-bit
// greyscale, filter 0, the zlib stream made of stored (uncompressed) deflate blocks.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "components/analysis/field2d.hpp"

namespace vb::analysis {

// 8-bit greyscale, row-major, row 0 at the top of the picture.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t operator()(int row, int col) const { return pixels[std::size_t(row) * width + col]; }
};

struct GreyscaleOptions {
  // ε = eps_min maps to 0 (black), ε = 1 to 255 (white), linearly, clamped; NaN is black.
  // 0.37 is the densest packing the solver allows (solids fraction capped at 0.63).
  double eps_min = 0.37;
  int upscale = 1;        // each cell becomes upscale × upscale pixels
  Region region = {};     // cells drawn (centre inside); default the whole field
};

GreyImage greyscale_image(const Field2D& void_fraction, const GreyscaleOptions& options = {});

// Frames side by side, left to right, separated by `separator_px` columns of `separator_value`.
// All frames must have the same height. The default mid-grey stays visible both against the
// dark emulsion and against bubbles and the bright freeboard at the frames' edges.
GreyImage horizontal_strip(std::span<const GreyImage> frames, int separator_px = 2,
                           std::uint8_t separator_value = 128);

// The bytes of a PNG file.
std::vector<std::uint8_t> encode_png(const GreyImage& image);
// Throws std::runtime_error when the file cannot be written.
void write_png(const std::filesystem::path& path, const GreyImage& image);

// Checksums the format uses (exposed for tests and for anyone checking a file).
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);
std::uint32_t adler32(std::span<const std::uint8_t> bytes, std::uint32_t adler = 1);

}  // namespace vb::analysis
