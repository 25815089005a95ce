#pragma once
// Reading a ParticleFilter (components/probe/particle_reductions.hpp) from a probe's
// configuration: `region: {lo: [x, y, z], hi: [x, y, z]}`, `kind: all | free | prescribed` and,
// where the probe has one, `stride`. The kind table is the caller's: each component registers its
// own for its own key path (framework/config/choices.hpp).
#include "components/probe/particle_reductions.hpp"
#include "framework/config/config_view.hpp"

namespace vb::probe {

// Keys absent from `cfg` leave the filter's defaults (every kind, no region, stride 1).
ParticleFilter read_particle_filter(const ConfigView& cfg, const Choices<KindFilter>& kinds);

}  // namespace vb::probe
