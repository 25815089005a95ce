// probe/scalar_series: records named scalars as extendible HDF5 time series in probes.h5,
// one group per probe, flushed at every sample so a run that dies keeps what it wrote.
#include <memory>

#include "framework/core/component.hpp"
#include "framework/io/time_series.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

class ScalarSeries final : public Component {
 public:
  ScalarSeries(const std::string& name, const ConfigView& cfg) : name_(name), every_(cfg.number("every")) {
    const auto q = cfg.child("quantities");
    for (const auto& key : q.keys()) {
      quantities_.push_back(key);
      units_.push_back(q.child(key).string("units"));
      values_.push_back(input<double>(q.child(key).string("data")));
    }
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
    for (std::size_t i = 0; i < quantities_.size(); ++i) writer_->add_column(quantities_[i], units_[i]);
  }
  void advance(const StepInfo& s) override {
    if (!writer_) return;
    row_.clear();
    for (const auto& v : values_) row_.push_back(*v);
    writer_->append(s.t_end, row_);
  }

 private:
  std::string name_;
  double every_;
  std::vector<std::string> quantities_, units_;
  std::vector<Input<double>> values_;
  std::vector<double> row_;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(ScalarSeries, "probe/scalar_series", "time series of named scalars into probes.h5");
}  // namespace vb
