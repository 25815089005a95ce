#pragma once
// What `vibrobed sweep` gathers of the paper's measures: the table's columns (CC with its error
// bar and pair count; bubble diameter and spacing with theirs and their counts), read from a
// run's analysis/analysis.h5 (written by analyze_run), and the figures drawn from the table
// (Fig. 8: CC against amplitude per method; Fig. 9: bubble diameter and spacing per method).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "framework/sweep/svg_plot.hpp"
#include "framework/sweep/sweep_table.hpp"

namespace vb::analysis {

// Columns, keyed as the datasets of sweep.h5: cc_mean, cc_std, cc_pairs, diameter_mean,
// diameter_std, bubbles, spacing_mean, spacing_std, spacings (lengths in m).
sweep::TableLayout paper_table_layout();
// The columns from `run_dir`/analysis/analysis.h5 (NaN where an attribute is absent); nullopt
// when the file does not exist.
std::optional<std::map<std::string, double>> read_paper_results(const std::string& run_dir);

// The figures from a gathered table: methods in order of first appearance, rows with a NaN
// amplitude left out of the against-amplitude plots.
sweep::LinePlot cc_plot(const std::vector<sweep::SweepRow>& rows);
std::vector<sweep::LinePlot> bubble_plots(const std::vector<sweep::SweepRow>& rows);
// fig8_cc.svg and fig9_bubbles.svg in `dir`, and the same as .png; returns their names.
std::vector<std::string> write_paper_figures(const std::filesystem::path& dir, const std::vector<sweep::SweepRow>& rows);

}  // namespace vb::analysis
