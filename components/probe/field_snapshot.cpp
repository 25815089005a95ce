// probe/field_snapshot: cell-centred grid fields to <results>/<file>.h5 with an XDMF index
// beside it, so ParaView opens the time series directly.
#include <memory>

#include "framework/core/component.hpp"
#include "framework/io/field_snapshot.hpp"
#include "framework/parallel/ranks.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

class FieldSnapshot final : public Component {
 public:
  FieldSnapshot(const std::string&, const ConfigView& cfg)
      : every_(cfg.number("every")), file_(cfg.string("file")) {
    parallel::replicate_over_ranks(cfg);
    for (const auto& f : cfg.strings("fields")) fields_.push_back(input<GridField>(f));
  }
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext& ctx) override {
    for (const auto& f : fields_) refs_.push_back({f.name(), f.get()});
    if (!ctx.outputs) return;
    outputs_ = ctx.outputs;
    writer_ = std::make_unique<io::FieldSnapshotWriter>(
        ctx.outputs->dir().string(), file_,
        ctx.restarting ? io::FieldSnapshotWriter::Mode::append : io::FieldSnapshotWriter::Mode::create,
        ctx.restart_time);  // on a restart, snapshots after the checkpoint are dropped first
  }
  void advance(const StepInfo& s) override {
    if (!writer_) return;
    writer_->write(s.t_end, refs_);
    outputs_->stamp_once(writer_->h5_path());  // provenance: the resolved pipeline travels inside the file
  }

 private:
  double every_;
  std::vector<Input<GridField>> fields_;
  std::string file_;
  std::vector<io::FieldRef> refs_;
  std::unique_ptr<io::FieldSnapshotWriter> writer_;
  OutputFiles* outputs_ = nullptr;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(FieldSnapshot, "probe/field_snapshot", "grid fields to HDF5 + XDMF (opens in ParaView)");
}  // namespace vb
