// probe/point_monitor and probe/pressure_drop: what the reference case monitored in the gas.
// point_monitor samples void fraction, pressure and interstitial gas velocity at given points
// (trilinear, like the coupling); pressure_drop gives the drop between pairs of heights from
// horizontally averaged cell pressures (the bed's and the distributor's, paper section 2.3).
#include <cmath>
#include <memory>

#include "components/coupling/interpolation.hpp"
#include "components/gas/gas_view.hpp"
#include "framework/core/component.hpp"
#include "framework/io/time_series.hpp"
#include "framework/parallel/ranks.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

std::unique_ptr<io::TimeSeriesWriter> open_series(SetupContext& ctx, const std::string& name) {
  if (!ctx.outputs || !ctx.restarting) return nullptr;
  return ctx.outputs->reopen_series(name, ctx.restart_time);
}

class PointMonitor final : public Component {
 public:
  PointMonitor(const std::string& name, const ConfigView& cfg) : name_(name), every_(cfg.number("every")), gas_(input<GasView>(cfg.string("gas"))) {
    parallel::replicate_over_ranks(cfg);
    const auto pts = cfg.child("points");
    for (const auto& key : pts.keys()) {
      const auto v = pts.numbers(key);
      if (v.size() != 3) pts.fail(key, "a point needs [x, y, z]");
      labels_.push_back(key);
      points_.emplace_back(v[0], v[1], v[2]);
    }
  }
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext& ctx) override {
    view_ = gas_.get();
    outputs_ = ctx.outputs;
    writer_ = open_series(ctx, name_);
  }
  void advance(const StepInfo& s) override {
    if (!outputs_ || !view_->fields) return;
    if (!writer_) {
      writer_ = std::make_unique<io::TimeSeriesWriter>(outputs_->probes(), name_);
      for (const auto& l : labels_) {
        writer_->add_column(l + ".void_fraction", "1");
        writer_->add_column(l + ".pressure", "Pa");
        writer_->add_column(l + ".gas_velocity", "m/s", 3);
      }
    }
    std::vector<double> row;
    for (const auto& x : points_) {
      const gas::GasSample g = gas::sample_gas(view_->layout->grid(), *view_->fields, x);
      // Isothermal ideal gas: p = rho R T / M.
      const double p = g.density * gas::gas_constant * view_->properties.temperature / view_->properties.molar_mass;
      row.insert(row.end(), {g.void_fraction, p, g.velocity.x(), g.velocity.y(), g.velocity.z()});
    }
    writer_->append(s.t_end, row);
  }

 private:
  std::string name_;
  double every_;
  Input<GasView> gas_;
  std::vector<std::string> labels_;
  std::vector<Eigen::Vector3d> points_;
  const GasView* view_ = nullptr;
  OutputFiles* outputs_ = nullptr;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
};

class PressureDrop final : public Component {
 public:
  PressureDrop(const std::string& name, const ConfigView& cfg) : name_(name), every_(cfg.number("every")), field_(input<GridField>(cfg.string("field"))) {
    parallel::replicate_over_ranks(cfg);
    const auto spans = cfg.child("spans");
    for (const auto& key : spans.keys()) {
      const auto v = spans.numbers(key);
      if (v.size() != 2 || !(v[1] > v[0])) spans.fail(key, "a span is [z_bottom, z_top] with z_top > z_bottom");
      labels_.push_back(key);
      spans_.emplace_back(v[0], v[1]);
    }
  }
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext& ctx) override {
    p_ = field_.get();
    outputs_ = ctx.outputs;
    writer_ = open_series(ctx, name_);
  }
  void advance(const StepInfo& s) override {
    if (!outputs_ || p_->values.empty()) return;
    if (!writer_) {
      writer_ = std::make_unique<io::TimeSeriesWriter>(outputs_->probes(), name_);
      for (const auto& l : labels_) writer_->add_column(l, "Pa");
    }
    std::vector<double> row;
    for (const auto& [lo, hi] : spans_) row.push_back(plane_mean(lo) - plane_mean(hi));
    writer_->append(s.t_end, row);
  }

 private:
  // Horizontal mean of the cell pressures, linear between the two cell rows around z.
  double plane_mean(double z) const {
    const auto& g = p_->grid;
    const double s = (z - g.origin.z()) / g.spacing.z() - 0.5;
    const int k0 = std::clamp(int(std::floor(s)), 0, g.cells[2] - 1), k1 = std::min(k0 + 1, g.cells[2] - 1);
    const double w = std::clamp(s - k0, 0.0, 1.0);
    auto row = [&](int k) {
      double sum = 0;
      for (int j = 0; j < g.cells[1]; ++j)
        for (int i = 0; i < g.cells[0]; ++i) sum += (*p_)(i, j, k);
      return sum / (g.cells[0] * g.cells[1]);
    };
    return (1 - w) * row(k0) + w * row(k1);
  }
  std::string name_;
  double every_;
  Input<GridField> field_;
  std::vector<std::string> labels_;
  std::vector<std::pair<double, double>> spans_;
  const GridField* p_ = nullptr;
  OutputFiles* outputs_ = nullptr;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(PointMonitor, "probe/point_monitor", "gas void fraction, pressure and velocity at points");
VIBROBED_REGISTER_COMPONENT(PressureDrop, "probe/pressure_drop", "pressure drop between heights (bed, distributor)");
}  // namespace vb
