// vibrobed sweep: the sweep file (matrix expansion, located errors), the gathered table and the
// SVG figures (data land on the right pixels), and the paper's 31-run matrix.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "components/analysis/paper_table.hpp"
#include "framework/analysis/analysis_provider.hpp"
#include "framework/config/pipeline_file.hpp"
#include "framework/io/h5.hpp"
#include "framework/scheduler/simulation.hpp"
#include "framework/sweep/sweep.hpp"

namespace vb::sweep {
namespace {
namespace fs = std::filesystem;

const std::string kMini = std::string(VIBROBED_SOURCE_DIR) + "/pipelines/mini";

std::string sweep_error(const std::string& text) {
  try {
    parse_sweep(text, "bad.yaml", kMini);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(SweepFile, MatrixExpandsMethodsTimesAmplitudesThenSingleRuns) {
  const auto plan = parse_sweep(
      "output_dir: out\nset: [run.end_time=0.01]\nmethods:\n"
      "  - {name: m3, pipeline: method3.yaml, amplitudes: [1.0e-3, 4.5e-3], set: [a.b=1]}\n"
      "runs:\n  - {name: free, method: m3, pipeline: method3.yaml, amplitude: 0.0}\n"
      "  - {name: own, method: m3, pipeline: method3.yaml}\n",
      "s.yaml", kMini, {"x.y=2"});
  ASSERT_EQ(plan.runs.size(), 4u);
  EXPECT_EQ(plan.runs[0].name, "m3_A1.0mm");
  EXPECT_EQ(plan.runs[1].name, "m3_A4.5mm");
  EXPECT_EQ(plan.runs[2].name, "free");
  // Shared sets first (file, then command line), then the method's, then the amplitude.
  const std::vector<std::string> want{"run.end_time=0.01", "x.y=2", "a.b=1", "components.shaker.amplitude=0.0045"};
  EXPECT_EQ(plan.runs[1].sets, want);
  EXPECT_EQ(plan.runs[2].sets.back(), "components.shaker.amplitude=0");
  EXPECT_TRUE(std::isnan(plan.runs[3].amplitude));  // keeps the pipeline's own amplitude
  EXPECT_EQ(plan.runs[3].sets.back(), "x.y=2");
  EXPECT_EQ(plan.runs[0].results_dir, "out/runs/m3_A1.0mm");
  EXPECT_EQ(plan.runs[0].pipeline, fs::absolute(kMini + "/method3.yaml").lexically_normal().string());
  // Defaults: the paper's protocol.
  EXPECT_EQ(plan.analysis["lag"].get<double>(), 0.4);
  EXPECT_EQ(plan.analysis["segments"].get<int>(), 3);
  EXPECT_EQ(plan.analysis["z_min"].get<double>(), 0.064);
}

TEST(SweepFile, ErrorsNameFileLineAndKey) {
  auto msg = sweep_error("output_dir: out\nmethods:\n  - {name: m3, pipeline: method3.yaml, amplitude: [1.0e-3]}\n");
  EXPECT_NE(msg.find("bad.yaml:3:40: methods[0].amplitude: unknown key 'amplitude'; did you mean 'amplitudes'?"),
            std::string::npos) << msg;
  msg = sweep_error("output_dir: out\nmethods:\n  - {name: m3, pipeline: nowhere.yaml, amplitudes: [1.0e-3]}\n");
  EXPECT_NE(msg.find("bad.yaml:3:16: methods[0].pipeline: pipeline file '"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nowhere.yaml' not found"), std::string::npos) << msg;
  msg = sweep_error("output_dir: out\nanalysis: {t_start: 2.0, t_end: 1.0}\nmethods:\n"
                    "  - {name: m3, pipeline: method3.yaml, amplitudes: [-1.0e-3, 1.0e-3, 1.0e-3]}\n");
  EXPECT_NE(msg.find("bad.yaml:4:53: methods[0].amplitudes[0]: expected number >= 0"), std::string::npos) << msg;
  msg = sweep_error("output_dir: out\nanalysis: {t_start: 2.0, t_end: 1.0}\nmethods:\n"
                    "  - {name: m3, pipeline: method3.yaml, amplitudes: [1.0e-3, 1.0e-3]}\n");
  EXPECT_NE(msg.find("bad.yaml:2:26: analysis.t_end: must exceed analysis.t_start"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.yaml:4:61: methods[0].amplitudes[1]: run 'm3_A1.0mm' is already defined at bad.yaml:4:53"),
            std::string::npos) << msg;
  EXPECT_NE(sweep_error("methods: []\n").find("output_dir"), std::string::npos);
}

TEST(SweepPlot, NiceTicksAreRoundMultiples) {
  EXPECT_EQ(nice_ticks(0.0, 8.3), (std::vector<double>{0, 2, 4, 6, 8}));
  EXPECT_EQ(nice_ticks(0.2, 0.9), (std::vector<double>{0.2, 0.4, 0.6, 0.8}));
  // Automatic ranges end on a tick and the ticks use the same step.
  LinePlot p;
  p.series.push_back({"m", {0.0, 8.0}, {0.13, 0.91}, {}});
  const PanelAxes ax = panel_axes(p, 0, 0, 480, 360);
  EXPECT_DOUBLE_EQ(ax.x.lo, -2.0);  // 0 - 5 % padding, widened to the step 2
  EXPECT_DOUBLE_EQ(ax.x.hi, 10.0);
  EXPECT_DOUBLE_EQ(ax.y.lo, 0.0);
  EXPECT_DOUBLE_EQ(ax.y.hi, 1.0);
  EXPECT_DOUBLE_EQ(ax.y.tick_step, 0.2);
}

TEST(SweepPlot, DataMapToThePixelsOfTheAxes) {
  LinePlot p;
  p.x_min = 0, p.x_max = 10, p.y_min = 0, p.y_max = 1;
  p.series.push_back({"m4", {5.0}, {0.25}, {0.1}});
  const PanelAxes ax = panel_axes(p, 0, 0, 480, 360);
  // The plot area: margins 62 left, 100 right (the legend), 30 top, 46 bottom (svg_plot.cpp).
  EXPECT_DOUBLE_EQ(ax.x.pixel(0), 62);
  EXPECT_DOUBLE_EQ(ax.x.pixel(10), 380);
  EXPECT_DOUBLE_EQ(ax.y.pixel(0), 314);  // bottom: SVG y grows downwards
  EXPECT_DOUBLE_EQ(ax.y.pixel(1), 30);
  const std::string svg = render_svg({p});
  // The marker at (5, 0.25): x = 62 + 0.5 * 318 = 221, y = 314 - 0.25 * 284 = 243; its error
  // bar from 0.15 (271.40) to 0.35 (214.60).
  EXPECT_NE(svg.find("<circle cx=\"221.00\" cy=\"243.00\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("<line x1=\"221.00\" y1=\"271.40\" x2=\"221.00\" y2=\"214.60\""), std::string::npos) << svg;
  EXPECT_NE(svg.find(">m4</text>"), std::string::npos);  // legend
  EXPECT_NE(svg.find(">0.4</text>"), std::string::npos);  // a y tick label
  // Side-by-side panels are shifted by the panel width.
  const std::string two = render_svg({p, p});
  EXPECT_NE(two.find("<circle cx=\"701.00\" cy=\"243.00\""), std::string::npos);
  EXPECT_NE(two.find("width=\"960\""), std::string::npos);
  EXPECT_EQ(svg.find("no data in any run"), std::string::npos);
  // A panel without a single finite point (no bubbles found in any run) says so.
  LinePlot empty;
  empty.series.push_back({"m4", {1.0, 3.0}, {std::nan(""), std::nan("")}, {}});
  EXPECT_NE(render_svg({empty}).find("no data in any run"), std::string::npos);
}

TEST(SweepPlot, CcPlotHasOneLinePerMethodSortedByAmplitude) {
  std::vector<SweepRow> rows(3);
  rows[0].method = "m4", rows[0].amplitude = 4.5e-3, rows[0].values["cc_mean"] = 0.9, rows[0].values["cc_std"] = 0.05;
  rows[1].method = "m1", rows[1].amplitude = 1e-3, rows[1].values["cc_mean"] = 0.5, rows[1].values["cc_std"] = 0.1;
  rows[2].method = "m4", rows[2].amplitude = 0.0, rows[2].values["cc_mean"] = 0.2, rows[2].values["cc_std"] = 0.02;
  const LinePlot p = analysis::cc_plot(rows);
  ASSERT_EQ(p.series.size(), 2u);
  EXPECT_EQ(p.series[0].name, "m4");
  EXPECT_EQ(p.series[0].x, (std::vector<double>{0.0, 4.5}));
  EXPECT_EQ(p.series[0].y, (std::vector<double>{0.2, 0.9}));
  EXPECT_EQ(p.series[0].error, (std::vector<double>{0.02, 0.05}));
  rows[0].values["diameter_mean"] = 7.8e-3;
  EXPECT_DOUBLE_EQ(analysis::bubble_plots(rows)[0].series[0].y[1], 7.8);  // mm
}

class SweepGather : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vibrobed_SweepGather_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // A fake analysis.h5 as `vibrobed analyze` writes it (analyze_run.cpp).
  void fake_analysis(const std::string& run, double cc, double cc_std, double d, double d_std, double s) {
    fs::create_directories(dir_ / "runs" / run / "analysis");
    auto f = io::H5File::create((dir_ / "runs" / run / "analysis" / "analysis.h5").string(), true);
    io::write_double_attribute(f.id(), "cc_mean", cc);
    io::write_double_attribute(f.id(), "cc_std", cc_std);
    io::write_double_attribute(f.id(), "cc_pairs", 281);
    io::write_double_attribute(f.id(), "bubble_diameter_mean", d);
    io::write_double_attribute(f.id(), "bubble_diameter_std", d_std);
    io::write_double_attribute(f.id(), "bubble_count", 120);
    io::write_double_attribute(f.id(), "bubble_spacing_mean", s);
    io::write_double_attribute(f.id(), "bubble_spacing_std", 0.004);
    io::write_double_attribute(f.id(), "bubble_spacing_count", 40);
  }
  fs::path dir_;
};

TEST_F(SweepGather, RowsFromAnalysisFilesAndStatusOfTheOthers) {
  const auto plan = parse_sweep("output_dir: " + dir_.string() +
                                    "\nmethods:\n  - {name: method4, pipeline: method4.yaml, amplitudes: [3.0e-3, "
                                    "4.5e-3, 6.0e-3]}\n",
                                "s.yaml", kMini);
  fake_analysis("method4_A3.0mm", 0.61, 0.07, 8.1e-3, 2.5e-3, 0.05);
  fake_analysis("method4_A4.5mm", 0.86, 0.03, 9.0e-3, 2.0e-3, 0.06);
  fs::create_directories(dir_ / "runs" / "method4_A6.0mm");  // a run that has not been analysed
  std::vector<SweepRun> runs = plan.runs;
  runs.push_back(runs.back());
  runs.back().name = "method4_A8.0mm", runs.back().results_dir = (dir_ / "runs" / "method4_A8.0mm").string();
  const auto rows = gather_rows(runs, analysis_provider());
  const TableLayout layout = analysis_provider().table_layout();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].status, "ok");
  EXPECT_EQ(rows[0].value("cc_mean"), 0.61);
  EXPECT_EQ(rows[1].value("cc_std"), 0.03);
  EXPECT_EQ(rows[1].value("diameter_mean"), 9.0e-3);
  EXPECT_EQ(rows[1].value("spacings"), 40);
  EXPECT_EQ(rows[1].amplitude, 4.5e-3);
  EXPECT_EQ(rows[2].status, "no analysis");
  EXPECT_TRUE(std::isnan(rows[2].value("cc_mean")));
  EXPECT_EQ(rows[3].status, "missing");
  const std::string csv = table_csv(rows, layout);
  EXPECT_NE(csv.find("method4_A4.5mm,method4,0.0045,\"ok\",0.86,0.03,281,0.009,0.002,120,0.06,0.004,40,"),
            std::string::npos) << csv;
  EXPECT_NE(csv.find("method4_A8.0mm,method4,0.006,\"missing\",nan,"), std::string::npos) << csv;
  const std::string text = table_text(rows, layout, "s.yaml");
  EXPECT_TRUE(std::regex_search(text, std::regex("method4_A4\\.5mm +method4 +4\\.50 +0\\.860 +0\\.030 +281 +9\\.00 "
                                                 "+2\\.00 +120 +60\\.00 +4\\.00 +40 +ok")))
      << text;
  write_table_h5(dir_ / "sweep.h5", rows, layout, "s.yaml");
  auto f = io::H5File::open_read((dir_ / "sweep.h5").string());
  EXPECT_EQ(io::read_string_dataset(f.id(), "run")[1], "method4_A4.5mm");
  EXPECT_EQ(io::read_double_dataset(f.id(), "cc_mean")[0], 0.61);
}

TEST(PaperSweep, TheWholeMatrixResolvesAndValidates) {
  const auto plan = load_sweep(std::string(VIBROBED_SOURCE_DIR) + "/pipelines/paper/sweep.yaml");
  ASSERT_EQ(plan.runs.size(), 31u);  // 6 methods x 5 amplitudes + A = 0 with Method 4
  const std::vector<std::string> stand_ins = {
      "components.bed.file=~",
      "components.bed.generate={lo: [0.0, 0.0, 0.048], hi: [0.2, 0.01, 0.108], diameter: {mean: 5.0e-4}, count: 200}",
      "components.distributor.file=~",
      "components.distributor.generate={lo: [0.0, 0.0, 0.0172], hi: [0.2, 0.01, 0.0465], diameter: {mean: 4.9e-4}, "
      "count: 200}"};
  std::map<std::string, std::vector<double>> by_method;
  for (const auto& r : plan.runs) {
    SCOPED_TRACE(r.name);
    by_method[r.method].push_back(r.amplitude);
    // Validation and construction of every component, with small stand-ins for the packings
    // that the paper's pours write (as PaperMethodsCheckWithStandInPackings).
    std::vector<std::string> sets = r.sets;
    sets.insert(sets.end(), stand_ins.begin(), stand_ins.end());
    EXPECT_NO_THROW({
      Simulation sim(resolve_pipeline(r.pipeline, sets));
      EXPECT_EQ(sim.pipeline().value["components"]["shaker"]["amplitude"].get<double>(), r.amplitude);
      EXPECT_EQ(sim.end_tick(), 8000000);
    });
  }
  const std::vector<double> paper{1.0e-3, 3.0e-3, 4.5e-3, 6.0e-3, 8.0e-3};
  for (const char* m : {"method1", "method2", "method3", "method1o", "method4o"}) EXPECT_EQ(by_method[m], paper) << m;
  std::vector<double> m4 = paper;
  m4.push_back(0.0);
  EXPECT_EQ(by_method["method4"], m4);
  EXPECT_EQ(plan.analysis["lag"].get<double>(), 0.4);
  EXPECT_EQ(plan.analysis["t_start"].get<double>(), 2.0);
  EXPECT_EQ(plan.analysis["segments"].get<int>(), 3);
}

}  // namespace
}  // namespace vb::sweep
