#pragma once
// The unit of physics in vibrobed. A component is registered under a type name
// ("particles/dem", "probe/point_monitor"), declares the named data it reads and writes and its
// time step, and never calls another component: the scheduler wires it through the DataStore.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/config/config_view.hpp"
#include "framework/core/data_store.hpp"
#include "framework/core/ports.hpp"
#include "framework/core/state_archive.hpp"

namespace vb {

class OutputFiles;

// One named datum a component reads or writes, as the scheduler sees it.
struct DataPort {
  std::string name;
  std::string type;     // DataTypeName<T>::value
  bool lagged = false;  // sees the writer's value from before the reader's step began (ports.hpp)
};

// The exact interval a component advances over. Times are computed from integer tick counts
// (t = ticks * base step), so they never accumulate round-off over a long run.
struct StepInfo {
  double t_begin = 0.0;
  double t_end = 0.0;
  double dt = 0.0;
  std::int64_t step = 0;  // this component's own step counter, 1 for its first step
  std::int64_t tick = 0;  // scheduler tick at t_end (t_end = tick * base step)
  std::int64_t tick_begin = 0;  // scheduler tick at t_begin
};

// True while `vibrobed check`, `vibrobed graph` (or `sweep --check`) builds a pipeline: inputs
// that another pipeline produces (a poured packing) may then be replaced by their declared
// stand-ins.
bool check_mode();
void set_check_mode(bool on);

struct SetupContext {
  OutputFiles* outputs = nullptr;  // null in `vibrobed check`: build everything, write nothing
  double end_time = 0.0;
  bool restarting = false;    // continuing from a checkpoint: append to existing outputs
  double restart_time = 0.0;  // time of that checkpoint; outputs after it are discarded
  // Ticks between the moments some reader needs `data` (gcd of its readers' periods; 0 if
  // nothing reads it), so a writer publishes only when it will be read.
  std::function<std::int64_t(const std::string& data)> read_interval_ticks;
  template <class T> std::int64_t read_interval(const Output<T>& out) const { return read_interval_ticks(out.name()); }
  // Over MPI ranks: whether every reader of `data` reads only its own rank's share of it
  // (Component::takes_rank_share), so that the writer need not send every rank the whole of it.
  // True when nothing reads it.
  std::function<bool(const std::string& data)> every_reader_takes_rank_share;
  template <class T> bool only_rank_shares_read(const Output<T>& out) const {
    return every_reader_takes_rank_share && every_reader_takes_rank_share(out.name());
  }
  // As read_interval, over the readers that read the whole of `data` (those whose
  // takes_rank_share(data) is false) only: the ticks at which it must be whole on every rank.
  std::function<std::int64_t(const std::string& data)> whole_read_interval_ticks;
  template <class T> std::int64_t whole_read_interval(const Output<T>& out) const {
    return whole_read_interval_ticks ? whole_read_interval_ticks(out.name()) : read_interval(out);
  }
};

enum class Role {
  solver,    // advances physics state
  observer,  // probes and analysis: sample state at t = 0 and at the end of every interval,
             // after every solver of that tick
  source,    // writes its data once at set-up (laws of motion, constants) and never steps
};

class Component {
 public:
  virtual ~Component() = default;

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }

  virtual Role role() const { return Role::solver; }
  // Time step (solver) or sampling interval (observer), in seconds. Ignored for sources.
  virtual double period() const { return 0.0; }
  // The declared ports (Input/Output handles made by input() and output()).
  std::vector<DataPort> reads() const;
  std::vector<DataPort> writes() const;
  const std::vector<std::unique_ptr<PortRecord>>& ports() const { return ports_; }
  // The framework's side of the handles: `lagged:` in the pipeline, then binding before setup.
  PortRecord* find_input(const std::string& name) const;

  // Allocates and reads input files. Called once per component, in set-up order: the writers of
  // what a component reads lagged come first where the graph allows (so a coupling can deposit
  // the initial particles on the gas's grid), then same-step writers before their readers.
  virtual void setup(SetupContext& ctx) = 0;
  // Called once after every component's set-up, in set-up order, before the first step of a run
  // that starts at t = 0 (not on a restart, whose state comes from the checkpoint): the place to
  // build an initial state from inputs that were set up after this component (the gas starting
  // from the void fraction of the initial packing).
  virtual void start() {}
  // Advances from step.t_begin to step.t_end (solvers) or samples at step.t_end (observers).
  virtual void advance(const StepInfo& step) {}
  virtual void finish() {}
  // Complete state for an exact restart.
  virtual void save_state(StateArchive& out) const {}
  virtual void load_state(const StateArchive& in) {}

  // Over MPI ranks: true if this component reads only its rank's share of `data` (a ParticleSet's
  // `share`, the forces on the particles of it), so its writer may leave the rest of it stale.
  virtual bool takes_rank_share(const std::string& data) const { return false; }

  // A line for the timing table, beyond wall time (e.g. "particle-steps/s 1.2e7").
  virtual std::string performance_note(double seconds) const { return {}; }

 protected:
  // Declares a datum this component reads (in its constructor) and returns the handle that
  // reads it. Declaring one output twice, or one input with two types, is a programming error.
  template <class T> Input<T> input(std::string name, Read read = Read::same_step) {
    return Input<T>(declare<T>(std::move(name), false, read));
  }
  // The input named by configuration key `key`, or an undeclared handle if the key is absent.
  template <class T> Input<T> input_named_by(const ConfigView& cfg, const std::string& key, Read read = Read::same_step) {
    return cfg.has(key) ? input<T>(cfg.string(key), read) : Input<T>();
  }
  // Declares a datum this component writes.
  template <class T> Output<T> output(std::string name) { return Output<T>(declare<T>(std::move(name), true, Read::same_step)); }

 private:
  template <class T> PortRecord* declare(std::string name, bool is_output, Read read) {
    // Two reads of one datum (a wall set whose sides and floor follow the same law) share a port.
    for (const auto& p : ports_)
      if (!is_output && !p->output && p->name == name && p->type == std::type_index(typeid(T)) && p->read == read)
        return p.get();
    auto rec = std::make_unique<PortRecord>();
    rec->name = std::move(name);
    rec->type_name = DataTypeName<T>::value;
    rec->type = std::type_index(typeid(T));
    rec->output = is_output;
    rec->read = read;
    rec->slot_of = [](DataStore& d, const std::string& slot) -> void* { return &d.get<T>(slot); };
    if constexpr (CopyIsSnapshot<T>::value)
      rec->copy = [](DataStore& d, const std::string& from, const std::string& to) { d.get<T>(to) = d.get<T>(from); };
    check_declaration(*rec);
    ports_.push_back(std::move(rec));
    return ports_.back().get();
  }
  void check_declaration(const PortRecord& rec) const;

  friend class ComponentRegistry;
  std::string name_, type_;
  std::vector<std::unique_ptr<PortRecord>> ports_;
};

using ComponentFactory = std::function<std::unique_ptr<Component>(const std::string& name, const ConfigView&)>;

struct ComponentInfo {
  std::string type;         // "probe/point_monitor"
  std::string schema;       // file in schemas/, e.g. "components/probe.point_monitor.json"
  std::string summary;      // one line for `vibrobed components`
  ComponentFactory factory;
};

class ComponentRegistry {
 public:
  static ComponentRegistry& instance();
  void add(ComponentInfo info);
  const ComponentInfo* find(const std::string& type) const;
  std::vector<std::string> types() const;
  std::unique_ptr<Component> create(const std::string& type, const std::string& name, const ConfigView& cfg) const;

 private:
  std::vector<ComponentInfo> infos_;
};

struct ComponentRegistrar {
  ComponentRegistrar(ComponentInfo info) { ComponentRegistry::instance().add(std::move(info)); }
};

// In one .cpp per component:  VIBROBED_REGISTER_COMPONENT(MyClass, "gas/vans", "one line");
// MyClass has a constructor MyClass(const std::string& name, const ConfigView& cfg).
// The schema file is schemas/components/<type with '/' as '.'>.json.
#define VIBROBED_REGISTER_COMPONENT(Class, type_name, summary_text)                             \
  static const ::vb::ComponentRegistrar vibrobed_registrar_##Class{::vb::ComponentInfo{         \
      type_name, ::vb::schema_file_for(type_name), summary_text,                                  \
      [](const std::string& name, const ::vb::ConfigView& cfg) -> std::unique_ptr<::vb::Component> { \
        return std::make_unique<Class>(name, cfg);                                                \
      }}}

std::string schema_file_for(const std::string& type);

}  // namespace vb
