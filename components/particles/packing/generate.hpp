#pragma once
// Loose initial packings to pour: particles on a jittered lattice in a region, sizes fixed or
// from a truncated normal distribution, deterministic for a seed. The DEM then pours and settles
// them under gravity; probe/packing_writer saves the settled bed for the next pipeline.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "framework/data/packing.hpp"

namespace vb {

struct SizeDistribution {
  double mean = 5e-4;  // m; the fixed diameter when sd == 0
  double sd = 0.0;     // m
  double min = 0.0, max = 0.0;  // truncation (used when sd > 0)
};

struct GenerateRequest {
  Eigen::Vector3d lo, hi;  // region to fill, m
  SizeDistribution size;
  std::int64_t count = 0;          // exact number of particles, or
  double packing_fraction = 0.0;   // target settled solid fraction of the region
  std::uint64_t seed = 1;
};

// Diameter draws by inverse-CDF-free rejection from a normal (Box-Muller on our own uniform
// bits), so the sequence is the same on every standard library.
double draw_diameter(const SizeDistribution& s, std::uint64_t& state);

// The particles, lowest layers first. The lattice pitch is 1.02 x the largest possible diameter,
// so nothing overlaps; if the region holds too few lattice sites the lattice continues above the
// region (the particles fall into it), and `rose_to` reports the top.
Packing generate_loose_packing(const GenerateRequest& req, double* rose_to = nullptr);

// Number of particles that fill `fraction` of the region's volume at the mean particle volume
// of the distribution.
std::int64_t count_for_fraction(const GenerateRequest& req);

}  // namespace vb
