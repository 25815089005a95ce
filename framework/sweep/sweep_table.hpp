#pragma once
// The table a sweep gathers: one row per run, its values read from each run's analysis results
// (framework/analysis/analysis_provider.hpp: the registered analysis names the columns and reads
// them), written as a human table (summary.txt), CSV and HDF5.
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "framework/sweep/svg_plot.hpp"
#include "framework/sweep/sweep_file.hpp"

namespace vb {
class AnalysisProvider;
}

namespace vb::sweep {

// A column after run, method, amplitude and status.
struct SweepColumn {
  std::string key;     // the row's value key and the dataset in sweep.h5
  std::string csv;     // header in sweep.csv
  std::string header;  // header in summary.txt
  int width = 7;       // field width in summary.txt
  int decimals = 3;    // summary.txt shows value * scale with this many decimals
  double scale = 1.0;
  bool count = false;  // an integer count: 0 (not NaN) where a run has no result; no decimals
};

struct TableLayout {
  std::vector<SweepColumn> columns;
  std::string legend;  // lines under summary.txt's first line, each ending in '\n'
};

struct SweepRow {
  std::string name, method;
  double amplitude = std::numeric_limits<double>::quiet_NaN();  // m
  // "ok"; "missing" (no results directory), "run failed (exit N)", "no analysis" (the run has no
  // analysis results, e.g. no void fraction frames).
  std::string status = "missing";
  std::map<std::string, double> values;  // by SweepColumn::key
  std::string results_dir;
  // The value of `key`; NaN when the row has none.
  double value(const std::string& key) const;
};

// What a column holds where a run has no result: NaN, 0 for a count.
double blank_value(const SweepColumn& column);
// Every column of `layout` set to its blank value.
void blank_values(SweepRow& row, const TableLayout& layout);

// A row from the analysis results in `run.results_dir`; status "missing" or "no analysis" when
// absent (every column blank).
SweepRow read_row(const SweepRun& run, const AnalysisProvider& analysis);
std::vector<SweepRow> gather_rows(const std::vector<SweepRun>& runs, const AnalysisProvider& analysis);

std::string table_text(const std::vector<SweepRow>& rows, const TableLayout& layout, const std::string& sweep_file);
std::string table_csv(const std::vector<SweepRow>& rows, const TableLayout& layout);
void write_table_h5(const std::filesystem::path& file, const std::vector<SweepRow>& rows, const TableLayout& layout,
                    const std::string& sweep_file);

// One series per method (in order of first appearance) of column `y` against the amplitude in
// mm, with `error` as the error bars, both times `scale`; rows with a NaN amplitude left out,
// points sorted by amplitude.
std::vector<Series> series_by_method(const std::vector<SweepRow>& rows, const std::string& y, const std::string& error,
                                     double scale);

}  // namespace vb::sweep
