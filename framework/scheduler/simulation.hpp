#pragma once
// A validated, wired pipeline: its components, their data and the execution plan.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "framework/config/pipeline_file.hpp"
#include "framework/core/component.hpp"
#include "framework/scheduler/schedule.hpp"

namespace vb {

struct ComponentTiming {
  std::int64_t calls = 0;
  double seconds = 0.0;
};

struct RunHooks {
  // Polled at the end of every macro step (the tick, for a poll that must be cheap or collective):
  // a run stops only where every component's interval ends, so the checkpoint it leaves is a
  // state any restart can continue from (inside a gas interval the coupling's void fraction and
  // reaction for the gas's step are written and not yet read, and no checkpoint holds them).
  std::function<bool(std::int64_t tick)> stop_requested;
  std::int64_t checkpoint_ticks = 0;     // call `checkpoint` every this many ticks (0: never)
  std::function<void()> checkpoint;
  // The last good state for a failure checkpoint: `snapshot` is called once the initial state
  // is recorded and then every this many ticks (0: never). A component's RunError then leaves
  // run() with the state of at most this many ticks before the failing step at hand.
  std::int64_t snapshot_ticks = 0;
  std::function<void()> snapshot;
};

class Simulation {
 public:
  // Validates the whole pipeline against the schemas, constructs every component and builds the
  // schedule. Every error found is reported at once in one ConfigError.
  explicit Simulation(ResolvedPipeline pipeline);
  ~Simulation();

  // Calls every component's set-up in execution order. `outputs` is null for `vibrobed check`.
  void setup(OutputFiles* outputs);
  // Steps until run.end_time (or until hooks.stop_requested() turns true). Progress lines go to
  // `progress` every run.progress_interval wall seconds. A RunError from a component comes out
  // prefixed with the component's name, type and the time of the step it failed in.
  void run(std::ostream* progress = nullptr, const RunHooks& hooks = {});
  void finish();

  const Schedule& schedule() const { return schedule_; }
  const ResolvedPipeline& pipeline() const { return pipeline_; }
  const nlohmann::json& run_settings() const { return pipeline_.value["run"]; }
  Component* find(const std::string& name) const;
  DataStore& data() { return data_; }

  double end_time() const { return end_time_; }
  double time() const { return double(tick_) * schedule_.base_dt; }
  std::int64_t tick() const { return tick_; }
  std::int64_t end_tick() const { return end_tick_; }

  // Complete state (scheduler clock and every component) for checkpoint/restart.
  std::map<std::string, StateArchive> save_state() const;
  // Restores a checkpoint. Call before setup() with the state's tick via restart_at(), then
  // load_state() after setup().
  void restart_at(std::int64_t tick);
  void load_state(const std::map<std::string, StateArchive>& state);
  static std::int64_t checkpoint_tick(const std::map<std::string, StateArchive>& state);

  // LAMMPS-style breakdown of where the wall time went. Over ranks (framework/parallel) it is a
  // reduction that every rank must call; the root's text gives min, mean and max over the ranks.
  std::string timing_table() const;

 private:
  std::string timing_table_over_ranks() const;
  void advance_component(std::size_t i, std::int64_t tick_begin, std::int64_t tick_end);
  void bind_ports();
  void take_snapshots(std::int64_t tick);  // copies for lagged reads whose step begins at `tick`

  ResolvedPipeline pipeline_;
  std::vector<std::unique_ptr<Component>> components_;
  Schedule schedule_;
  DataStore data_;
  std::vector<ComponentTiming> timing_;
  std::vector<std::size_t> solver_order_, observer_order_;
  struct SnapshotCopy {
    std::int64_t every_ticks;
    std::string from, to;
    std::function<void(DataStore&, const std::string&, const std::string&)> copy;
  };
  std::vector<SnapshotCopy> snapshot_copies_;  // bind_ports(), from the schedule's snapshot edges
  std::int64_t tick_ = 0, end_tick_ = 0;
  double end_time_ = 0.0;
  double wall_seconds_ = 0.0;
  bool restarted_ = false;
};

// Validates a resolved pipeline (top-level schema, each component's schema, defaults filled in)
// without constructing anything. Throws ConfigError listing every error.
void validate_pipeline(ResolvedPipeline& pipeline);

}  // namespace vb
