// Greyscale pictures, frame strips and the PNG encoder (components/analysis).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/analysis/image.hpp"

using namespace vb::analysis;
namespace fs = std::filesystem;

namespace {

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t(b.at(at)) << 24 | std::uint32_t(b.at(at + 1)) << 16 |
         std::uint32_t(b.at(at + 2)) << 8 | std::uint32_t(b.at(at + 3));
}

// A decoder for exactly what a PNG reader must accept from encode_png: it checks the
// signature, every chunk's CRC, IHDR, the zlib header, walks the deflate blocks (stored only;
// anything else fails the test), checks the Adler-32 and undoes filter 0.
GreyImage decode(const std::vector<std::uint8_t>& png) {
  const std::vector<std::uint8_t> sig = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_TRUE(std::equal(sig.begin(), sig.end(), png.begin()));
  GreyImage img;
  std::vector<std::uint8_t> z;
  std::vector<std::string> order;
  std::size_t pos = 8;
  while (pos < png.size()) {
    const std::uint32_t len = be32(png, pos);
    const std::string type(png.begin() + pos + 4, png.begin() + pos + 8);
    order.push_back(type);
    const std::span<const std::uint8_t> typed(png.data() + pos + 4, len + 4);
    EXPECT_EQ(be32(png, pos + 8 + len), crc32(typed)) << type;
    const std::uint8_t* d = png.data() + pos + 8;
    if (type == "IHDR") {
      EXPECT_EQ(len, 13u);
      img.width = int(be32(png, pos + 8));
      img.height = int(be32(png, pos + 12));
      EXPECT_EQ(d[8], 8);   // bit depth
      EXPECT_EQ(d[9], 0);   // greyscale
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

  EXPECT_EQ((z.at(0) * 256 + z.at(1)) % 31, 0);  // zlib header check
  EXPECT_EQ(z.at(0) & 0x0F, 8);                  // deflate
  std::vector<std::uint8_t> raw;
  std::size_t p = 2;
  bool final = false;
  while (!final) {
    const std::uint8_t h = z.at(p++);
    final = h & 1;
    EXPECT_EQ((h >> 1) & 3, 0) << "only stored blocks are expected";
    const unsigned len = z.at(p) | z.at(p + 1) << 8, nlen = z.at(p + 2) | z.at(p + 3) << 8;
    EXPECT_EQ(len ^ 0xFFFFu, nlen);
    p += 4;
    raw.insert(raw.end(), z.begin() + p, z.begin() + p + len);
    p += len;
  }
  EXPECT_EQ(be32(z, p), adler32(raw));
  EXPECT_EQ(p + 4, z.size());

  EXPECT_EQ(raw.size(), std::size_t(img.width + 1) * img.height);
  for (int r = 0; r < img.height; ++r) {
    EXPECT_EQ(raw.at(std::size_t(r) * (img.width + 1)), 0) << "filter type of row " << r;
    auto row = raw.begin() + std::ptrdiff_t(r) * (img.width + 1) + 1;
    img.pixels.insert(img.pixels.end(), row, row + img.width);
  }
  return img;
}

Field2D ramp() {
  // 5 × 4 cells; ε rises with z and with x.
  Field2D f = Field2D::filled(5, 4, 0.0, 0.0, 0.002, 0.002);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 5; ++i) f(k, i) = 0.4 + 0.15 * k + 0.01 * i;
  return f;
}

}  // namespace

TEST(AnalysisImage, ChecksumsMatchPublishedValues) {
  const std::string s = "123456789";
  const std::span<const std::uint8_t> b(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  EXPECT_EQ(crc32(b), 0xCBF43926u);   // the CRC-32 check value
  EXPECT_EQ(adler32(b), 0x091E01DEu);  // Adler-32 of the same string
  const std::string w = "Wikipedia";
  EXPECT_EQ(adler32({reinterpret_cast<const std::uint8_t*>(w.data()), w.size()}), 0x11E60398u);
}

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

TEST(AnalysisImage, StripPutsFramesSideBySideWithSeparators) {
  GreyImage a{2, 3, std::vector<std::uint8_t>(6, 10)}, b{4, 3, std::vector<std::uint8_t>(12, 20)};
  const std::vector<GreyImage> frames = {a, b, a};
  const GreyImage s = horizontal_strip(frames, 1, 200);
  ASSERT_EQ(s.width, 2 + 1 + 4 + 1 + 2);
  ASSERT_EQ(s.height, 3);
  const std::vector<std::uint8_t> row = {10, 10, 200, 20, 20, 20, 20, 200, 10, 10};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < s.width; ++c) EXPECT_EQ(s(r, c), row[c]);
  GreyImage tall{2, 4, std::vector<std::uint8_t>(8, 0)};
  const std::vector<GreyImage> mixed = {a, tall};
  EXPECT_THROW(horizontal_strip(mixed), std::invalid_argument);
}

TEST(AnalysisImage, PngRoundTripsThroughAnIndependentDecoder) {
  GreyscaleOptions o;
  o.upscale = 4;
  const GreyImage img = greyscale_image(ramp(), o);
  const auto png = encode_png(img);
  const GreyImage back = decode(png);
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_EQ(back.pixels, img.pixels);
}

TEST(AnalysisImage, LargeStripNeedsSeveralStoredBlocks) {
  // A strip like the paper's figures: 8 frames of the case's region (100 × 31 cells) × 4:
  // 8 · 400 px + separators, 124 px high ≈ 400 kB of scanlines, so 7 stored blocks.
  Field2D f = Field2D::filled(100, 31, 0.0, 0.064, 0.002, 0.002);
  for (std::size_t n = 0; n < f.values.size(); ++n) f.values[n] = 0.4 + 0.6 * double(n % 97) / 96.0;
  GreyscaleOptions o;
  o.upscale = 4;
  const std::vector<GreyImage> frames(8, greyscale_image(f, o));
  const GreyImage strip = horizontal_strip(frames);
  EXPECT_EQ(strip.width, 8 * 400 + 7 * 2);
  EXPECT_EQ(strip.height, 124);
  const GreyImage back = decode(encode_png(strip));
  EXPECT_EQ(back.pixels, strip.pixels);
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
