#include "components/probe/particle_filter_config.hpp"

namespace vb::probe {

ParticleFilter read_particle_filter(const ConfigView& cfg, const Choices<KindFilter>& kinds) {
  ParticleFilter f;
  if (cfg.has("kind")) f.kind = cfg.choice("kind", kinds);
  if (cfg.has("region")) {
    const ConfigView r = cfg.child("region");
    const auto lo = r.numbers("lo"), hi = r.numbers("hi");
    if (lo.size() != 3) r.fail("lo", "a corner of the region is [x, y, z]");
    if (hi.size() != 3) r.fail("hi", "a corner of the region is [x, y, z]");
    f.lo = {lo[0], lo[1], lo[2]};
    f.hi = {hi[0], hi[1], hi[2]};
    if (!(f.hi.array() > f.lo.array()).all()) r.fail("hi", "every component must exceed 'lo'");
    f.has_region = true;
  }
  if (cfg.has("stride")) {
    const std::int64_t s = cfg.integer("stride");
    if (s < 1) cfg.fail("stride", "must be at least 1");
    f.stride = std::uint64_t(s);
  }
  return f;
}

}  // namespace vb::probe
