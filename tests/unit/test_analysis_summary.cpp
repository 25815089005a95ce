// Plain-text `key: value` summaries of the analysis (components/analysis).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/analysis/summary.hpp"

using namespace vb::analysis;

namespace {
std::map<std::string, std::string> parse(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(": ");
    EXPECT_NE(colon, std::string::npos) << line;
    out[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return out;
}
}  // namespace

TEST(AnalysisSummary, LinesAreKeyColonValueInOrderAndNumbersRoundTrip) {
  Summary s;
  s.add("cc.mean", 0.1 + 0.2);
  s.add("count", std::size_t(3));
  s.add("label", "method 4");
  s.add("missing", std::numeric_limits<double>::quiet_NaN());
  s.add("whole", 2.0);
  EXPECT_EQ(s.text(), "cc.mean: 0.30000000000000004\ncount: 3\nlabel: method 4\nmissing: nan\nwhole: 2\n");
  EXPECT_EQ(std::stod(parse(s.text())["cc.mean"]), 0.1 + 0.2);
}

TEST(AnalysisSummary, BadKeysAndValuesAreRejected) {
  Summary s;
  EXPECT_THROW(s.add("", 1.0), std::invalid_argument);
  EXPECT_THROW(s.add("a b", 1.0), std::invalid_argument);
  EXPECT_THROW(s.add("a:b", 1.0), std::invalid_argument);
  EXPECT_THROW(s.add("a", "two\nlines"), std::invalid_argument);
  EXPECT_TRUE(s.entries().empty());
}

TEST(AnalysisSummary, CorrelationAndBubbleResultsCarryTheirSettings) {
  CcProtocol p;
  CcResult r;
  r.segments = {{2, 4, 100, 0.9}, {4, 6, 100, 0.8}, {6, 8, 81, 0.7}};
  r.summary = describe(std::vector<double>{0.9, 0.8, 0.7});
  r.frames_in_window = 301;
  r.match_tolerance_used = 0.01;
  BubbleOptions o;
  BubbleSequenceResult b;
  b.frames = 301;
  b.diameter = describe(std::vector<double>{0.007, 0.009});
  Summary s;
  add_correlation(s, r, p);
  add_bubbles(s, b, o);
  const auto kv = parse(s.text());
  EXPECT_EQ(kv.at("cc.lag_s"), "0.4");
  EXPECT_EQ(kv.at("cc.roi.z_min_m"), "0.064");
  EXPECT_EQ(kv.at("cc.roi.x_min_m"), "-inf");
  EXPECT_EQ(kv.at("cc.segment.2.pairs"), "81");
  EXPECT_EQ(kv.at("cc.segments_used"), "3");
  EXPECT_NEAR(std::stod(kv.at("cc.mean")), 0.8, 1e-15);
  EXPECT_NEAR(std::stod(kv.at("cc.std_sample")), 0.1, 1e-15);
  EXPECT_EQ(kv.at("bubbles.threshold"), "0.8");
  EXPECT_EQ(kv.at("bubbles.connectivity"), "8");  // the defaults: only what the paper states
  EXPECT_EQ(kv.at("bubbles.min_cells"), "1");
  EXPECT_EQ(kv.at("bubbles.row_tolerance_m"), "auto");
  EXPECT_EQ(kv.at("bubbles.diameter.count"), "2");
  EXPECT_NEAR(std::stod(kv.at("bubbles.diameter.mean_m")), 0.008, 1e-15);
  EXPECT_EQ(kv.at("bubbles.spacing.mean_m"), "nan");
}

TEST(AnalysisSummary, WriteCreatesTheFile) {
  Summary s;
  s.add("a", 1.5);
  const auto path = std::filesystem::temp_directory_path() / ("vibrobed_AnalysisSummary_" + std::to_string(::getpid()) + ".txt");
  s.write(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "a: 1.5\n");
  std::filesystem::remove(path);
}
