#include "framework/scheduler/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <queue>
#include <set>
#include <sstream>

namespace vb {
namespace {

std::string seconds(double s) {
  std::ostringstream o;
  o << s << " s";
  return o.str();
}

std::string role_name(Role r) {
  switch (r) {
    case Role::solver: return "solver";
    case Role::observer: return "observer";
    case Role::source: return "source";
  }
  return "";
}

// Tarjan's strongly connected components over same-step edges; deterministic because nodes
// and adjacency are visited in index order.
std::vector<std::vector<std::size_t>> strongly_connected(std::size_t n, const std::vector<std::vector<std::size_t>>& adj) {
  std::vector<int> index(n, -1), low(n, 0);
  std::vector<bool> on_stack(n, false);
  std::vector<std::size_t> stack;
  std::vector<std::vector<std::size_t>> out;
  int counter = 0;
  std::function<void(std::size_t)> visit = [&](std::size_t v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = true;
    for (std::size_t w : adj[v]) {
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      std::vector<std::size_t> scc;
      std::size_t w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        scc.push_back(w);
      } while (w != v);
      std::sort(scc.begin(), scc.end());
      out.push_back(scc);
    }
  };
  for (std::size_t v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);
  return out;
}

// Runs the plan symbolically: every datum carries the time of the writer's step that made it,
// and every solver-to-solver read is compared with what its kind of read promises (ports.hpp).
// A mismatch is a flaw of the planner, reported rather than run.
void check_plan(const Schedule& s, const SourceMap& marks, Diagnostics& diag) {
  const std::size_t n = s.components.size();
  std::int64_t longest = 1;
  for (std::size_t i = 0; i < n; ++i)
    if (s.components[i].component->role() == Role::solver) longest = std::max(longest, s.period_ticks[i]);
  const std::int64_t ticks = std::min<std::int64_t>(3 * longest + 1, 3000000);
  std::vector<std::int64_t> made(n, 0);  // tick at which the current value of each writer holds
  std::vector<std::int64_t> copied(s.edges.size(), 0);
  auto floor_to = [](std::int64_t t, std::int64_t k) { return t / k * k; };
  auto ceil_to = [](std::int64_t t, std::int64_t k) { return (t + k - 1) / k * k; };
  for (std::int64_t tick = 1; tick <= ticks; ++tick) {
    for (std::size_t i : s.order) {
      std::int64_t tb = 0, te = 0;
      if (s.components[i].component->role() != Role::solver || !s.runs_in_tick(i, tick, tb, te)) continue;
      for (std::size_t k = 0; k < s.edges.size(); ++k) {
        const CouplingEdge& e = s.edges[k];
        if (e.reader != i || s.components[e.writer].component->role() != Role::solver) continue;
        const std::int64_t kw = s.period_ticks[e.writer], kr = s.period_ticks[i];
        const std::int64_t seen = e.snapshot ? copied[k] : made[e.writer];
        const std::int64_t promised = e.lagged ? floor_to(tb, kw) : kw <= kr ? te : ceil_to(te, kw);
        if (seen != promised) {
          std::ostringstream o;
          o << "internal: the plan would show " << s.components[i].name << "'s step [" << tb * s.base_dt << ", "
            << te * s.base_dt << "] s the value of '" << e.data << "' from t = " << seen * s.base_dt << " s, not t = "
            << promised * s.base_dt << " s as its " << (e.lagged ? "lagged" : "same-step") << " read promises";
          diag.error(marks, s.components[i].config_path, o.str());
          return;
        }
      }
      made[i] = te;
    }
    for (std::size_t k = 0; k < s.edges.size(); ++k)
      if (s.edges[k].snapshot && tick % s.period_ticks[s.edges[k].reader] == 0) copied[k] = made[s.edges[k].writer];
  }
}

}  // namespace

std::int64_t ticks_of(double period, double dt_base) {
  const double r = period / dt_base;
  const double k = std::round(r);
  if (k < 1 || std::abs(r - k) > 1e-9 * k) return -1;
  return std::int64_t(k);
}

Schedule build_schedule(std::vector<ScheduleInput> inputs, const SourceMap& marks, Diagnostics& diag) {
  Schedule s;
  s.components = std::move(inputs);
  const std::size_t n = s.components.size();
  auto cpath = [&](std::size_t i) { return s.components[i].config_path; };
  auto cname = [&](std::size_t i) { return "'" + s.components[i].name + "'"; };

  // --- data wiring ---
  struct Writer { std::size_t who; std::string type; };
  std::map<std::string, Writer> writer_of;
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& w : s.components[i].component->writes()) {
      auto [it, fresh] = writer_of.emplace(w.name, Writer{i, w.type});
      if (!fresh && it->second.who != i)
        diag.error(marks, cpath(i), "writes '" + w.name + "', which component " + cname(it->second.who) +
                                        " also writes; each datum has exactly one writer");
    }
  }
  std::vector<std::string> written;
  for (const auto& [k, v] : writer_of) written.push_back(k);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& in = s.components[i];
    std::set<std::string> read_names;
    for (const auto& r : in.component->reads()) read_names.insert(r.name);
    for (const auto& l : in.extra_lagged)
      if (PortRecord* p = in.component->find_input(l)) p->read = Read::lagged;
    for (const auto& l : in.extra_lagged)
      if (!read_names.count(l))
        diag.error(marks, SourceMap::join(cpath(i), "lagged"),
                   "declares '" + l + "' lagged, but the component does not read it; it reads: " +
                       [&] { std::string t; for (auto& r : read_names) t += (t.empty() ? "" : ", ") + r; return t.empty() ? std::string("nothing") : t; }());
    for (const auto& r : in.component->reads()) {
      auto it = writer_of.find(r.name);
      if (it == writer_of.end()) {
        std::string msg = "reads '" + r.name + "' (" + r.type + "), which no component writes";
        if (!written.empty()) msg += "; " + did_you_mean(r.name, written);
        diag.error(marks, cpath(i), msg);
        continue;
      }
      if (it->second.type != r.type) {
        diag.error(marks, cpath(i), "reads '" + r.name + "' as " + r.type + ", but " + cname(it->second.who) +
                                        " writes it as " + it->second.type);
        continue;
      }
      if (it->second.who == i) continue;  // a component updating its own state
      s.edges.push_back({it->second.who, i, r.name, r.lagged || std::count(in.extra_lagged.begin(), in.extra_lagged.end(), r.name) > 0});
    }
  }

  // --- rates ---
  s.period_ticks.assign(n, 0);
  std::vector<std::pair<double, std::size_t>> periods;
  for (std::size_t i = 0; i < n; ++i) {
    const Role role = s.components[i].component->role();
    if (role == Role::source) continue;
    const double p = s.components[i].component->period();
    if (!(p > 0.0) || !std::isfinite(p)) {
      diag.error(marks, cpath(i), "a " + role_name(role) + " needs a positive time step or interval, found " + seconds(p));
      continue;
    }
    periods.emplace_back(p, i);
  }
  std::sort(periods.begin(), periods.end());
  if (!periods.empty()) {
    s.base_dt = periods.front().first;
    for (std::size_t a = 1; a < periods.size(); ++a) {
      // Nested sub-cycling needs every period to be a whole multiple of every shorter one.
      const auto [p, i] = periods[a];
      for (std::size_t b = 0; b < a; ++b) {
        const auto [q, j] = periods[b];
        if (ticks_of(p, q) < 0) {
          diag.error(marks, cpath(i), "period " + seconds(p) + " is not an integer multiple of the period " +
                                          seconds(q) + " of " + cname(j) + " (ratio " + std::to_string(p / q) + ")");
          break;
        }
      }
    }
    for (const auto& [p, i] : periods) {
      const std::int64_t k = ticks_of(p, s.base_dt);
      s.period_ticks[i] = std::max<std::int64_t>(k, 1);
      if (s.components[i].component->role() == Role::solver) s.macro_ticks = std::max(s.macro_ticks, s.period_ticks[i]);
    }
  }

  // --- phases: which solvers run at the start of their interval (schedule.hpp) ---
  auto role_of = [&](std::size_t i) { return s.components[i].component->role(); };
  auto solver_edge = [&](const CouplingEdge& e) {
    return role_of(e.writer) == Role::solver && role_of(e.reader) == Role::solver;
  };
  s.phase.assign(n, Phase::trailing);
  std::vector<std::string> must_lead(n), must_trail(n);  // the reason, for messages
  for (const auto& e : s.edges) {
    if (!solver_edge(e)) continue;
    const std::int64_t kw = s.period_ticks[e.writer], kr = s.period_ticks[e.reader];
    const std::string why = "'" + e.data + "' " + s.components[e.writer].name + " -> " + s.components[e.reader].name;
    if (!e.lagged && kw > kr) must_lead[e.writer] = why + " (a faster reader needs this interval's value during it)";
    if (!e.lagged && kw < kr) must_trail[e.reader] = why + " (needs the faster writer's value at the end of its step)";
    if (e.lagged && kw > kr) must_trail[e.writer] = why + " (a faster lagged reader must not see the next interval)";
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!must_lead[i].empty() && !must_trail[i].empty())
      diag.error(marks, cpath(i), "cannot honour the timing of its data: it must run at the start of its step for " +
                                      must_lead[i] + " and at the end for " + must_trail[i]);
    if (!must_lead[i].empty()) s.phase[i] = Phase::leading;
  }
  // A slow reader lagging a fast writer sees the writer at its t_b by running at the start of
  // its step, or, where it must run at the end, from a copy taken at t_b.
  for (auto& e : s.edges) {
    if (!solver_edge(e) || !e.lagged || s.period_ticks[e.writer] >= s.period_ticks[e.reader]) continue;
    if (must_trail[e.reader].empty()) s.phase[e.reader] = Phase::leading;
    else e.snapshot = true;
  }

  // --- order within a tick: a same-step writer before its reader, a lagged reader before its
  // writer (so it does not see this tick's update); cycles of lagged reads are served from copies ---
  auto group = [&](std::size_t i) {
    const Role r = role_of(i);
    return r == Role::source ? 0 : r == Role::solver ? 1 : 2;
  };
  std::vector<std::vector<std::size_t>> adj;
  std::vector<int> indegree;
  auto build_order_graph = [&] {
    adj.assign(n, {});
    indegree.assign(n, 0);
    for (const auto& e : s.edges) {
      if (e.snapshot || group(e.writer) != group(e.reader)) continue;
      if (!e.lagged) adj[e.writer].push_back(e.reader);
      else if (solver_edge(e)) adj[e.reader].push_back(e.writer);
    }
    for (auto& a : adj) {
      std::sort(a.begin(), a.end());
      a.erase(std::unique(a.begin(), a.end()), a.end());
      for (std::size_t r : a) ++indegree[r];
    }
  };
  auto in_scc = [](const std::vector<std::size_t>& scc, std::size_t i) { return std::count(scc.begin(), scc.end(), i) > 0; };
  build_order_graph();
  bool cyclic = false;
  bool changed = false;
  for (const auto& scc : strongly_connected(n, adj)) {
    if (scc.size() < 2) continue;
    for (auto& e : s.edges)
      if (e.lagged && !e.snapshot && solver_edge(e) && in_scc(scc, e.writer) && in_scc(scc, e.reader)) e.snapshot = changed = true;
  }
  if (changed) build_order_graph();
  for (const auto& scc : strongly_connected(n, adj)) {
    if (scc.size() < 2) continue;
    cyclic = true;
    std::string members, via, suggestion;
    for (std::size_t i : scc) members += (members.empty() ? "" : ", ") + s.components[i].name;
    for (const auto& e : s.edges)
      if (!e.lagged && in_scc(scc, e.writer) && in_scc(scc, e.reader)) {
        via += (via.empty() ? "" : "; ") + s.components[e.writer].name + " -> " + s.components[e.reader].name +
               " via '" + e.data + "'";
        if (suggestion.empty()) suggestion = e.data;
      }
    diag.error(marks, "components",
               "same-step cycle of " + std::to_string(scc.size()) + " components: " + members + " (" + via +
                   "); declare one of these reads lagged, e.g. `lagged: [" + suggestion + "]` in the reading component");
  }
  if (cyclic) return s;

  // Kahn's algorithm: sources, then solvers, then observers; ties broken by component name (the
  // components arrive sorted by name), which the plan check below shows cannot change a value.
  using Key = std::pair<int, std::size_t>;
  std::priority_queue<Key, std::vector<Key>, std::greater<Key>> ready;
  for (std::size_t i = 0; i < n; ++i)
    if (indegree[i] == 0) ready.push({group(i), i});
  while (!ready.empty()) {
    const std::size_t v = ready.top().second;
    ready.pop();
    s.order.push_back(v);
    for (std::size_t w : adj[v])
      if (--indegree[w] == 0) ready.push({group(w), w});
  }
  // An observer feeding a solver within the same tick would make the groups inconsistent.
  for (const auto& e : s.edges)
    if (!e.lagged && group(e.writer) > group(e.reader))
      diag.error(marks, cpath(e.reader),
                 "reads '" + e.data + "' from " + role_name(role_of(e.writer)) + " " + cname(e.writer) +
                     " in the same step; declare it lagged");
  for (const auto& e : s.edges)
    if (e.snapshot) {
      const PortRecord* rec = nullptr;
      for (const auto& p : s.components[e.writer].component->ports())
        if (p->output && p->name == e.data) rec = p.get();
      if (rec && !rec->copy)
        diag.error(marks, cpath(e.reader),
                   "reads '" + e.data + "' lagged from " + cname(e.writer) + ", which needs a copy of its value from the start of " +
                       cname(e.reader) + "'s step, and a '" + rec->type_name + "' is a view that cannot be copied; give " +
                       cname(e.reader) + " a step no longer than " + cname(e.writer) + "'s");
    }
  if (!diag.empty()) return s;
  check_plan(s, marks, diag);

  // Set-up order: every writer before its readers, lagged reads first (a lagged reader wants its
  // writer's initial state), dropping any edge that would close a cycle with those already kept.
  std::vector<std::vector<std::size_t>> setup_adj(n);
  auto reaches = [&](std::size_t from, std::size_t to) {
    std::vector<bool> seen(n, false);
    std::vector<std::size_t> stack{from};
    while (!stack.empty()) {
      const std::size_t v = stack.back();
      stack.pop_back();
      if (v == to) return true;
      if (seen[v]) continue;
      seen[v] = true;
      for (std::size_t w : setup_adj[v]) stack.push_back(w);
    }
    return false;
  };
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& e : s.edges)
      if (e.lagged == (pass == 0) && group(e.writer) <= group(e.reader) && !reaches(e.reader, e.writer))
        setup_adj[e.writer].push_back(e.reader);
  std::vector<int> setup_in(n, 0);
  for (auto& a : setup_adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    for (std::size_t r : a) ++setup_in[r];
  }
  for (std::size_t i = 0; i < n; ++i)
    if (setup_in[i] == 0) ready.push({group(i), i});
  while (!ready.empty()) {
    const std::size_t v = ready.top().second;
    ready.pop();
    s.setup_order.push_back(v);
    for (std::size_t w : setup_adj[v])
      if (--setup_in[w] == 0) ready.push({group(w), w});
  }
  return s;
}

bool Schedule::runs_in_tick(std::size_t i, std::int64_t tick, std::int64_t& tick_begin, std::int64_t& tick_end) const {
  const std::int64_t k = period_ticks[i];
  if (k <= 0) return false;
  if (phase[i] == Phase::leading) {
    if ((tick - 1) % k != 0) return false;
    tick_begin = tick - 1;
    tick_end = tick - 1 + k;
  } else {
    if (tick % k != 0) return false;
    tick_begin = tick - k;
    tick_end = tick;
  }
  return true;
}

std::string Schedule::describe() const {
  std::ostringstream o;
  o << "base step " << base_dt << " s; one macro step = " << macro_ticks << " base steps = " << macro_ticks * base_dt
    << " s\n";
  o << "order of execution (within each tick, the components due in it run in this order):\n";
  int rank = 1;
  for (std::size_t i : order) {
    const auto& c = components[i];
    o << "  " << rank++ << ". " << c.name << " [" << c.component->type() << "] ";
    const Role r = c.component->role();
    if (r == Role::source) {
      o << "set-up only";
    } else {
      const double p = period_of(i);
      o << (r == Role::observer ? "every " : "dt = ") << p << " s";
      if (r == Role::solver && phase[i] == Phase::leading) o << " (runs at the start of its step)";
      if (period_ticks[i] <= macro_ticks) o << ", " << macro_ticks / period_ticks[i] << "x per macro step";
      else o << ", every " << period_ticks[i] / macro_ticks << " macro steps";
    }
    std::string rd, wr;
    for (const auto& e : edges)
      if (e.reader == i)
        rd += (rd.empty() ? "" : ", ") + e.data + (e.snapshot ? " (lagged, from a copy at the step's start)" : e.lagged ? " (lagged)" : "") +
              " <- " + components[e.writer].name;
    for (const auto& p : c.component->writes()) wr += (wr.empty() ? "" : ", ") + p.name;
    if (!rd.empty()) o << "; reads " << rd;
    if (!wr.empty()) o << "; writes " << wr;
    o << "\n";
  }
  return o.str();
}

std::string Schedule::dot() const {
  std::ostringstream o;
  o << "digraph coupling {\n  rankdir=LR;\n";
  for (std::size_t i : order) {
    const auto& c = components[i];
    const Role r = c.component->role();
    o << "  \"" << c.name << "\" [label=\"" << c.name << "\\n" << c.component->type();
    if (r != Role::source) o << "\\n" << (r == Role::observer ? "every " : "dt ") << period_of(i) << " s";
    o << "\", shape=" << (r == Role::observer ? "note" : r == Role::source ? "ellipse" : "box") << "];\n";
  }
  for (const auto& e : edges)
    o << "  \"" << components[e.writer].name << "\" -> \"" << components[e.reader].name << "\" [label=\"" << e.data
      << "\"" << (e.lagged ? ", style=dashed" : "") << "];\n";
  o << "}\n";
  return o.str();
}

}  // namespace vb
