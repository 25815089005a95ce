// probe/void_fraction_map: the depth-averaged (over y) void fraction, the field the paper's
// photographs and analysis use (paper section 2.5). Every sample is a row of probes.h5
// /<name>/void_fraction holding nz x nx values (z slowest), with the grid in the group's
// attributes; optionally also a greyscale PNG per frame, bubbles bright like the experiment's
// photographs, with axes in mm, a colour bar and the frame's time. `vibrobed analyze` reads these frames.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>

#include "components/analysis/field2d.hpp"
#include "components/analysis/image.hpp"
#include "framework/core/component.hpp"
#include "framework/io/time_series.hpp"
#include "framework/parallel/ranks.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

class VoidFractionMap final : public Component {
 public:
  VoidFractionMap(const std::string& name, const ConfigView& cfg)
      : name_(name), every_(cfg.number("every")), field_(input<GridField>(cfg.string("field"))), png_(cfg.boolean("png")),
        eps_min_(cfg.number("png_eps_min")), upscale_(int(cfg.integer("png_upscale"))) {
    parallel::replicate_over_ranks(cfg);
  }
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext& ctx) override {
    field_ptr_ = field_.get();
    outputs_ = ctx.outputs;
    if (!outputs_) return;
    if (ctx.restarting) {
      writer_ = outputs_->reopen_series(name_, ctx.restart_time);
      frames_ = writer_->rows();
    }
    if (png_) std::filesystem::create_directories(outputs_->dir() / "images");
  }
  void advance(const StepInfo& s) override {
    if (!outputs_) return;
    const analysis::Field2D map = analysis::depth_average(*field_ptr_);
    if (!writer_) {
      writer_ = std::make_unique<io::TimeSeriesWriter>(outputs_->probes(), name_);
      writer_->add_column("void_fraction", "1", std::size_t(map.nx) * std::size_t(map.nz));
      const auto g = io::open_group(outputs_->probes().id(), name_);
      io::write_double_attribute(g.id(), "nx", map.nx);
      io::write_double_attribute(g.id(), "nz", map.nz);
      io::write_double_attribute(g.id(), "x0", map.x0);
      io::write_double_attribute(g.id(), "z0", map.z0);
      io::write_double_attribute(g.id(), "dx", map.dx);
      io::write_double_attribute(g.id(), "dz", map.dz);
      io::write_string_attribute(g.id(), "layout", "row-major (z, x), row 0 at the bottom, depth-averaged over y");
    }
    writer_->append(s.t_end, map.values);
    if (png_) {
      char file[64];
      std::snprintf(file, sizeof file, "%s_%06zu.png", name_.c_str(), frames_);
      analysis::FrameFigureOptions o;
      o.eps_min = eps_min_;
      o.upscale = upscale_;
      const double t = s.t_end;
      analysis::write_png(outputs_->dir() / "images" / file,
                          analysis::frame_figure(std::span(&map, 1), std::span(&t, 1), o));
    }
    ++frames_;
  }

 private:
  std::string name_;
  double every_;
  Input<GridField> field_;
  bool png_;
  double eps_min_;
  int upscale_;
  const GridField* field_ptr_ = nullptr;
  OutputFiles* outputs_ = nullptr;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
  std::size_t frames_ = 0;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(VoidFractionMap, "probe/void_fraction_map",
                            "depth-averaged void fraction frames (HDF5, optional PNG) for the paper's analysis");
}  // namespace vb
