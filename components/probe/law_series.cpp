// probe/law_series: samples prescribed laws (gravity, inlet velocity, the shaker) at the probe's
// times, so a run's outputs show which motions a method applies (the methods differ exactly
// there, paper Tables 2-3).
#include <memory>

#include "framework/core/component.hpp"
#include "framework/io/time_series.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

class LawSeries final : public Component {
 public:
  LawSeries(const std::string& name, const ConfigView& cfg) : name_(name), every_(cfg.number("every")) {
    for (const auto& n : cfg.strings("vector_laws")) vectors_.push_back(input<VectorLawPtr>(n));
    for (const auto& n : cfg.strings("motion_laws")) motions_.push_back(input<MotionLawPtr>(n));
  }
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext& ctx) override {
    if (!ctx.outputs) return;
    if (ctx.restarting) {
      writer_ = ctx.outputs->reopen_series(name_, ctx.restart_time);
      return;
    }
    writer_ = std::make_unique<io::TimeSeriesWriter>(ctx.outputs->probes(), name_);
    for (const auto& v : vectors_) writer_->add_column(v.name(), "SI", 3);
    for (const auto& m : motions_) {
      const std::string& n = m.name();
      writer_->add_column(n + ".displacement", "m");
      writer_->add_column(n + ".velocity", "m/s");
      writer_->add_column(n + ".acceleration", "m/s^2");
    }
  }
  void advance(const StepInfo& s) override {
    if (!writer_) return;
    std::vector<double> row;
    for (const auto& v : vectors_) {
      const Eigen::Vector3d x = (*v)->at(s.t_end);
      row.insert(row.end(), {x.x(), x.y(), x.z()});
    }
    for (const auto& m : motions_) {
      const Kinematics k = (*m)->at(s.t_end);
      row.insert(row.end(), {k.displacement, k.velocity, k.acceleration});
    }
    writer_->append(s.t_end, row);
  }

 private:
  std::string name_;
  double every_;
  std::vector<Input<VectorLawPtr>> vectors_;
  std::vector<Input<MotionLawPtr>> motions_;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(LawSeries, "probe/law_series", "samples gravity, inlet and motion laws over time");
}  // namespace vb
