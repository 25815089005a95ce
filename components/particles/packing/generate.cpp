#include "components/particles/packing/generate.hpp"

#include <cmath>
#include <numbers>

#include "framework/core/errors.hpp"

namespace vb {
namespace {

// splitmix64: a tiny, well-mixed generator whose output is fixed by its definition.
std::uint64_t next_bits(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform01(std::uint64_t& s) { return double(next_bits(s) >> 11) * 0x1.0p-53; }

double standard_normal(std::uint64_t& s) {
  const double u1 = 1.0 - uniform01(s), u2 = uniform01(s);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double largest_diameter(const SizeDistribution& s) { return s.sd > 0 ? s.max : s.mean; }

}  // namespace

double draw_diameter(const SizeDistribution& s, std::uint64_t& state) {
  if (s.sd <= 0.0) return s.mean;
  for (int tries = 0; tries < 1000; ++tries) {
    const double d = s.mean + s.sd * standard_normal(state);
    if (d >= s.min && d <= s.max) return d;
  }
  throw ConfigError("size distribution: truncation [min, max] excludes almost all of the normal distribution");
}

std::int64_t count_for_fraction(const GenerateRequest& req) {
  // Mean particle volume of the (truncated) distribution, by a fixed-seed sample of the very
  // draws used, so the count is reproducible.
  std::uint64_t s = req.seed ^ 0xA5A5A5A5ull;
  double volume = 0.0;
  const int samples = req.size.sd > 0 ? 20000 : 1;
  for (int i = 0; i < samples; ++i) {
    const double d = draw_diameter(req.size, s);
    volume += std::numbers::pi / 6.0 * d * d * d;
  }
  volume /= samples;
  const Eigen::Vector3d ext = req.hi - req.lo;
  return std::int64_t(std::llround(req.packing_fraction * ext.prod() / volume));
}

Packing generate_loose_packing(const GenerateRequest& req, double* rose_to) {
  const std::int64_t n = req.count > 0 ? req.count : count_for_fraction(req);
  const double dmax = largest_diameter(req.size);
  const double pitch = 1.02 * dmax;
  const Eigen::Vector3d ext = req.hi - req.lo;
  const int nx = int(std::floor(ext.x() / pitch)), ny = int(std::floor(ext.y() / pitch));
  if (nx < 1 || ny < 1)
    throw ConfigError("generate: region is narrower than one particle (" + std::to_string(ext.x()) + " x " +
                      std::to_string(ext.y()) + " m for diameter " + std::to_string(dmax) + " m)");
  Packing p;
  p.position.reserve(std::size_t(n));
  std::uint64_t state = req.seed;
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int64_t layer = k / (std::int64_t(nx) * ny), in_layer = k % (std::int64_t(nx) * ny);
    const int i = int(in_layer % nx), j = int(in_layer / nx);
    const double d = draw_diameter(req.size, state);
    // Jitter inside the lattice cell keeps the pour from stacking in columns.
    const double room = 0.5 * (pitch - d);
    const double jx = (2.0 * uniform01(state) - 1.0) * room, jy = (2.0 * uniform01(state) - 1.0) * room;
    p.position.emplace_back(req.lo.x() + (i + 0.5) * pitch + jx, req.lo.y() + (j + 0.5) * pitch + jy,
                            req.lo.z() + (double(layer) + 0.5) * pitch);
    p.diameter.push_back(d);
    p.kind.push_back(0);
  }
  if (rose_to) *rose_to = p.size() ? p.position.back().z() + 0.5 * pitch : req.lo.z();
  return p;
}

}  // namespace vb
