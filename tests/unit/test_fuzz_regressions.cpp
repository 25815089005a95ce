// Inputs the fuzzers found (tests/fuzz/regressions) and hand-made nasty inputs: each must give
// a clean ConfigError or succeed, never crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/particles/packing/packing_file.hpp"
#include "framework/config/pipeline_file.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace {

void feed(const std::string& text) {
  try {
    Simulation sim(resolve_pipeline_text(text, "regression.yaml"));
  } catch (const ConfigError&) {
  }
  try {
    parse_packing_csv(text, "regression.csv");
  } catch (const ConfigError&) {
  }
}

TEST(FuzzRegressions, NoCrash) {
  const auto dir = std::filesystem::path(VIBROBED_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename() == ".gitkeep") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_FATAL_FAILURE(feed(ss.str()));
  }
  // Hand-made: deep nesting, aliases, binary junk, huge numbers.
  feed(std::string(5000, '[') + std::string(5000, ']'));
  feed("a: &x [*x]\n");
  feed(std::string("\0\xff\xfe{:}", 6));
  feed("run: {end_time: 1e308}\ncomponents: {a: {type: test/node, dt: 4.9e-324}}\n");
  feed("x,y,z,d\n1e999,1,1,1\n");
}

}  // namespace
}  // namespace vb
