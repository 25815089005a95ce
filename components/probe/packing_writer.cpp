// probe/packing_writer: writes the particles (position, diameter, kind) to a packing file at the
// end of the run, so a pour pipeline hands its settled bed to the pipelines that read it
// (particles/group file:, distributor/packed file:). Optional z range and kind filter.
#include <filesystem>

#include "components/particles/packing/packing_file.hpp"
#include "framework/core/component.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

// Which particles go into the file.
enum class Kind { all, free, prescribed };
const Choices<Kind> kKinds{"probe/packing_writer", "kind",
                           {{"all", Kind::all}, {"free", Kind::free}, {"prescribed", Kind::prescribed}}};

class PackingWriter final : public Component {
 public:
  PackingWriter(const std::string&, const ConfigView& cfg)
      : particles_(input<ParticleSet>(cfg.string("particles"))), file_(cfg.string("file")), every_(cfg.number("every")),
        kind_(cfg.choice("kind", kKinds)) {
    if (cfg.has("z_range")) {
      const auto z = cfg.numbers("z_range");
      z_lo_ = z[0], z_hi_ = z[1];
    }
  }
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext& ctx) override {
    p_ = particles_.get();
    if (ctx.outputs) path_ = std::filesystem::path(file_).is_absolute() ? file_ : (ctx.outputs->dir() / file_).string();
  }
  void advance(const StepInfo&) override {}
  void finish() override {
    if (path_.empty()) return;
    Packing out;
    for (std::size_t i = 0; i < p_->n_owned; ++i) {
      const bool prescribed = p_->kind[i] == std::uint8_t(ParticleKind::prescribed);
      if ((kind_ == Kind::free && prescribed) || (kind_ == Kind::prescribed && !prescribed)) continue;
      if (p_->position[i].z() < z_lo_ || p_->position[i].z() > z_hi_) continue;
      out.position.push_back(p_->position[i]);
      out.diameter.push_back(2.0 * p_->radius[i]);
      out.kind.push_back(p_->kind[i]);
    }
    const auto ext = std::filesystem::path(path_).extension();
    if (ext == ".h5" || ext == ".hdf5") write_packing_h5(path_, out);
    else write_packing_csv(path_, out);
  }

 private:
  Input<ParticleSet> particles_;
  std::string file_;
  double every_;
  Kind kind_;
  double z_lo_ = -1e300, z_hi_ = 1e300;
  const ParticleSet* p_ = nullptr;
  std::string path_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(PackingWriter, "probe/packing_writer", "writes the final particles to a packing file (CSV or HDF5)");
}  // namespace vb
