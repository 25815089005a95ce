#include "framework/sweep/sweep_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "framework/analysis/analysis_provider.hpp"
#include "framework/core/format.hpp"
#include "framework/io/h5.hpp"

namespace vb::sweep {
namespace fs = std::filesystem;

double SweepRow::value(const std::string& key) const {
  const auto it = values.find(key);
  return it == values.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

double blank_value(const SweepColumn& c) { return c.count ? 0.0 : std::numeric_limits<double>::quiet_NaN(); }

void blank_values(SweepRow& row, const TableLayout& layout) {
  for (const auto& c : layout.columns) row.values[c.key] = blank_value(c);
}

SweepRow read_row(const SweepRun& run, const AnalysisProvider& analysis) {
  SweepRow r;
  r.name = run.name;
  r.method = run.method;
  r.amplitude = run.amplitude;
  r.results_dir = run.results_dir;
  blank_values(r, analysis.table_layout());
  if (!fs::exists(run.results_dir)) return r;
  const auto values = analysis.read_results(run.results_dir);
  if (!values) {
    r.status = "no analysis";
    return r;
  }
  for (const auto& [key, v] : *values) r.values[key] = v;
  r.status = "ok";
  return r;
}

std::vector<SweepRow> gather_rows(const std::vector<SweepRun>& runs, const AnalysisProvider& analysis) {
  std::vector<SweepRow> rows;
  for (const auto& run : runs) rows.push_back(read_row(run, analysis));
  return rows;
}

namespace {
std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string count(double v) { return std::isnan(v) ? "nan" : std::to_string(static_cast<long long>(v)); }
std::string padded(const std::string& s, int width, bool left) {
  if (int(s.size()) >= width) return s;
  const std::string pad(std::size_t(width) - s.size(), ' ');
  return left ? s + pad : pad + s;
}
}  // namespace

std::string table_text(const std::vector<SweepRow>& rows, const TableLayout& layout, const std::string& sweep_file) {
  std::size_t ok = 0, w = 4;
  for (const auto& r : rows) ok += r.status == "ok", w = std::max(w, r.name.size());
  std::string out = "sweep: " + sweep_file + " (" + std::to_string(rows.size()) + " runs, " + std::to_string(ok) +
                    " analysed)\n";
  out += layout.legend;
  // run, method, A_mm, the columns, status: "%-*s %-10s %7s %*s ...  %s\n"
  auto line = [&](const std::string& name, const std::string& method, const std::string& amplitude,
                  const std::vector<std::string>& cells, const std::string& status) {
    std::string l = padded(name, int(w), true) + " " + padded(method, 10, true) + " " + padded(amplitude, 7, false);
    for (std::size_t i = 0; i < cells.size(); ++i) l += " " + padded(cells[i], layout.columns[i].width, false);
    return l + "  " + status + "\n";
  };
  std::vector<std::string> headers;
  for (const auto& c : layout.columns) headers.push_back(c.header);
  out += line("run", "method", "A_mm", headers, "status");
  for (const auto& r : rows) {
    std::vector<std::string> cells;
    for (const auto& c : layout.columns)
      cells.push_back(c.count ? count(r.value(c.key)) : fixed(r.value(c.key) * c.scale, c.decimals));
    out += line(r.name, r.method, fixed(r.amplitude * 1e3, 2), cells, r.status);
  }
  return out;
}

std::string table_csv(const std::vector<SweepRow>& rows, const TableLayout& layout) {
  std::string out = "run,method,amplitude_m,status";
  for (const auto& c : layout.columns) out += "," + c.csv;
  out += ",results_dir\n";
  for (const auto& r : rows) {
    out += r.name + "," + r.method + "," + format_number(r.amplitude) + ",\"" + r.status + "\"";
    for (const auto& c : layout.columns) out += "," + format_number(r.value(c.key));
    out += ",\"" + r.results_dir + "\"\n";
  }
  return out;
}

void write_table_h5(const fs::path& file, const std::vector<SweepRow>& rows, const TableLayout& layout,
                    const std::string& sweep_file) {
  auto h5 = io::H5File::create(file.string(), true);
  io::write_string_attribute(h5.id(), "sweep_file", sweep_file);
  std::vector<std::string> names, methods, status, dirs;
  std::vector<double> amplitudes;
  for (const auto& r : rows) {
    names.push_back(r.name);
    methods.push_back(r.method);
    status.push_back(r.status);
    dirs.push_back(r.results_dir);
    amplitudes.push_back(r.amplitude);
  }
  io::write_string_dataset(h5.id(), "run", names);
  io::write_string_dataset(h5.id(), "method", methods);
  io::write_string_dataset(h5.id(), "status", status);
  io::write_string_dataset(h5.id(), "results_dir", dirs);
  io::write_double_dataset(h5.id(), "amplitude", amplitudes);
  for (const auto& c : layout.columns) {
    std::vector<double> column;
    for (const auto& r : rows) column.push_back(r.value(c.key));
    io::write_double_dataset(h5.id(), c.key, column);
  }
}

std::vector<Series> series_by_method(const std::vector<SweepRow>& rows, const std::string& y, const std::string& e,
                                     double scale) {
  std::vector<Series> out;
  for (const auto& r : rows) {
    if (std::isnan(r.amplitude)) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const Series& s) { return s.name == r.method; });
    if (it == out.end()) out.push_back({r.method, {}, {}, {}}), it = out.end() - 1;
    it->x.push_back(r.amplitude * 1e3);
    it->y.push_back(r.value(y) * scale);
    it->error.push_back(r.value(e) * scale);
  }
  for (auto& s : out) {  // by amplitude, so the line runs left to right
    std::vector<std::size_t> idx(s.x.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](auto a, auto b) { return s.x[a] < s.x[b]; });
    Series t{s.name, {}, {}, {}};
    for (auto i : idx) t.x.push_back(s.x[i]), t.y.push_back(s.y[i]), t.error.push_back(s.error[i]);
    s = std::move(t);
  }
  return out;
}

}  // namespace vb::sweep
