#include "framework/scheduler/simulation.hpp"

#include <set>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <numeric>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "framework/config/schema_validation.hpp"
#include "framework/parallel/ranks.hpp"

namespace vb {
namespace {

// The component's own schema with the keys every component accepts added.
const nlohmann::json& component_schema(const ComponentInfo& info) {
  static std::map<std::string, nlohmann::json> cache;
  auto it = cache.find(info.type);
  if (it != cache.end()) return it->second;
  nlohmann::json s = load_schema(info.schema);
  s["properties"]["type"] = {{"type", "string"}, {"description", "component type"}};
  s["properties"]["lagged"] = {{"type", "array"}, {"items", {{"type", "string"}}},
                               {"description", "reads that see the previous step of their writer"}};
  if (!s.contains("type")) s["type"] = "object";
  return cache.emplace(info.type, std::move(s)).first->second;
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = long(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

// Input files named in a pipeline are relative to the file that names them. The resolved
// pipeline stored with the results must run from anywhere (--resume reads it from the results
// directory), so such keys, marked "x-vibrobed-path" in their schema, become absolute here.
void absolutize_paths(nlohmann::json& value, const nlohmann::json& schema, const std::string& path,
                      const SourceMap& marks) {
  if (!value.is_object() || !schema.is_object() || !schema.contains("properties")) return;
  for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
    if (!value.contains(it.key())) continue;
    auto& v = value[it.key()];
    const std::string child = SourceMap::join(path, it.key());
    if (it.value().value("x-vibrobed-path", false) && v.is_string()) {
      std::filesystem::path f = v.get<std::string>();
      if (f.is_relative()) {
        const std::string origin = marks.find(child).file;
        const bool from_file = !origin.empty() && origin.rfind("command line", 0) != 0;
        f = std::filesystem::absolute(from_file ? std::filesystem::path(origin).parent_path() / f : f).lexically_normal();
        v = f.string();
      }
    } else {
      absolutize_paths(v, it.value(), child, marks);
    }
  }
}

}  // namespace

void validate_pipeline(ResolvedPipeline& p) {
  Diagnostics diag;
  const nlohmann::json& top = load_schema("pipeline.json");
  validate_against_schema(p.value, top, "", p.marks, diag);
  if (p.value.is_object() && p.value.contains("components") && p.value["components"].is_object()) {
    const auto& registry = ComponentRegistry::instance();
    for (auto it = p.value["components"].begin(); it != p.value["components"].end(); ++it) {
      const std::string path = SourceMap::join("components", it.key());
      auto& spec = it.value();
      if (!spec.is_object() || !spec.contains("type") || !spec["type"].is_string()) continue;  // reported above
      const std::string type = spec["type"].get<std::string>();
      const ComponentInfo* info = registry.find(type);
      if (!info) {
        diag.error(p.marks, SourceMap::join(path, "type"),
                   "unknown component type '" + type + "'; " + did_you_mean(type, registry.types()));
        continue;
      }
      const auto& schema = component_schema(*info);
      validate_against_schema(spec, schema, path, p.marks, diag);
      apply_defaults(spec, schema);
      absolutize_paths(spec, schema, path, p.marks);
    }
  }
  diag.throw_if_any(p.main_file);
  apply_defaults(p.value, top);
}

Simulation::Simulation(ResolvedPipeline pipeline) : pipeline_(std::move(pipeline)) {
  validate_pipeline(pipeline_);
  Diagnostics diag;
  std::vector<ScheduleInput> inputs;
  const auto& comps = pipeline_.value["components"];
  for (auto it = comps.begin(); it != comps.end(); ++it) {
    const std::string path = SourceMap::join("components", it.key());
    ConfigView cfg(it.value(), path, pipeline_.marks);
    try {
      components_.push_back(ComponentRegistry::instance().create(cfg.string("type"), it.key(), cfg));
    } catch (const ConfigError& e) {
      diag.error_text(e.what());
      continue;
    }
    inputs.push_back({it.key(), components_.back().get(), path, cfg.strings("lagged")});
  }
  diag.throw_if_any(pipeline_.main_file);
  schedule_ = build_schedule(std::move(inputs), pipeline_.marks, diag);
  end_time_ = pipeline_.value["run"]["end_time"].get<double>();
  if (schedule_.base_dt > 0.0) {
    const double steps = end_time_ / schedule_.base_dt;
    char msg[256];
    if (!(steps < 9.0e15)) {
      std::snprintf(msg, sizeof msg, "end time %g s needs %g base steps of %g s; more than this build can count",
                    end_time_, steps, schedule_.base_dt);
      diag.error(pipeline_.marks, "run.end_time", msg);
    } else {
      end_tick_ = std::llround(steps);
      if (std::abs(double(end_tick_) * schedule_.base_dt - end_time_) > 1e-9 * end_time_) {
        std::snprintf(msg, sizeof msg, "end time %g s is not a whole number of base steps of %g s (%.6g steps)",
                      end_time_, schedule_.base_dt, steps);
        diag.error(pipeline_.marks, "run.end_time", msg);
      }
    }
  } else if (diag.empty()) {
    diag.error(pipeline_.marks, "components", "no component steps in time: add a solver or a probe");
  }
  diag.throw_if_any(pipeline_.main_file);
  timing_.assign(components_.size(), {});
  for (std::size_t i : schedule_.order) {
    const Role r = schedule_.components[i].component->role();
    if (r == Role::solver) solver_order_.push_back(i);
    if (r == Role::observer) observer_order_.push_back(i);
  }
}

Simulation::~Simulation() = default;

Component* Simulation::find(const std::string& name) const {
  for (const auto& c : components_)
    if (c->name() == name) return c.get();
  return nullptr;
}

// Each declared port points at its slot: outputs at the datum, inputs at the datum or, for a
// lagged read served from a copy, at the copy (schedule.hpp).
void Simulation::bind_ports() {
  for (std::size_t i = 0; i < schedule_.components.size(); ++i) {
    Component& c = *schedule_.components[i].component;
    for (const auto& p : c.ports()) {
      std::string slot = p->name;
      if (!p->output)
        for (const auto& e : schedule_.edges)
          if (e.reader == i && e.data == p->name && e.snapshot) slot = schedule_.snapshot_slot(e);
      p->bound = p->slot_of(data_, slot);
    }
  }
  // The copies lagged reads are served from, taken at the start of each of the reader's steps.
  snapshot_copies_.clear();
  for (const auto& e : schedule_.edges) {
    if (!e.snapshot) continue;
    for (const auto& p : schedule_.components[e.writer].component->ports())
      if (p->output && p->name == e.data)
        snapshot_copies_.push_back({schedule_.period_ticks[e.reader], e.data, schedule_.snapshot_slot(e), p->copy});
  }
}

void Simulation::take_snapshots(std::int64_t tick) {
  for (const auto& c : snapshot_copies_)
    if (tick % c.every_ticks == 0) c.copy(data_, c.from, c.to);
}

void Simulation::setup(OutputFiles* outputs) {
  bind_ports();
  SetupContext ctx;
  ctx.outputs = outputs;
  ctx.end_time = end_time_;
  ctx.restarting = restarted_;
  ctx.restart_time = time();
  ctx.read_interval_ticks = [this](const std::string& data) {
    std::int64_t g = 0;
    for (std::size_t i = 0; i < schedule_.components.size(); ++i) {
      const auto* c = schedule_.components[i].component;
      for (const auto& r : c->reads())
        if (r.name == data) g = std::gcd(g, schedule_.period_ticks[i] > 0 ? schedule_.period_ticks[i] : 1);
    }
    return g;
  };
  ctx.whole_read_interval_ticks = [this](const std::string& data) {
    std::int64_t g = 0;
    for (std::size_t i = 0; i < schedule_.components.size(); ++i) {
      const auto* c = schedule_.components[i].component;
      for (const auto& r : c->reads())
        if (r.name == data && !c->takes_rank_share(data))
          g = std::gcd(g, schedule_.period_ticks[i] > 0 ? schedule_.period_ticks[i] : 1);
    }
    return g;
  };
  ctx.every_reader_takes_rank_share = [this](const std::string& data) {
    for (const auto& sc : schedule_.components)
      for (const auto& r : sc.component->reads())
        if (r.name == data && !sc.component->takes_rank_share(data)) return false;
    return true;
  };
  Diagnostics diag;
  // A component whose set-up failed leaves its data empty; set up its readers anyway and they
  // would report that emptiness as errors of their own. Skip them: one mistake, one message.
  std::set<std::string> unset_data;
  for (std::size_t i : schedule_.setup_order) {
    Component* c = schedule_.components[i].component;
    const auto reads = c->reads();
    const bool input_failed = std::any_of(reads.begin(), reads.end(), [&](const DataPort& r) { return unset_data.count(r.name) > 0; });
    try {
      if (input_failed) throw ConfigError("");
      const auto t0 = std::chrono::steady_clock::now();
      c->setup(ctx);
      timing_[i].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (const ConfigError& e) {
      if (!input_failed) diag.error_text(e.what());
      for (const auto& w : c->writes()) unset_data.insert(w.name);
    }
  }
  diag.throw_if_any(pipeline_.main_file);
  if (!restarted_)
    for (std::size_t i : schedule_.setup_order) schedule_.components[i].component->start();
  take_snapshots(tick_);
}

void Simulation::advance_component(std::size_t i, std::int64_t tick_begin, std::int64_t tick_end) {
  const std::int64_t k = schedule_.period_ticks[i];
  StepInfo step;
  step.t_end = double(tick_end) * schedule_.base_dt;
  step.t_begin = double(tick_begin) * schedule_.base_dt;
  step.dt = double(k) * schedule_.base_dt;
  step.step = tick_end / k;
  step.tick = tick_end;
  step.tick_begin = tick_begin;
  const auto t0 = std::chrono::steady_clock::now();
  Component& c = *schedule_.components[i].component;
  try {
    c.advance(step);
  } catch (const RunError& e) {
    // What and where come from the component; which component and when are added here.
    std::ostringstream os;
    os.precision(10);
    os << "component '" << c.name() << "' (" << c.type() << ") failed in its step from t = " << step.t_begin
       << " s to t = " << step.t_end << " s: " << e.what();
    if (dynamic_cast<const RunErrorOnEveryRank*>(&e)) throw RunErrorOnEveryRank(os.str());  // keeps its kind
    throw RunError(os.str());
  }
  timing_[i].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++timing_[i].calls;
}

void Simulation::run(std::ostream* progress, const RunHooks& hooks) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const double interval = run_settings().value("progress_interval", 5.0);
  auto next_report = start + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(interval));
  const std::int64_t first_tick = tick_;

  if (tick_ == 0 && !restarted_) {
    // Observers record the initial state.
    for (std::size_t i : observer_order_) {
      const auto t0 = clock::now();
      schedule_.components[i].component->advance(StepInfo{0.0, 0.0, 0.0, 0});
      timing_[i].seconds += std::chrono::duration<double>(clock::now() - t0).count();
      ++timing_[i].calls;
    }
  }
  if (hooks.snapshot_ticks > 0 && hooks.snapshot) hooks.snapshot();
  auto report = [&](bool final_line) {
    const double wall = std::chrono::duration<double>(clock::now() - start).count();
    const double done = double(tick_ - first_tick);
    const double rate = wall > 0 ? done / wall : 0.0;
    const double left = double(end_tick_ - tick_);
    char line[256];
    std::snprintf(line, sizeof line, "%s t = %.6g s of %.6g s (%5.1f%%) | %.4g steps/s | elapsed %s | ETA %s",
                  final_line ? "[done]    " : "[progress]", time(), end_time_,
                  end_tick_ ? 100.0 * double(tick_) / double(end_tick_) : 100.0, rate, clock_text(wall).c_str(),
                  clock_text(rate > 0 ? left / rate : -1).c_str());
    *progress << line << std::endl;
  };

  while (tick_ < end_tick_) {
    const std::int64_t next = tick_ + 1;
    std::int64_t tb = 0, te = 0;
    for (std::size_t i : solver_order_)
      if (schedule_.runs_in_tick(i, next, tb, te)) advance_component(i, tb, te);
    tick_ = next;
    take_snapshots(tick_);
    for (std::size_t i : observer_order_)
      if (tick_ % schedule_.period_ticks[i] == 0) advance_component(i, tick_ - schedule_.period_ticks[i], tick_);
    if (hooks.checkpoint_ticks > 0 && tick_ % hooks.checkpoint_ticks == 0 && hooks.checkpoint) hooks.checkpoint();
    if (hooks.snapshot_ticks > 0 && tick_ % hooks.snapshot_ticks == 0 && hooks.snapshot) hooks.snapshot();
    // The stop flag is one atomic load, polled at every macro step's end: SIGTERM stops a large
    // scene (a pour of 533,336 particles takes seconds per tick, one tick per macro step) at once,
    // and a coupled one (20 DEM steps per gas step in the slice) within one gas step. The clock
    // for progress lines is read every 16 ticks.
    if (hooks.stop_requested && tick_ % schedule_.macro_ticks == 0 && hooks.stop_requested(tick_)) break;
    if (progress && ((tick_ & 15) == 0 || tick_ == end_tick_) && clock::now() >= next_report) {
      report(false);
      next_report = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(interval));
    }
  }
  wall_seconds_ += std::chrono::duration<double>(clock::now() - start).count();
  if (progress) report(true);
}

void Simulation::finish() {
  for (std::size_t i : schedule_.order) schedule_.components[i].component->finish();
}

std::map<std::string, StateArchive> Simulation::save_state() const {
  std::map<std::string, StateArchive> out;
  StateArchive clock;
  clock.put_int("tick", tick_);
  clock.put_real("base_dt", schedule_.base_dt);
  out["__scheduler__"] = std::move(clock);
  for (const auto& c : components_) c->save_state(out[c->name()]);
  return out;
}

std::int64_t Simulation::checkpoint_tick(const std::map<std::string, StateArchive>& state) {
  auto it = state.find("__scheduler__");
  if (it == state.end()) throw RunError("checkpoint has no scheduler clock");
  return it->second.integer("tick");
}

void Simulation::restart_at(std::int64_t tick) {
  tick_ = tick;
  restarted_ = true;
}

void Simulation::load_state(const std::map<std::string, StateArchive>& state) {
  auto it = state.find("__scheduler__");
  if (it == state.end()) throw RunError("checkpoint has no scheduler clock");
  if (it->second.real("base_dt") != schedule_.base_dt)
    throw RunError("checkpoint was written with base step " + std::to_string(it->second.real("base_dt")) +
                   " s, this pipeline has " + std::to_string(schedule_.base_dt) + " s");
  tick_ = it->second.integer("tick");
  if (tick_ > end_tick_)
    throw RunError("checkpoint is at t = " + std::to_string(time()) + " s, past run.end_time = " +
                   std::to_string(end_time_) + " s");
  for (const auto& c : components_) {
    auto cs = state.find(c->name());
    if (cs == state.end()) throw RunError("checkpoint has no state for component '" + c->name() + "'");
    c->load_state(cs->second);
  }
  restarted_ = true;
  take_snapshots(tick_);
}

std::string Simulation::timing_table() const {
  if (parallel::active()) return timing_table_over_ranks();
  std::ostringstream o;
  double total = 0.0;
  for (const auto& t : timing_) total += t.seconds;
  o << "Timing breakdown (wall time in each component, set-up included):\n";
  o << std::left << std::setw(22) << "component" << std::setw(22) << "type" << std::right << std::setw(12) << "calls"
    << std::setw(12) << "seconds" << std::setw(9) << "%" << std::setw(14) << "us/call" << "  note\n";
  for (std::size_t i : schedule_.order) {
    const auto& c = *schedule_.components[i].component;
    const auto& t = timing_[i];
    o << std::left << std::setw(22) << c.name() << std::setw(22) << c.type() << std::right << std::setw(12) << t.calls
      << std::setw(12) << std::fixed << std::setprecision(3) << t.seconds << std::setw(9) << std::setprecision(1)
      << (total > 0 ? 100.0 * t.seconds / total : 0.0) << std::setw(14) << std::setprecision(2)
      << (t.calls ? 1e6 * t.seconds / double(t.calls) : 0.0) << "  " << c.performance_note(t.seconds) << "\n";
    o.unsetf(std::ios::fixed);
  }
  o << "total in components " << std::fixed << std::setprecision(3) << total << " s; stepping loop " << wall_seconds_
    << " s\n";
  return o.str();
}

// As LAMMPS prints it over ranks: each row's seconds as min, mean and max over the ranks; % and
// us/call of the mean. Every rank calls this (a reduction); the root's text is the table.
std::string Simulation::timing_table_over_ranks() const {
  std::vector<double> seconds;
  for (std::size_t i : schedule_.order) seconds.push_back(timing_[i].seconds);
  double local_total = 0.0;
  for (const auto& t : timing_) local_total += t.seconds;
  seconds.push_back(local_total);
  seconds.push_back(wall_seconds_);
  const std::vector<parallel::Spread> s = parallel::spread_over_ranks(seconds);
  const double total = s[s.size() - 2].mean;
  std::ostringstream o;
  o << "Timing breakdown over " << parallel::size()
    << " ranks (wall time in each component, set-up included; min, mean and max over the ranks):\n";
  o << std::left << std::setw(22) << "component" << std::setw(22) << "type" << std::right << std::setw(12) << "calls"
    << std::setw(12) << "min s" << std::setw(12) << "mean s" << std::setw(12) << "max s" << std::setw(9) << "%"
    << std::setw(14) << "us/call" << "  note\n";
  for (std::size_t k = 0; k < schedule_.order.size(); ++k) {
    const std::size_t i = schedule_.order[k];
    const auto& c = *schedule_.components[i].component;
    const auto& t = timing_[i];
    o << std::left << std::setw(22) << c.name() << std::setw(22) << c.type() << std::right << std::setw(12) << t.calls
      << std::fixed << std::setprecision(3) << std::setw(12) << s[k].min << std::setw(12) << s[k].mean << std::setw(12)
      << s[k].max << std::setw(9) << std::setprecision(1) << (total > 0 ? 100.0 * s[k].mean / total : 0.0)
      << std::setw(14) << std::setprecision(2) << (t.calls ? 1e6 * s[k].mean / double(t.calls) : 0.0) << "  "
      << c.performance_note(s[k].mean) << "\n";
    o.unsetf(std::ios::fixed);
  }
  o << "total in components " << std::fixed << std::setprecision(3) << total << " s (mean over the ranks); stepping loop "
    << s.back().max << " s (the slowest rank)\n";
  return o.str();
}

}  // namespace vb
