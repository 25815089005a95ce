#include "components/analysis/image.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "framework/sweep/svg_plot.hpp"

namespace vb::analysis {

std::uint8_t grey_level(double e, double eps_min) {
  const double s = std::isnan(e) ? 0.0 : std::clamp((e - eps_min) / (1.0 - eps_min), 0.0, 1.0);
  return std::uint8_t(std::lround(255.0 * s));
}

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
      const auto v = grey_level(f(k, i), o.eps_min);
      // z up: the highest row of cells is the top row of the picture.
      const int row0 = (b.k_end - 1 - k) * o.upscale, col0 = (i - b.i_begin) * o.upscale;
      for (int r = row0; r < row0 + o.upscale; ++r)
        std::fill_n(img.pixels.begin() + std::ptrdiff_t(r) * img.width + col0, o.upscale, v);
    }
  return img;
}

std::string time_value_label(double t) {
  char buf[48];
  // Rounded to 1e-9 s so 0.1 + 0.02 prints as 0.12, not 0.12000000000000001.
  std::snprintf(buf, sizeof buf, "%.9g s", std::round(t * 1e9) / 1e9 + 0.0);
  return buf;
}

std::string time_label(double t) { return "t = " + time_value_label(t); }

namespace {

std::string tick_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

int widest(const std::vector<double>& ticks, int scale) {
  int w = 0;
  for (double t : ticks) w = std::max(w, text_width(tick_label(t), scale));
  return w;
}

// Round ticks (1, 2 or 5 x 10^k apart) along an axis of `length_px` pixels over [lo, hi]: about
// one every `spacing_px` pixels, never closer than `min_px` (labels must not touch), and at
// least two where that spacing allows, so the scale can be read.
std::vector<double> axis_ticks(double lo, double hi, int length_px, int spacing_px, int min_px) {
  const double wanted = double(length_px) / std::max(1, spacing_px) + 1.0;  // ticks = intervals + 1
  std::vector<double> best;
  double best_score = INFINITY;
  for (int target = 1; target <= 20; ++target) {
    const double step = sweep::nice_step(lo, hi, target);
    if (step / (hi - lo) * length_px < min_px) break;  // smaller steps only get closer
    auto ticks = sweep::ticks_every(lo, hi, step);
    const double score = std::abs(double(ticks.size()) - wanted) + (ticks.size() < 2 ? 100.0 : 0.0);
    if (score < best_score) best_score = score, best = std::move(ticks);
  }
  return best.empty() ? sweep::ticks_every(lo, hi, sweep::nice_step(lo, hi, 1)) : best;
}

// Value v on an axis of `n` pixels over [lo, hi]: the offset, in pixels, of the pixel on the
// increasing side of v's position, -1 to n (the border pixels on either side).
int axis_offset(double v, double lo, double hi, int n) {
  return std::clamp(int(std::lround((v - lo) / (hi - lo) * n)), -1, n);
}

}  // namespace

GreyImage frame_figure(std::span<const Field2D> frames, std::span<const double> times, const FrameFigureOptions& o,
                       FrameFigureLayout* layout_out) {
  if (frames.empty()) throw std::invalid_argument("frame_figure: no frame");
  if (times.size() != frames.size())
    throw std::invalid_argument("frame_figure: " + std::to_string(frames.size()) + " frames but " +
                                std::to_string(times.size()) + " times");
  if (o.upscale < 0) throw std::invalid_argument("frame_figure: upscale must be >= 0 (0: automatic)");
  if (!(o.eps_min < 1.0)) throw std::invalid_argument("frame_figure: eps_min must be < 1");
  for (std::size_t n = 1; n < frames.size(); ++n)
    if (!frames[n].same_grid(frames[0]))
      throw std::invalid_argument("frame_figure: frame " + std::to_string(n) + " is on another grid than frame 0");
  const Field2D& f0 = frames[0];
  const CellBox b = cells_in(f0, o.region);
  if (b.empty()) throw std::invalid_argument("frame_figure: no cell in the region");

  FrameFigureLayout L;
  L.upscale = o.upscale > 0 ? o.upscale : std::clamp(400 / std::max(b.cols(), b.rows()), 1, 16);
  L.plot_width = b.cols() * L.upscale;
  L.plot_height = b.rows() * L.upscale;
  const int s = L.text_scale = L.plot_height >= 100 ? 2 : 1;
  const int pad = 4 * s, tick = 4 * s, cap = kCapHeight * s, line_h = text_height(s);
  L.x_lo_mm = (f0.x0 + b.i_begin * f0.dx) * 1e3, L.x_hi_mm = (f0.x0 + b.i_end * f0.dx) * 1e3;
  L.z_lo_mm = (f0.z0 + b.k_begin * f0.dz) * 1e3, L.z_hi_mm = (f0.z0 + b.k_end * f0.dz) * 1e3;
  const int digits3 = text_width("000", s);
  L.x_ticks_mm = axis_ticks(L.x_lo_mm, L.x_hi_mm, L.plot_width, 2 * digits3, digits3 + 2 * s);
  L.z_ticks_mm = axis_ticks(L.z_lo_mm, L.z_hi_mm, L.plot_height, 4 * cap, 2 * cap);
  L.bar_ticks = axis_ticks(o.eps_min, 1.0, L.plot_height, 4 * cap, 2 * cap);
  const int x_label_w = widest(L.x_ticks_mm, s), z_label_w = widest(L.z_ticks_mm, s), bar_label_w = widest(L.bar_ticks, s);

  // A title longer than its axis is drawn smaller, or shortened, rather than run off the picture.
  struct Title {
    std::string text;
    int scale;
  };
  auto fit = [&](const std::string& full, const std::string& brief) {
    for (int k = s; k >= 1; --k)
      if (text_width(full, k) <= L.plot_height) return Title{full, k};
    return Title{brief, s};
  };
  const Title z_title = fit("z, mm", "z"), bar_title = fit("void fraction", "eps");

  // Horizontal: [pad | z title | pad | z labels | pad | tick | border] plots separated by gaps
  // wide enough for two half labels [border | gap | pad | bar | tick | pad | labels | pad | title | pad].
  const int gap = x_label_w + 3 * s + 2;
  L.plot_left.push_back(pad + line_h + pad + z_label_w + pad + tick + 1);
  for (std::size_t n = 1; n < frames.size(); ++n) L.plot_left.push_back(L.plot_left.back() + L.plot_width + gap);
  L.bar_left = L.plot_left.back() + L.plot_width + 1 + std::max(3 * pad, x_label_w / 2 + pad);
  L.bar_width = 10 * s;
  const int width = L.bar_left + L.bar_width + 1 + tick + pad + bar_label_w + pad + line_h + pad;
  // Vertical: [pad | time | pad | border] plot [border | tick | pad | x labels | pad | x title | pad].
  L.plot_top = pad + line_h + pad + 1;
  const int plot_bottom = L.plot_top + L.plot_height;  // first row below the cells (the border)
  const int height = plot_bottom + 1 + tick + pad + line_h + pad + line_h + pad;

  // The times over the plots, all in one form that fits every plot's pitch, so that on narrow
  // plots neighbours' times do not run together: "t = 0.12 s", then "0.12 s", each at the text
  // scale and then smaller; the last form is used if none fits.
  std::string (*time_text)(double) = &time_label;
  int time_scale = 1;
  {
    const int room = L.plot_width + gap - 2 * s;
    auto fits = [&](std::string (*form)(double), int k) {
      for (double t : times)
        if (text_width(form(t), k) > room) return false;
      return true;
    };
    bool found = false;
    for (int k = s; k >= 1 && !found; --k)
      for (auto form : {&time_label, &time_value_label})
        if (!found) {
          time_text = form, time_scale = k;
          found = fits(form, k);
        }
  }

  RgbImage img(width, height, kWhite);
  for (std::size_t n = 0; n < frames.size(); ++n) {
    const int left = L.plot_left[n];
    const Field2D& f = frames[n];
    for (int k = b.k_begin; k < b.k_end; ++k)
      for (int i = b.i_begin; i < b.i_end; ++i) {
        const int x0 = left + (i - b.i_begin) * L.upscale, y0 = L.plot_top + (b.k_end - 1 - k) * L.upscale;
        fill_rect(img, x0, y0, x0 + L.upscale, y0 + L.upscale, grey(grey_level(f(k, i), o.eps_min)));
      }
    stroke_rect(img, left - 1, L.plot_top - 1, left + L.plot_width + 1, plot_bottom + 1, kBlack);
    draw_text(img, left + L.plot_width / 2, pad + (s - time_scale) * kCapHeight,
              time_text(times[n]), kBlack, time_scale, Align::centre);
    for (double v : L.x_ticks_mm) {
      const int c = left + axis_offset(v, L.x_lo_mm, L.x_hi_mm, L.plot_width);
      fill_rect(img, c, plot_bottom + 1, c + 1, plot_bottom + 1 + tick, kBlack);
      draw_text(img, c, plot_bottom + 1 + tick + pad, tick_label(v), kBlack, s, Align::centre);
    }
    draw_text(img, left + L.plot_width / 2, plot_bottom + 1 + tick + pad + line_h + pad, "x, mm", kBlack, s, Align::centre);
  }
  // z axis, left of the first frame: z grows upwards, so rows count up from the last cell row.
  const int left0 = L.plot_left.front();
  for (double v : L.z_ticks_mm) {
    const int r = plot_bottom - 1 - axis_offset(v, L.z_lo_mm, L.z_hi_mm, L.plot_height);
    fill_rect(img, left0 - 1 - tick, r, left0 - 1, r + 1, kBlack);
    draw_text(img, left0 - 1 - tick - pad, r - cap / 2, tick_label(v), kBlack, s, Align::right);
  }
  draw_text_up(img, pad + (s - z_title.scale) * kCapHeight, L.plot_top + L.plot_height / 2, z_title.text, kBlack,
               z_title.scale, Align::centre);
  // Colour bar: the same grey mapping as the cells, eps_min at the bottom, 1 at the top.
  for (int r = 0; r < L.plot_height; ++r) {
    const double eps = 1.0 - (r + 0.5) / L.plot_height * (1.0 - o.eps_min);
    fill_rect(img, L.bar_left, L.plot_top + r, L.bar_left + L.bar_width, L.plot_top + r + 1, grey(grey_level(eps, o.eps_min)));
  }
  stroke_rect(img, L.bar_left - 1, L.plot_top - 1, L.bar_left + L.bar_width + 1, plot_bottom + 1, kBlack);
  const int bar_right = L.bar_left + L.bar_width + 1;
  for (double v : L.bar_ticks) {
    const int r = plot_bottom - 1 - axis_offset(v, o.eps_min, 1.0, L.plot_height);
    fill_rect(img, bar_right, r, bar_right + tick, r + 1, kBlack);
    draw_text(img, bar_right + tick + pad, r - cap / 2, tick_label(v), kBlack, s, Align::left);
  }
  draw_text_up(img, bar_right + tick + pad + bar_label_w + pad, L.plot_top + L.plot_height / 2, bar_title.text, kBlack,
               bar_title.scale, Align::centre);

  GreyImage out;
  out.width = img.width, out.height = img.height;
  out.pixels.resize(std::size_t(img.width) * img.height);
  for (std::size_t n = 0; n < out.pixels.size(); ++n) out.pixels[n] = img.pixels[3 * n];
  if (layout_out) *layout_out = std::move(L);
  return out;
}

namespace {

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(v >> s));
}

void chunk(std::vector<std::uint8_t>& out, const char type[5], const std::vector<std::uint8_t>& data) {
  put32(out, std::uint32_t(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put32(out, std::uint32_t(::crc32(0L, out.data() + start, uInt(out.size() - start))));
}

// PNG (ISO/IEC 15948): IHDR, one IDAT holding the zlib stream of the filtered scanlines, IEND.
std::vector<std::uint8_t> encode(int width, int height, int channels, const std::vector<std::uint8_t>& pixels) {
  if (width < 1 || height < 1) throw std::invalid_argument("encode_png: empty image");
  const std::size_t row = std::size_t(width) * channels;
  if (pixels.size() != row * height) throw std::invalid_argument("encode_png: pixel count does not match width × height");

  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, std::uint32_t(width));
  put32(ihdr, std::uint32_t(height));
  // bit depth 8; colour type 0 (grey) or 2 (RGB); deflate; filter method 0; no interlace
  ihdr.insert(ihdr.end(), {8, std::uint8_t(channels == 3 ? 2 : 0), 0, 0, 0});
  chunk(out, "IHDR", ihdr);

  // Scanlines, each led by filter type 0 (none): upscaled cells repeat whole rows and runs of
  // pixels, which deflate's back-references already capture.
  std::vector<std::uint8_t> raw;
  raw.reserve((row + 1) * height);
  for (int r = 0; r < height; ++r) {
    raw.push_back(0);
    raw.insert(raw.end(), pixels.begin() + std::ptrdiff_t(r * row), pixels.begin() + std::ptrdiff_t((r + 1) * row));
  }
  uLongf size = compressBound(uLong(raw.size()));
  std::vector<std::uint8_t> z(size);
  if (compress2(z.data(), &size, raw.data(), uLong(raw.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
    throw std::runtime_error("encode_png: zlib compress2 failed");
  z.resize(size);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  return out;
}

void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("write_png: cannot open " + path.string());
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!f) throw std::runtime_error("write_png: cannot write " + path.string());
}

}  // namespace

std::vector<std::uint8_t> encode_png(const GreyImage& img) { return encode(img.width, img.height, 1, img.pixels); }
std::vector<std::uint8_t> encode_png(const RgbImage& img) { return encode(img.width, img.height, 3, img.pixels); }
void write_png(const std::filesystem::path& path, const GreyImage& image) { write_bytes(path, encode_png(image)); }
void write_png(const std::filesystem::path& path, const RgbImage& image) { write_bytes(path, encode_png(image)); }

}  // namespace vb::analysis
