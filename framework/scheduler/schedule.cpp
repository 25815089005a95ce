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
    std::set<std::string> lag(in.extra_lagged.begin(), in.extra_lagged.end());
    std::set<std::string> read_names;
    for (const auto& r : in.component->reads()) read_names.insert(r.name);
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
      s.edges.push_back({it->second.who, i, r.name, r.lagged || lag.count(r.name) > 0});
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

  // --- ordering: cycles among same-step edges, then a deterministic topological sort ---
  std::vector<std::vector<std::size_t>> adj(n);
  std::vector<int> indegree(n, 0);
  for (const auto& e : s.edges) {
    if (e.lagged) continue;
    adj[e.writer].push_back(e.reader);
  }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    for (std::size_t r : a) ++indegree[r];
  }
  bool cyclic = false;
  for (const auto& scc : strongly_connected(n, adj)) {
    if (scc.size() < 2) continue;
    cyclic = true;
    std::string members, via;
    for (std::size_t i : scc) members += (members.empty() ? "" : ", ") + s.components[i].name;
    for (const auto& e : s.edges)
      if (!e.lagged && std::count(scc.begin(), scc.end(), e.writer) && std::count(scc.begin(), scc.end(), e.reader))
        via += (via.empty() ? "" : "; ") + s.components[e.writer].name + " -> " + s.components[e.reader].name +
               " via '" + e.data + "'";
    diag.error(marks, "components",
               "same-step cycle of " + std::to_string(scc.size()) + " components: " + members + " (" + via +
                   "); declare one of these reads lagged, e.g. `lagged: [" +
                   [&] { for (const auto& e : s.edges) if (!e.lagged && std::count(scc.begin(), scc.end(), e.reader) && std::count(scc.begin(), scc.end(), e.writer)) return e.data; return std::string(); }() +
                   "]` in the reading component");
  }
  if (cyclic) return s;

  // Sources first, then solvers, then observers; within a group Kahn's algorithm with ties
  // broken by declaration order.
  auto group = [&](std::size_t i) {
    const Role r = s.components[i].component->role();
    return r == Role::source ? 0 : r == Role::solver ? 1 : 2;
  };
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
                 "reads '" + e.data + "' from " + role_name(s.components[e.writer].component->role()) + " " +
                     cname(e.writer) + " in the same step; declare it lagged");
  return s;
}

std::string Schedule::describe() const {
  std::ostringstream o;
  o << "base step " << base_dt << " s; one macro step = " << macro_ticks << " base steps = " << macro_ticks * base_dt
    << " s\n";
  o << "order of execution (within each tick, components whose period divides the tick run in this order):\n";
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
      if (period_ticks[i] <= macro_ticks) o << ", " << macro_ticks / period_ticks[i] << "x per macro step";
      else o << ", every " << period_ticks[i] / macro_ticks << " macro steps";
    }
    std::string rd, wr;
    for (const auto& e : edges)
      if (e.reader == i) rd += (rd.empty() ? "" : ", ") + e.data + (e.lagged ? " (lagged)" : "") + " <- " + components[e.writer].name;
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
