#pragma once
// The coupling graph and the multi-rate execution plan built from the components' declared
// reads and writes.
//
// Timing model. Every period is an integer number of ticks of the smallest period (the base
// step). At tick n (n = 1, 2, ...) each solver whose period k divides n advances over
// [(n-k) dt_base, n dt_base]; solvers run in coupling-graph order, observers after all
// solvers. A same-step read sees the writer's value at the end of this tick; a lagged read sees
// the value before the writer's step of this tick (for a DEM that reads the gas lagged, every
// DEM sub-step of a gas step uses the gas field of the previous gas step).
#include <cstdint>
#include <string>
#include <vector>

#include "framework/config/diagnostics.hpp"
#include "framework/config/source_map.hpp"
#include "framework/core/component.hpp"

namespace vb {

struct ScheduleInput {
  std::string name;
  Component* component = nullptr;
  std::string config_path;  // "components.<name>", for messages
  std::vector<std::string> extra_lagged;  // reads the pipeline declares lagged
};

struct CouplingEdge {
  std::size_t writer = 0, reader = 0;  // indices into Schedule::components
  std::string data;
  bool lagged = false;
};

struct Schedule {
  std::vector<ScheduleInput> components;  // declaration order
  std::vector<std::size_t> order;         // execution order within a tick: sources, solvers, observers
  std::vector<std::int64_t> period_ticks; // per component; 0 for sources
  std::vector<CouplingEdge> edges;
  double base_dt = 0.0;
  std::int64_t macro_ticks = 1;  // ticks of the longest solver period

  double period_of(std::size_t i) const { return double(period_ticks[i]) * base_dt; }
  // Text for `vibrobed graph`: the order of execution within one macro step.
  std::string describe() const;
  // Graphviz DOT of the coupling graph; lagged edges dashed.
  std::string dot() const;
};

// Builds the plan, appending every problem found (unwired input, two writers, type mismatch,
// rates that are not integer multiples, same-step cycles) to `diag`.
Schedule build_schedule(std::vector<ScheduleInput> components, const SourceMap& marks, Diagnostics& diag);

// Ticks of `dt_base` that make up `period`, or -1 if it is not an integer multiple.
std::int64_t ticks_of(double period, double dt_base);

}  // namespace vb
