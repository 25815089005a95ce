// particles/group: spheres handed to the DEM, from a packing file or generated in a region;
// free unless they follow a motion law. The base ParticleGroupComponent also serves
// distributor/packed (components/distributor/packed.cpp).
#include "components/particles/particle_group.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "components/particles/packing/packing_file.hpp"

namespace vb {
namespace {

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// A `generate:` (or `stand_in:`) block: a region to fill with a loose lattice.
GenerateRequest parse_generate(const ConfigView& g) {
  GenerateRequest r;
  r.lo = vec3(g.numbers("lo"));
  r.hi = vec3(g.numbers("hi"));
  if (!(r.hi.array() > r.lo.array()).all()) g.fail("hi", "every component must exceed 'lo'");
  const auto d = g.child("diameter");
  r.size.mean = d.number("mean");
  r.size.sd = d.number("sd");
  r.size.min = d.has("min") ? d.number("min") : r.size.mean;
  r.size.max = d.has("max") ? d.number("max") : r.size.mean;
  if (r.size.sd > 0 && !(d.has("min") && d.has("max"))) d.fail("sd", "a normal distribution needs its truncation 'min' and 'max'");
  if (r.size.sd > 0 && !(r.size.min <= r.size.mean && r.size.mean <= r.size.max)) d.fail("mean", "must lie within [min, max]");
  if (g.has("count") == g.has("packing_fraction")) g.fail("", "give exactly one of 'count' or 'packing_fraction'");
  if (g.has("count")) r.count = g.integer("count");
  else r.packing_fraction = g.number("packing_fraction");
  r.seed = std::uint64_t(g.integer("seed"));
  return r;
}

}  // namespace

ParticleGroupComponent::ParticleGroupComponent(const std::string& name, const ConfigView& cfg, bool prescribed)
    : output_(output<ParticleGroup>(cfg.has("writes") ? cfg.string("writes") : name)), material_(cfg.string("material")),
      motion_(input_named_by<MotionLawPtr>(cfg, "motion")), prescribed_(prescribed || motion_.declared()) {
  if (cfg.has("file") == cfg.has("generate"))
    cfg.fail("", "give exactly one of 'file' (a packing to read) or 'generate' (a region to fill)");
  if (cfg.has("file")) {
    file_ = cfg.resolve_path("file");
    file_key_ = cfg.location("file").str() + ": " + cfg.key_path("file");
    if (!std::filesystem::exists(file_)) {
      // A packing another pipeline makes (the pours of the full case): `vibrobed check` and
      // `vibrobed graph` build everything else with the declared stand-in, so the pipeline is
      // checked (and its graph drawn) before the pour.
      if (!(check_mode() && cfg.has("stand_in")))
        cfg.fail("file", "particle file '" + file_ + "' not found" +
                             (cfg.has("stand_in") ? std::string(" (its stand_in is used only by vibrobed check and graph)") : ""));
      request_ = parse_generate(cfg.child("stand_in"));
      spdlog::warn("{}: particle file '{}' does not exist yet; checked with its stand_in ({} particles)", file_key_,
                   file_, request_.count);
      file_.clear();
    }
  } else {
    request_ = parse_generate(cfg.child("generate"));
  }
  if (cfg.has("z_range")) {
    const auto z = cfg.numbers("z_range");
    z_lo_ = z[0], z_hi_ = z[1];
  }
}

void ParticleGroupComponent::setup(SetupContext&) {
  Packing p;
  if (!file_.empty()) {
    try {
      p = read_packing(file_);
    } catch (const ConfigError& e) {
      throw ConfigError(file_key_ + ": " + e.what());
    }
  } else {
    p = generate_loose_packing(request_);
  }
  ParticleGroup& g = *output_;
  g = ParticleGroup{};
  g.name = output_.name();
  g.material = material_;
  g.prescribed = prescribed_;
  if (motion_.declared()) g.motion = *motion_;
  else if (prescribed_) g.motion = std::make_shared<StationaryLaw>();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.position[i].z() < z_lo_ || p.position[i].z() > z_hi_) continue;
    g.position.push_back(p.position[i]);
    g.diameter.push_back(p.diameter[i]);
  }
}

namespace {
class FreeGroup final : public ParticleGroupComponent {
 public:
  FreeGroup(const std::string& name, const ConfigView& cfg) : ParticleGroupComponent(name, cfg, false) {}
};
}  // namespace

VIBROBED_REGISTER_COMPONENT(FreeGroup, "particles/group", "particles from a packing file or generated in a region");
}  // namespace vb
