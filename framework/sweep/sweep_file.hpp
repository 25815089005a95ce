#pragma once
// A sweep file (schemas/sweep.json): a matrix of runs, method x amplitude, plus single runs,
// with shared --set overrides, the analysis options and an output directory. Read through the
// config layer, so every error names file:line:col and the key. The `analysis:` block is the
// registered analysis's (framework/analysis/analysis_provider.hpp): its schema and checks.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vb::sweep {

struct SweepRun {
  std::string name;         // also its results directory under <output_dir>/runs/
  std::string method;       // the table's method column
  std::string pipeline;     // absolute path
  double amplitude = 0.0;   // m; NaN when the run keeps its pipeline's own amplitude
  std::vector<std::string> sets;  // every --set of the run, in order (shared, method/run, amplitude)
  std::string results_dir;
};

struct SweepPlan {
  std::string file;        // the sweep file
  std::string output_dir;
  std::vector<SweepRun> runs;  // methods first (in file order, amplitudes in file order), then runs
  // The `analysis:` block, validated, with its defaults: the options every run is analysed with.
  nlohmann::json analysis = nlohmann::json::object();
};

// Run names of the matrix: "<method>_A<amplitude in mm>mm", e.g. "method4_A4.5mm".
std::string matrix_run_name(const std::string& method, double amplitude_m);

// Reads and checks `file`; `extra_sets` (from the command line) are added to every run after the
// file's shared ones; `output_dir` non-empty replaces the file's. Throws ConfigError with every
// error found.
SweepPlan load_sweep(const std::string& file, const std::vector<std::string>& extra_sets = {},
                     const std::string& output_dir = "");
// The same from text (tests); relative pipeline paths are taken relative to `base_dir`.
SweepPlan parse_sweep(const std::string& text, const std::string& name, const std::string& base_dir,
                      const std::vector<std::string>& extra_sets = {}, const std::string& output_dir = "");

}  // namespace vb::sweep
