// probe/particle_snapshot: every `every` seconds, the particles to <results>/<file>.h5 with an
// XDMF index beside it (Polyvertex grids: ParaView opens <file>.xmf as a time series) and,
// optionally, the same frames as LAMMPS-style dump text (<file>.dump, for OVITO). Each snapshot
// holds position, velocity, diameter, kind (0 free, 1 prescribed) and id, and on request the
// angular velocity, the fluid force (the coupling's particle_forces datum) and the contact count
// (particles/dem's <writes>.contacts). A region, a kind and a stride (ids that are multiples of
// it: a fixed subset for big runs) choose the particles (components/probe/particle_reductions.hpp).
#include <limits>
#include <memory>

#include "components/probe/particle_filter_config.hpp"
#include "framework/core/component.hpp"
#include "framework/io/particle_snapshot.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

const Choices<probe::KindFilter> kKinds{"probe/particle_snapshot", "kind",
                                        {{"all", probe::KindFilter::all},
                                         {"free", probe::KindFilter::free},
                                         {"prescribed", probe::KindFilter::prescribed}}};

io::ParticleColumn column(std::string name, std::string units, int width, bool integer, std::vector<std::string> dump) {
  io::ParticleColumn c;
  c.name = std::move(name);
  c.units = std::move(units);
  c.width = width;
  c.integer = integer;
  c.dump_names = std::move(dump);
  return c;
}

void push(io::ParticleColumn& c, const Eigen::Vector3d& v) { c.real.insert(c.real.end(), {v.x(), v.y(), v.z()}); }

class ParticleSnapshot final : public Component {
 public:
  ParticleSnapshot(const std::string& name, const ConfigView& cfg)
      : where_(cfg.location().str() + ": " + cfg.path()), every_(cfg.number("every")), file_(cfg.string("file")),
        particles_(input<ParticleSet>(cfg.string("particles"))), angular_(cfg.boolean("angular_velocity")),
        dump_(cfg.boolean("lammps_dump")), filter_(probe::read_particle_filter(cfg, kKinds)) {
    fluid_ = input_named_by<ParticleForces>(cfg, "fluid_forces");
    contacts_ = input_named_by<ParticleCounts>(cfg, "contacts");
  }
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext& ctx) override {
    if (!ctx.outputs) return;
    outputs_ = ctx.outputs;
    using Mode = io::ParticleSnapshotWriter::Mode;
    writer_ = std::make_unique<io::ParticleSnapshotWriter>(ctx.outputs->dir().string(), file_,
                                                           ctx.restarting ? Mode::append : Mode::create, dump_,
                                                           ctx.restarting ? ctx.restart_time : std::numeric_limits<double>::infinity());
  }
  void advance(const StepInfo& s) override {
    if (!writer_) return;
    writer_->write(frame(s));
    outputs_->stamp_once(writer_->h5_path());  // provenance: the resolved pipeline travels inside the file
  }

 private:
  io::ParticleFrame frame(const StepInfo& s) {
    const ParticleSet& p = *particles_;
    probe::select_particles(p, filter_, selection_);
    const ParticleForces* fluid = fluid_.declared() ? fluid_.get() : nullptr;
    const ParticleCounts* contacts = contacts_.declared() ? contacts_.get() : nullptr;
    if (contacts && contacts->count.size() != p.n_owned)
      throw RunError(where_ + ": contacts: '" + contacts_.name() + "' holds " + std::to_string(contacts->count.size()) +
                     " counts for " + std::to_string(p.n_owned) + " particles");

    io::ParticleFrame f;
    f.time = s.t_end;
    f.step = s.tick;
    f.count = selection_.size();
    f.columns.push_back(column("position", "m", 3, false, {"x", "y", "z"}));
    f.columns.push_back(column("velocity", "m/s", 3, false, {"vx", "vy", "vz"}));
    f.columns.push_back(column("diameter", "m", 1, false, {"radius"}));
    f.columns.back().dump_scale = 0.5;
    f.columns.push_back(column("kind", "1", 1, true, {"type"}));
    f.columns.back().dump_offset = 1;  // LAMMPS types start at 1: 1 free, 2 prescribed
    f.columns.push_back(column("id", "1", 1, true, {"id"}));
    if (angular_) f.columns.push_back(column("angular_velocity", "rad/s", 3, false, {"omegax", "omegay", "omegaz"}));
    if (fluid) f.columns.push_back(column("fluid_force", "N", 3, false, {"fluid_fx", "fluid_fy", "fluid_fz"}));
    if (contacts) f.columns.push_back(column("contacts", "1", 1, true, {"contacts"}));
    for (auto& c : f.columns) (c.integer ? c.whole.reserve(f.count) : c.real.reserve(f.count * std::size_t(c.width)));

    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t i : selection_) {
      std::size_t c = 0;
      push(f.columns[c++], p.position[i]);
      push(f.columns[c++], p.velocity[i]);
      f.columns[c++].real.push_back(2.0 * p.radius[i]);
      f.columns[c++].whole.push_back(std::int64_t(p.kind[i]));
      f.columns[c++].whole.push_back(std::int64_t(p.id[i]));
      if (angular_) push(f.columns[c++], p.angular_velocity[i]);
      // The force the DEM applied over the coupling step ending now; at t = 0, before the coupling's
      // first step, none has acted yet: zero (not NaN, which would make two identical runs
      // differ in `vibrobed diff`).
      if (fluid) push(f.columns[c++], i < fluid->force.size() ? fluid->force[i] : Eigen::Vector3d::Zero());
      if (contacts) f.columns[c++].whole.push_back(std::int64_t(contacts->count[i]));
      lo = lo.cwiseMin(p.position[i] - Eigen::Vector3d::Constant(p.radius[i]));
      hi = hi.cwiseMax(p.position[i] + Eigen::Vector3d::Constant(p.radius[i]));
    }
    // The dump's box: the region where one is given, else what the written spheres occupy.
    if (filter_.has_region) f.box_lo = filter_.lo, f.box_hi = filter_.hi;
    else if (f.count > 0) f.box_lo = lo, f.box_hi = hi;
    return f;
  }

  std::string where_;
  double every_;
  std::string file_;
  Input<ParticleSet> particles_;
  Input<ParticleForces> fluid_;
  Input<ParticleCounts> contacts_;
  bool angular_, dump_;
  probe::ParticleFilter filter_;
  std::vector<std::size_t> selection_;
  std::unique_ptr<io::ParticleSnapshotWriter> writer_;
  OutputFiles* outputs_ = nullptr;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(ParticleSnapshot, "probe/particle_snapshot",
                            "particles to HDF5 + XDMF (ParaView) and optionally LAMMPS dump text (OVITO)");
}  // namespace vb
