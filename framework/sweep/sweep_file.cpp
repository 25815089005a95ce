#include "framework/sweep/sweep_file.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "framework/analysis/analysis_provider.hpp"
#include "framework/config/diagnostics.hpp"
#include "framework/config/schema_validation.hpp"
#include "framework/config/yaml_loader.hpp"
#include "framework/core/format.hpp"

namespace vb::sweep {
namespace fs = std::filesystem;

std::string matrix_run_name(const std::string& method, double amplitude_m) {
  // Shortest decimal form of the amplitude in mm (4.5e-3 m -> "4.5"), rounded to a nanometre so
  // that 1.0e-3 * 1000 does not print as 1.0000000000000002.
  const double mm = std::round(amplitude_m * 1e6) / 1e3;
  std::string a = format_number(mm);
  if (a.find('.') == std::string::npos && a.find('e') == std::string::npos) a += ".0";
  return method + "_A" + a + "mm";
}

namespace {

// schemas/sweep.json with the registered analysis's schema as its `analysis` property (without
// an analysis: the placeholder there, any mapping).
const nlohmann::json& sweep_schema() {
  static const nlohmann::json schema = [] {
    nlohmann::json s = load_schema("sweep.json");
    if (const auto* analysis = find_analysis_provider()) s["properties"]["analysis"] = analysis->options_schema();
    return s;
  }();
  return schema;
}

std::vector<std::string> strings_of(const nlohmann::json& v) {
  std::vector<std::string> out;
  for (const auto& s : v) out.push_back(s.get<std::string>());
  return out;
}

SweepPlan build(LoadedYaml loaded, const std::string& name, const fs::path& base_dir,
                const std::vector<std::string>& extra_sets, const std::string& output_dir) {
  Diagnostics diag;
  nlohmann::json& v = loaded.value;
  const SourceMap& marks = loaded.marks;
  validate_against_schema(v, sweep_schema(), "", marks, diag);
  diag.throw_if_any(name);
  apply_defaults(v, sweep_schema());

  SweepPlan plan;
  plan.file = name;
  plan.output_dir = output_dir.empty() ? v["output_dir"].get<std::string>() : output_dir;
  plan.analysis = v["analysis"];
  if (const auto* analysis = find_analysis_provider()) analysis->check_options(plan.analysis, "analysis", marks, diag);

  const std::string amp_key = v["amplitude_key"].get<std::string>();
  std::vector<std::string> shared = strings_of(v["set"]);
  shared.insert(shared.end(), extra_sets.begin(), extra_sets.end());

  std::map<std::string, std::string> seen;  // run name -> key path where it was defined
  // A pipeline path is relative to the sweep file; a missing one is reported at its key.
  auto pipeline_path = [&](const nlohmann::json& entry, const std::string& key) -> std::string {
    fs::path f = entry["pipeline"].get<std::string>();
    if (f.is_relative()) f = base_dir / f;
    f = fs::absolute(f).lexically_normal();
    if (!fs::exists(f)) diag.error(marks, key, "pipeline file '" + f.string() + "' not found");
    return f.string();
  };
  auto add_run = [&](SweepRun r, const std::string& where) {
    if (auto it = seen.find(r.name); it != seen.end()) {
      diag.error(marks, where,
                 "run '" + r.name + "' is already defined at " + marks.find(it->second).str() + " (" + it->second + ")");
      return;
    }
    seen.emplace(r.name, where);
    r.results_dir = (fs::path(plan.output_dir) / "runs" / r.name).string();
    plan.runs.push_back(std::move(r));
  };
  auto amplitude_set = [&](double a) { return amp_key + "=" + format_number(a); };

  for (std::size_t i = 0; i < v["methods"].size(); ++i) {
    const auto& m = v["methods"][i];
    const std::string path = SourceMap::index("methods", i);
    const std::string pipeline = pipeline_path(m, path + ".pipeline");
    const auto method_sets = strings_of(m["set"]);
    for (std::size_t k = 0; k < m["amplitudes"].size(); ++k) {
      SweepRun r;
      r.method = m["name"].get<std::string>();
      r.amplitude = m["amplitudes"][k].get<double>();
      r.name = matrix_run_name(r.method, r.amplitude);
      r.pipeline = pipeline;
      r.sets = shared;
      r.sets.insert(r.sets.end(), method_sets.begin(), method_sets.end());
      r.sets.push_back(amplitude_set(r.amplitude));
      add_run(std::move(r), SourceMap::index(path + ".amplitudes", k));
    }
  }
  for (std::size_t i = 0; i < v["runs"].size(); ++i) {
    const auto& s = v["runs"][i];
    const std::string path = SourceMap::index("runs", i);
    SweepRun r;
    r.name = s["name"].get<std::string>();
    r.method = s["method"].get<std::string>();
    r.pipeline = pipeline_path(s, path + ".pipeline");
    r.amplitude = std::numeric_limits<double>::quiet_NaN();
    r.sets = shared;
    const auto own = strings_of(s["set"]);
    r.sets.insert(r.sets.end(), own.begin(), own.end());
    if (s.contains("amplitude")) {
      r.amplitude = s["amplitude"].get<double>();
      r.sets.push_back(amplitude_set(r.amplitude));
    }
    add_run(std::move(r), path + ".name");
  }
  if (plan.runs.empty() && diag.empty()) diag.error(marks, "", "no runs: give 'methods' (with amplitudes) or 'runs'");
  diag.throw_if_any(name);
  return plan;
}

}  // namespace

SweepPlan load_sweep(const std::string& file, const std::vector<std::string>& extra_sets, const std::string& output_dir) {
  if (!fs::exists(file)) throw ConfigError(file + ": sweep file not found");
  return build(load_yaml_file(file), file, fs::path(file).parent_path(), extra_sets, output_dir);
}

SweepPlan parse_sweep(const std::string& text, const std::string& name, const std::string& base_dir,
                      const std::vector<std::string>& extra_sets, const std::string& output_dir) {
  return build(parse_yaml(text, name), name, base_dir, extra_sets, output_dir);
}

}  // namespace vb::sweep
