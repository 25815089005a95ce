#include "components/analysis/paper_table.hpp"

#include <cmath>

#include "components/analysis/plot_png.hpp"
#include "framework/io/h5.hpp"

namespace vb::analysis {
namespace fs = std::filesystem;

sweep::TableLayout paper_table_layout() {
  sweep::TableLayout t;
  //           key              csv               header    width decimals scale count
  t.columns = {{"cc_mean", "cc_mean", "CC", 7, 3, 1.0, false},
               {"cc_std", "cc_std", "CC_std", 7, 3, 1.0, false},
               {"cc_pairs", "cc_pairs", "pairs", 6, 0, 1.0, true},
               {"diameter_mean", "diameter_mean_m", "d_mm", 7, 2, 1e3, false},
               {"diameter_std", "diameter_std_m", "d_std", 7, 2, 1e3, false},
               {"bubbles", "bubbles", "n_d", 6, 0, 1.0, true},
               {"spacing_mean", "spacing_mean_m", "s_mm", 7, 2, 1e3, false},
               {"spacing_std", "spacing_std_m", "s_std", 7, 2, 1e3, false},
               {"spacings", "spacings", "n_s", 6, 0, 1.0, true}};
  t.legend =
      "CC = mean +- sample std of the segment means (paper eq. 12); d = bubble diameter, s = spacing of\n"
      "neighbours in a row, mean +- sample std over all bubbles of the window, in mm.\n";
  return t;
}

std::optional<std::map<std::string, double>> read_paper_results(const std::string& run_dir) {
  const fs::path file = fs::path(run_dir) / "analysis" / "analysis.h5";
  if (!fs::exists(file)) return std::nullopt;
  auto f = io::H5File::open_read(file.string());
  auto attr = [&](const char* key) {
    return io::has_attribute(f.id(), key) ? io::read_double_attribute(f.id(), key) : std::nan("");
  };
  // column -> attribute of analysis.h5 (analyze_run.cpp)
  return std::map<std::string, double>{{"cc_mean", attr("cc_mean")},
                                       {"cc_std", attr("cc_std")},
                                       {"cc_pairs", attr("cc_pairs")},
                                       {"diameter_mean", attr("bubble_diameter_mean")},
                                       {"diameter_std", attr("bubble_diameter_std")},
                                       {"bubbles", attr("bubble_count")},
                                       {"spacing_mean", attr("bubble_spacing_mean")},
                                       {"spacing_std", attr("bubble_spacing_std")},
                                       {"spacings", attr("bubble_spacing_count")}};
}

sweep::LinePlot cc_plot(const std::vector<sweep::SweepRow>& rows) {
  sweep::LinePlot p;
  p.title = "CC against amplitude (cf. paper Fig. 8)";
  p.x_label = "shaker amplitude A, mm";
  p.y_label = "CC (mean +- std of segment means)";
  p.series = sweep::series_by_method(rows, "cc_mean", "cc_std", 1.0);
  p.x_min = 0.0;  // amplitudes from zero, as the paper's Fig. 8
  return p;
}

std::vector<sweep::LinePlot> bubble_plots(const std::vector<sweep::SweepRow>& rows) {
  sweep::LinePlot d, s;
  d.title = "Bubble diameter (cf. paper Fig. 9)";
  d.x_label = s.x_label = "shaker amplitude A, mm";
  d.y_label = "equivalent diameter, mm (mean +- std)";
  d.series = sweep::series_by_method(rows, "diameter_mean", "diameter_std", 1e3);
  s.title = "Bubble spacing in a row (cf. paper Fig. 9)";
  s.y_label = "horizontal spacing, mm (mean +- std)";
  s.series = sweep::series_by_method(rows, "spacing_mean", "spacing_std", 1e3);
  d.x_min = s.x_min = 0.0;
  return {d, s};
}

std::vector<std::string> write_paper_figures(const fs::path& dir, const std::vector<sweep::SweepRow>& rows) {
  const std::vector<sweep::LinePlot> fig8 = {cc_plot(rows)}, fig9 = bubble_plots(rows);
  sweep::write_svg((dir / "fig8_cc.svg").string(), fig8);
  sweep::write_svg((dir / "fig9_bubbles.svg").string(), fig9);
  // The same figures as PNG, for viewers and documents that take no SVG.
  write_plot_png(dir / "fig8_cc.png", fig8);
  write_plot_png(dir / "fig9_bubbles.png", fig9);
  return {"fig8_cc.svg", "fig9_bubbles.svg", "fig8_cc.png", "fig9_bubbles.png"};
}

}  // namespace vb::analysis
