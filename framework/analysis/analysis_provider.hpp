#pragma once
// The analysis of a run's results, as the framework sees it: `vibrobed analyze` and `vibrobed
// sweep` call it through this interface, and the analysis side (components/analysis) registers
// its provider statically, as components register their types. The framework names no
// component: what the analysis measures, its options, the table's columns and the figures are
// the provider's.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/config/diagnostics.hpp"
#include "framework/config/source_map.hpp"
#include "framework/sweep/sweep_table.hpp"

namespace CLI {
class App;
}

namespace vb {

class AnalysisProvider {
 public:
  virtual ~AnalysisProvider() = default;

  // The sweep file's `analysis:` block. Its JSON Schema (with defaults): the sweep file's schema
  // takes it as its `analysis` property, so its errors come in the same pass as the others'.
  virtual const nlohmann::json& options_schema() const = 0;
  // Checks across the keys of the block (validated, defaults applied) found at `path` of the
  // file; appends located errors to `diag`.
  virtual void check_options(const nlohmann::json& options, const std::string& path, const SourceMap& marks,
                             Diagnostics& diag) const = 0;

  // Analyses the results directory `run_dir` with the options of an `analysis:` block; writes
  // its results there. Exit code: 0 done, else failed (the message on `log`).
  virtual int analyze(const std::string& run_dir, const nlohmann::json& options, std::ostream& log) const = 0;

  // The sweep's table: the columns after run, method, amplitude and status, and the lines
  // explaining them.
  virtual sweep::TableLayout table_layout() const = 0;
  // The column values of an analysed run (by SweepColumn::key; NaN where unknown); nullopt when
  // the run has no analysis results.
  virtual std::optional<std::map<std::string, double>> read_results(const std::string& run_dir) const = 0;
  // Writes the figures of a gathered table into `dir`; returns the names of the files written.
  virtual std::vector<std::string> write_figures(const std::filesystem::path& dir,
                                                 const std::vector<sweep::SweepRow>& rows) const = 0;

  // The command line. `vibrobed analyze`: adds the sub-command to `app`; `run` runs it when it
  // was chosen (after parsing), printing to the stream.
  struct Command {
    CLI::App* command = nullptr;
    std::function<int(std::ostream&)> run;
  };
  virtual Command add_analyze_command(CLI::App& app) const = 0;
  // `vibrobed sweep`: adds the options that override keys of the sweep file's `analysis:`; the
  // returned function, called after parsing, puts those given into `overrides` (key -> value).
  virtual std::function<void(nlohmann::json& overrides)> add_sweep_options(CLI::App& sweep) const = 0;
};

// One provider at most (a second registration throws std::logic_error at start-up).
void register_analysis_provider(std::unique_ptr<AnalysisProvider> provider);
// The registered provider; nullptr when none is linked in (a framework-only binary).
const AnalysisProvider* find_analysis_provider();
// The same; throws ConfigError when none is linked in.
const AnalysisProvider& analysis_provider();

// In the provider's .cpp:  static const vb::AnalysisProviderRegistrar registrar{std::make_unique<MyAnalysis>()};
struct AnalysisProviderRegistrar {
  explicit AnalysisProviderRegistrar(std::unique_ptr<AnalysisProvider> provider) {
    register_analysis_provider(std::move(provider));
  }
};

}  // namespace vb
