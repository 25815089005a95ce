#include "components/analysis/image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

namespace vb::analysis {

GreyImage greyscale_image(const Field2D& f, const GreyscaleOptions& o) {
  if (o.upscale < 1) throw std::invalid_argument("greyscale_image: upscale must be >= 1");
  if (!(o.eps_min < 1.0)) throw std::invalid_argument("greyscale_image: eps_min must be < 1");
  const CellBox b = cells_in(f, o.region);
  if (b.empty()) throw std::invalid_argument("greyscale_image: no cell in the region");
  GreyImage img;
  img.width = b.cols() * o.upscale;
  img.height = b.rows() * o.upscale;
  img.pixels.assign(std::size_t(img.width) * img.height, 0);
  for (int k = b.k_begin; k < b.k_end; ++k)
    for (int i = b.i_begin; i < b.i_end; ++i) {
      const double e = f(k, i);
      const double s = std::isnan(e) ? 0.0 : std::clamp((e - o.eps_min) / (1.0 - o.eps_min), 0.0, 1.0);
      const auto v = std::uint8_t(std::lround(255.0 * s));
      // z up: the highest row of cells is the top row of the picture.
      const int row0 = (b.k_end - 1 - k) * o.upscale, col0 = (i - b.i_begin) * o.upscale;
      for (int r = row0; r < row0 + o.upscale; ++r)
        std::fill_n(img.pixels.begin() + std::ptrdiff_t(r) * img.width + col0, o.upscale, v);
    }
  return img;
}

GreyImage horizontal_strip(std::span<const GreyImage> frames, int separator_px,
                           std::uint8_t separator_value) {
  if (frames.empty()) throw std::invalid_argument("horizontal_strip: no frame");
  if (separator_px < 0) throw std::invalid_argument("horizontal_strip: separator_px < 0");
  GreyImage out;
  out.height = frames[0].height;
  for (std::size_t n = 0; n < frames.size(); ++n) {
    if (frames[n].height != out.height)
      throw std::invalid_argument("horizontal_strip: frame " + std::to_string(n) + " is " +
                                  std::to_string(frames[n].height) + " px high, frame 0 " +
                                  std::to_string(out.height));
    out.width += frames[n].width + (n ? separator_px : 0);
  }
  out.pixels.assign(std::size_t(out.width) * out.height, separator_value);
  int col = 0;
  for (const auto& fr : frames) {
    for (int r = 0; r < out.height; ++r)
      std::copy_n(fr.pixels.begin() + std::ptrdiff_t(r) * fr.width, fr.width,
                  out.pixels.begin() + std::ptrdiff_t(r) * out.width + col);
    col += fr.width + separator_px;
  }
  return out;
}

namespace {

const std::array<std::uint32_t, 256>& crc_table() {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  return table;
}

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(v >> s));
}

void chunk(std::vector<std::uint8_t>& out, const char type[5], std::span<const std::uint8_t> data) {
  put32(out, std::uint32_t(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put32(out, crc32(std::span(out).subspan(start)));
}

}  // namespace

// PNG (ISO/IEC 15948) CRC-32, polynomial 0xEDB88320, pre- and post-conditioned.
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  const auto& t = crc_table();
  crc = ~crc;
  for (auto b : bytes) crc = t[(crc ^ b) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

// RFC 1950 Adler-32.
std::uint32_t adler32(std::span<const std::uint8_t> bytes, std::uint32_t adler) {
  std::uint32_t a = adler & 0xFFFFu, b = adler >> 16;
  std::size_t n = 0;
  while (n < bytes.size()) {
    // 5552 is the largest run for which b cannot overflow 32 bits before the reduction.
    const std::size_t end = std::min(bytes.size(), n + 5552);
    for (; n < end; ++n) {
      a += bytes[n];
      b += a;
    }
    a %= 65521u;
    b %= 65521u;
  }
  return (b << 16) | a;
}

std::vector<std::uint8_t> encode_png(const GreyImage& img) {
  if (img.width < 1 || img.height < 1) throw std::invalid_argument("encode_png: empty image");
  if (img.pixels.size() != std::size_t(img.width) * img.height)
    throw std::invalid_argument("encode_png: pixel count does not match width × height");

  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, std::uint32_t(img.width));
  put32(ihdr, std::uint32_t(img.height));
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});  // bit depth 8, greyscale, deflate, filter 0, no interlace
  chunk(out, "IHDR", ihdr);

  // Scanlines, each led by filter type 0 (none).
  std::vector<std::uint8_t> raw;
  raw.reserve(std::size_t(img.width + 1) * img.height);
  for (int r = 0; r < img.height; ++r) {
    raw.push_back(0);
    raw.insert(raw.end(), img.pixels.begin() + std::ptrdiff_t(r) * img.width,
               img.pixels.begin() + std::ptrdiff_t(r + 1) * img.width);
  }
  // zlib (RFC 1950): CMF 0x78 (deflate, 32 K window), FLG 0x01 (check bits: 0x7801 % 31 == 0),
  // then deflate (RFC 1951) stored blocks of at most 65535 bytes, then Adler-32 of the raw data.
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::size_t pos = 0;
  do {
    const std::size_t len = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + len == raw.size();
    z.push_back(last ? 1 : 0);  // BFINAL, BTYPE = 00
    z.push_back(std::uint8_t(len));
    z.push_back(std::uint8_t(len >> 8));
    z.push_back(std::uint8_t(~len));
    z.push_back(std::uint8_t(~len >> 8));
    z.insert(z.end(), raw.begin() + std::ptrdiff_t(pos), raw.begin() + std::ptrdiff_t(pos + len));
    pos += len;
  } while (pos < raw.size());
  put32(z, adler32(raw));
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  return out;
}

void write_png(const std::filesystem::path& path, const GreyImage& image) {
  const auto bytes = encode_png(image);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("write_png: cannot open " + path.string());
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!f) throw std::runtime_error("write_png: cannot write " + path.string());
}

}  // namespace vb::analysis
