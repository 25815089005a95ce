#pragma once
// The coupling graph and the multi-rate execution plan built from the components' declared
// reads and writes.
//
// Timing model (README "Scheduler"). Every period is an integer number k of ticks of the smallest
// period (the base step dt). A solver's steps cover [m k dt, (m + 1) k dt]. Tick n covers
// [(n - 1) dt, n dt]; in it run, in one fixed order:
//   - trailing solvers whose step ends at n (k divides n): the usual case;
//   - leading solvers whose step begins at n - 1 (k divides n - 1): a solver whose output a
//     faster solver reads in the same step (the explicit coupling's force, held over the DEM
//     sub-steps of its interval), or that reads a faster writer lagged;
//   - then observers whose interval divides n.
// The meaning of a read (framework/core/ports.hpp) fixes the phases and the order; where neither
// can give a lagged read its value, a copy of the writer's value is kept from the reader's t_b.
// build_schedule simulates the plan over a few of the longest periods and refuses one that would
// show any reader a value of another time than its read promises, so names and declaration order
// can never change what a component sees: ties in the order are broken by name and only decide
// between components that share no data.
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
  bool snapshot = false;  // lagged, served from a copy taken at the start of the reader's step
};

enum class Phase { trailing, leading };

struct Schedule {
  std::vector<ScheduleInput> components;  // declaration order
  std::vector<std::size_t> order;         // execution order within a tick: sources, solvers, observers
  std::vector<std::size_t> setup_order;   // Component::setup order: lagged writers before their readers
  std::vector<std::int64_t> period_ticks; // per component; 0 for sources
  std::vector<Phase> phase;               // per component (solvers; trailing for the rest)
  std::vector<CouplingEdge> edges;
  double base_dt = 0.0;
  std::int64_t macro_ticks = 1;  // ticks of the longest solver period

  double period_of(std::size_t i) const { return double(period_ticks[i]) * base_dt; }
  // The hidden slot that holds the copy a snapshot edge reads.
  std::string snapshot_slot(const CouplingEdge& e) const { return e.data + "@start_of_step_of:" + components[e.reader].name; }
  // Does component i run in tick n, and over which interval?
  bool runs_in_tick(std::size_t i, std::int64_t n, std::int64_t& tick_begin, std::int64_t& tick_end) const;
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
