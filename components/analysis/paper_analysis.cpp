// The analysis the framework calls (framework/analysis/analysis_provider.hpp): `vibrobed analyze`
// and the sweep's `analysis:` block, table and figures, all of the paper's measures.
#include <cmath>
#include <CLI/CLI.hpp>

#include <memory>
#include <ostream>

#include "components/analysis/analyze_run.hpp"
#include "components/analysis/paper_table.hpp"
#include "components/analysis/summary.hpp"
#include "framework/analysis/analysis_provider.hpp"
#include "framework/config/schema_validation.hpp"

namespace vb::analysis {
namespace {

Connectivity connectivity_of(const std::string& s) {
  if (s == "eight") return Connectivity::eight;
  if (s == "four") return Connectivity::four;
  throw ConfigError("bubble connectivity '" + s + "': the values this build knows: \"eight\", \"four\"");
}

// A sweep file's `analysis:` block (schemas/analysis.json, defaults applied) as options.
AnalyzeOptions options_of(const std::string& run_dir, const nlohmann::json& an) {
  AnalyzeOptions a;
  a.run_dir = run_dir;
  a.cc.t_start = an["t_start"].get<double>();
  a.cc.t_end = an["t_end"].get<double>();
  a.cc.lag = an["lag"].get<double>();
  a.cc.segments = an["segments"].get<int>();
  a.cc.roi.z_min = an["z_min"].get<double>();
  a.cc.roi.z_max = an["z_max"].get<double>();
  a.bubbles.threshold = an["threshold"].get<double>();
  a.bubbles.roi = a.cc.roi;
  if (an.contains("bubble_z_min")) a.bubbles.roi.z_min = an["bubble_z_min"].get<double>();
  if (an.contains("bubble_z_max")) a.bubbles.roi.z_max = an["bubble_z_max"].get<double>();
  a.bubbles.connectivity = connectivity_of(an["bubble_connectivity"].get<std::string>());
  a.bubbles.min_cells = an["bubble_min_cells"].get<int>();
  a.bubbles.reject_touching_roi = an["bubble_reject_touching"].get<bool>();
  return a;
}

class PaperAnalysis final : public AnalysisProvider {
 public:
  const nlohmann::json& options_schema() const override { return load_schema("analysis.json"); }

  void check_options(const nlohmann::json& an, const std::string& path, const SourceMap& marks,
                     Diagnostics& diag) const override {
    const auto key = [&](const char* k) { return SourceMap::join(path, k); };
    const double t_start = an["t_start"].get<double>(), z_min = an["z_min"].get<double>();
    if (!(an["t_end"].get<double>() > t_start))
      diag.error(marks, key("t_end"), "must exceed " + key("t_start") + " (" + format_number(t_start) + ")");
    if (!(an["z_max"].get<double>() > z_min))
      diag.error(marks, key("z_max"), "must exceed " + key("z_min") + " (" + format_number(z_min) + ")");
  }

  int analyze(const std::string& run_dir, const nlohmann::json& options, std::ostream& log) const override {
    return analyze_run(options_of(run_dir, options), log);
  }

  sweep::TableLayout table_layout() const override { return paper_table_layout(); }
  std::optional<std::map<std::string, double>> read_results(const std::string& run_dir) const override {
    return read_paper_results(run_dir);
  }
  std::vector<std::string> write_figures(const std::filesystem::path& dir,
                                         const std::vector<sweep::SweepRow>& rows) const override {
    return write_paper_figures(dir, rows);
  }

  Command add_analyze_command(CLI::App& app) const override {
    auto an = std::make_shared<AnalyzeOptions>();
    auto* cmd = app.add_subcommand("analyze", "CC, bubble size and spacing of a run's void fraction frames");
    cmd->add_option("run_dir", an->run_dir, "results directory of a run")->required();
    cmd->add_option("--probe", an->probe, "probe/void_fraction_map group (default: the first)");
    cmd->add_option("--lag", an->cc.lag, "s between correlated frames (default 0.4 = two periods at 5 Hz)");
    cmd->add_option("--t-start", an->cc.t_start, "analysis window start, s (default 2)");
    cmd->add_option("--t-end", an->cc.t_end, "analysis window end, s (default 8)");
    cmd->add_option("--segments", an->cc.segments, "segments of the window (default 3)");
    cmd->add_option("--z-min", an->cc.roi.z_min, "region of interest bottom, m (default 0.064)");
    cmd->add_option("--z-max", an->cc.roi.z_max, "region of interest top, m (default 0.126)");
    cmd->add_option("--threshold", an->bubbles.threshold, "bubble void fraction threshold (default 0.8)");
    auto connectivity = std::make_shared<std::string>("eight");
    cmd->add_option("--bubble-connectivity", *connectivity,
                    "eight (edge or corner, default) or four (edges only); not stated by the paper")
        ->check(CLI::IsMember({"eight", "four"}));
    cmd->add_option("--bubble-min-cells", an->bubbles.min_cells, "smaller regions are not counted (default 1)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--bubble-reject-touching", an->bubbles.reject_touching_roi,
                  "drop bubbles cut by the region's edge or a side wall (not stated by the paper)");
    auto band = std::make_shared<std::pair<double, double>>(NAN, NAN);
    cmd->add_option("--bubble-z-min", band->first,
                    "bottom of the band where bubbles are detected, m (default: --z-min; not stated by the paper)");
    cmd->add_option("--bubble-z-max", band->second, "top of that band, m (default: --z-max)");
    return {cmd, [an, connectivity, band](std::ostream& out) {
              an->bubbles.roi = an->cc.roi;
              if (!std::isnan(band->first)) an->bubbles.roi.z_min = band->first;
              if (!std::isnan(band->second)) an->bubbles.roi.z_max = band->second;
              an->bubbles.connectivity = connectivity_of(*connectivity);
              return analyze_run(*an, out);
            }};
  }

  std::function<void(nlohmann::json&)> add_sweep_options(CLI::App& sweep) const override {
    struct Values {
      double lag = 0, t_start = 0, t_end = 0, z_min = 0, z_max = 0;
      int segments = 0;
    };
    auto v = std::make_shared<Values>();
    auto* o_lag = sweep.add_option("--lag", v->lag, "analysis: s between correlated frames");
    auto* o_ts = sweep.add_option("--t-start", v->t_start, "analysis window start, s");
    auto* o_te = sweep.add_option("--t-end", v->t_end, "analysis window end, s");
    auto* o_seg = sweep.add_option("--segments", v->segments, "analysis: segments of the window");
    auto* o_zmin = sweep.add_option("--z-min", v->z_min, "analysis: region of interest bottom, m");
    auto* o_zmax = sweep.add_option("--z-max", v->z_max, "analysis: region of interest top, m");
    return [=](nlohmann::json& overrides) {
      if (o_lag->count()) overrides["lag"] = v->lag;
      if (o_ts->count()) overrides["t_start"] = v->t_start;
      if (o_te->count()) overrides["t_end"] = v->t_end;
      if (o_seg->count()) overrides["segments"] = v->segments;
      if (o_zmin->count()) overrides["z_min"] = v->z_min;
      if (o_zmax->count()) overrides["z_max"] = v->z_max;
    };
  }
};

const AnalysisProviderRegistrar registrar{std::make_unique<PaperAnalysis>()};

}  // namespace
}  // namespace vb::analysis
