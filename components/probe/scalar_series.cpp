// probe/scalar_series: records named scalars as extendible HDF5 time series in probes.h5,
// one group per probe, flushed at every sample so a run that dies keeps what it wrote.
// A quantity is either a scalar another component writes ({data: name, units: ...}) or a
// reduction of a particle set computed here at each sample ({particles: name, reduce: ...,
// component, percentile, region, kind}; components/probe/particle_reductions.hpp), whose units
// follow from the reduction.
#include <memory>

#include "components/probe/particle_filter_config.hpp"
#include "components/probe/particle_reductions.hpp"
#include "framework/core/component.hpp"
#include "framework/io/time_series.hpp"
#include "framework/scheduler/output_files.hpp"

namespace vb {
namespace {

using probe::Reduce;

const Choices<Reduce> kReductions{"probe/scalar_series", "quantities.*.reduce",
                                  {{"count", Reduce::count},
                                   {"centre_of_mass", Reduce::centre_of_mass},
                                   {"mean_velocity", Reduce::mean_velocity},
                                   {"rms_velocity", Reduce::rms_velocity},
                                   {"granular_temperature", Reduce::granular_temperature},
                                   {"kinetic_energy", Reduce::kinetic_energy},
                                   {"height_percentile", Reduce::height_percentile}}};
const Choices<probe::KindFilter> kKinds{"probe/scalar_series", "quantities.*.kind",
                                        {{"all", probe::KindFilter::all},
                                         {"free", probe::KindFilter::free},
                                         {"prescribed", probe::KindFilter::prescribed}}};
const Choices<int> kComponents{"probe/scalar_series", "quantities.*.component", {{"x", 0}, {"y", 1}, {"z", 2}}};

// The keys only a particle reduction has.
constexpr const char* kReductionKeys[] = {"reduce", "component", "percentile", "region", "kind"};

struct Quantity {
  std::string name, units;
  Input<double> data;                // {data: ...}
  Input<ParticleSet> particles;      // {particles: ...}
  probe::ReductionSpec spec;
};

class ScalarSeries final : public Component {
 public:
  ScalarSeries(const std::string& name, const ConfigView& cfg) : name_(name), every_(cfg.number("every")) {
    const auto q = cfg.child("quantities");
    for (const auto& key : q.keys()) quantities_.push_back(read_quantity(key, q.child(key)));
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
    for (const auto& q : quantities_) writer_->add_column(q.name, q.units);
  }
  void advance(const StepInfo& s) override {
    if (!writer_) return;
    row_.clear();
    for (const auto& q : quantities_)
      row_.push_back(q.data.declared() ? *q.data : probe::reduce_particles(*q.particles, q.spec, selection_));
    writer_->append(s.t_end, row_);
  }

 private:
  Quantity read_quantity(const std::string& key, const ConfigView& c) {
    Quantity out;
    out.name = key;
    if (c.has("data") == c.has("particles"))
      c.fail("", "give either 'data' (the name of a scalar to record) or 'particles' with 'reduce' (a reduction "
                 "of that particle set), not " + std::string(c.has("data") ? "both" : "neither"));
    if (c.has("data")) {
      for (const char* k : kReductionKeys)
        if (c.has(k)) c.fail(k, "belongs to a particle reduction ('particles: ...'), not to a recorded scalar ('data: ...')");
      if (!c.has("units")) c.fail("units", "required with 'data': the SI units of the recorded scalar");
      out.units = c.string("units");
      out.data = input<double>(c.string("data"));
      return out;
    }
    if (!c.has("reduce")) c.fail("reduce", "required with 'particles': one of " + quoted_list(kReductions.names()));
    probe::ReductionSpec& spec = out.spec;
    spec.reduce = c.choice("reduce", kReductions);
    const std::string reduce = c.string("reduce");
    out.units = probe::units_of(spec.reduce);
    if (c.has("units") && c.string("units") != out.units)
      c.fail("units", "'reduce: " + reduce + "' is in \"" + out.units + "\"; leave 'units' out or give that");
    switch (probe::component_use(spec.reduce)) {
      case probe::ComponentUse::required:
        if (!c.has("component")) c.fail("component", "'reduce: " + reduce + "' needs a component: x, y or z");
        break;
      case probe::ComponentUse::none:
        if (c.has("component")) c.fail("component", "'reduce: " + reduce + "' takes no component");
        break;
      case probe::ComponentUse::optional: break;
    }
    if (c.has("component")) spec.axis = c.choice("component", kComponents);
    if (spec.reduce == Reduce::height_percentile) {
      if (!c.has("percentile")) c.fail("percentile", "'reduce: height_percentile' needs 'percentile' (0-100; 50 is the median height)");
      spec.percent = c.number("percentile");
      if (!(spec.percent >= 0.0 && spec.percent <= 100.0)) c.fail("percentile", "must lie in [0, 100]");
    } else if (c.has("percentile")) {
      c.fail("percentile", "only 'reduce: height_percentile' takes a percentile");
    }
    spec.filter = probe::read_particle_filter(c, kKinds);
    out.particles = input<ParticleSet>(c.string("particles"));
    return out;
  }

  std::string name_;
  double every_;
  std::vector<Quantity> quantities_;
  std::vector<double> row_;
  std::vector<std::size_t> selection_;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(ScalarSeries, "probe/scalar_series",
                            "time series of named scalars and particle reductions into probes.h5");
}  // namespace vb
