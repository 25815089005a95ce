// Invalid pipelines: each error names file:line:col, the key path, what was expected and what
// was found; all errors come in one pass.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/config/pipeline_file.hpp"
#include "framework/scheduler/simulation.hpp"
#include "framework/sweep/sweep_file.hpp"
#include "test_support.hpp"

namespace vb {
namespace {

std::string build_error(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    Simulation sim(resolve_pipeline_text(yaml, "bad.yaml", sets));
    sim.setup(nullptr);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

const char* kGood = R"(run:
  end_time: 0.01
components:
  a:
    type: test/node
    dt: 0.001
    writes: [x]
  b:
    type: test/node
    dt: 0.001
    reads: [x]
)";

TEST(PipelineValidation, GoodPipelineBuilds) { EXPECT_EQ(build_error(kGood), "<no error>"); }

TEST(PipelineValidation, UnknownKeySuggestsTheValidName) {
  const auto msg = build_error("run:\n  end_time: 0.01\n  progres_interval: 1\ncomponents:\n  a: {type: test/node, dtt: 0.1}\n");
  EXPECT_NE(msg.find("bad.yaml:3:3: run.progres_interval: unknown key 'progres_interval'; did you mean 'progress_interval'?"),
            std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.yaml:5:24: components.a.dtt: unknown key 'dtt'; did you mean 'dt'?"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 errors"), std::string::npos) << msg;
}

TEST(PipelineValidation, WrongTypeSaysExpectedAndFound) {
  const auto msg = build_error("run:\n  end_time: soon\ncomponents:\n  a: {type: test/node}\n");
  EXPECT_NE(msg.find("bad.yaml:2:3: run.end_time: expected number > 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found string \"soon\""), std::string::npos) << msg;
}

TEST(PipelineValidation, OutOfRangeValue) {
  const auto msg = build_error("run: {end_time: 0.01}\ncomponents:\n  a:\n    type: test/node\n    restitution: 1.2\n");
  EXPECT_NE(msg.find("bad.yaml:5:5: components.a.restitution: expected number >= 0 <= 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found number 1.2"), std::string::npos) << msg;
}

TEST(PipelineValidation, DuplicateKeyRejected) {
  const auto msg = build_error("run: {end_time: 0.01}\ncomponents:\n  a: {type: test/node}\n  a: {type: test/node}\n");
  EXPECT_NE(msg.find("bad.yaml:4:3: components.a: duplicate key 'a' (first given at bad.yaml:3:3)"), std::string::npos)
      << msg;
}

TEST(PipelineValidation, MissingFileNamesKeyAndLine) {
  const auto msg = build_error("run: {end_time: 0.01}\ncomponents:\n  a:\n    type: test/node\n    input_file: nowhere.csv\n");
  // Input paths are made absolute (relative to the file that names them) so the message says
  // exactly which file was looked for.
  EXPECT_NE(msg.find("bad.yaml:5:5: components.a.input_file: file '/"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/nowhere.csv' not found"), std::string::npos) << msg;
}

TEST(PipelineValidation, UnknownComponentTypeSuggests) {
  const auto msg = build_error("run: {end_time: 0.01}\ncomponents:\n  a: {type: test/nod}\n");
  EXPECT_NE(msg.find("bad.yaml:3:7: components.a.type: unknown component type 'test/nod'; did you mean 'test/node'?"),
            std::string::npos) << msg;
}

TEST(PipelineValidation, UnwiredInputSuggestsWrittenNames) {
  const auto msg = build_error(kGood, {"components.b.reads=[xx]"});
  EXPECT_NE(msg.find("components.b: reads 'xx' (scalar), which no component writes; did you mean 'x'?"),
            std::string::npos) << msg;
}

TEST(PipelineValidation, TwoWritersOfOneDatum) {
  const auto msg = build_error(kGood, {"components.b.writes=[x]", "components.b.reads=[]"});
  EXPECT_NE(msg.find("components.b: writes 'x', which component 'a' also writes"), std::string::npos) << msg;
}

TEST(PipelineValidation, RatesMustBeIntegerMultiples) {
  const auto msg = build_error(kGood, {"components.a.dt=0.003", "components.b.dt=0.002"});
  EXPECT_NE(msg.find("components.a: period 0.003 s is not an integer multiple of the period 0.002 s of 'b'"),
            std::string::npos) << msg;
}

TEST(PipelineValidation, CycleNamesItsMembers) {
  const auto msg = build_error(kGood, {"components.a.reads=[y]", "components.b.writes=[y]"});
  EXPECT_NE(msg.find("same-step cycle of 2 components: a, b"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a -> b via 'x'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("b -> a via 'y'"), std::string::npos) << msg;
}

TEST(PipelineValidation, LaggedEdgeBreaksTheCycle) {
  EXPECT_EQ(build_error(kGood, {"components.a.reads=[y]", "components.b.writes=[y]", "components.a.lagged=[y]"}),
            "<no error>");
}

TEST(PipelineValidation, LaggingSomethingNotReadIsAnError) {
  const auto msg = build_error(kGood, {"components.a.lagged=[q]"});
  EXPECT_NE(msg.find("components.a.lagged: declares 'q' lagged, but the component does not read it"), std::string::npos)
      << msg;
}

TEST(PipelineValidation, AllErrorsInOnePassAcrossComponents) {
  const auto msg = build_error("run: {end_time: -1}\ncomponents:\n  a: {type: test/node, dt: x}\n  b: {type: nope}\n");
  EXPECT_NE(msg.find("3 errors"), std::string::npos) << msg;
  EXPECT_NE(msg.find("run.end_time"), std::string::npos) << msg;
  EXPECT_NE(msg.find("components.a.dt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("components.b.type"), std::string::npos) << msg;
}

TEST(PipelineValidation, DefaultsAreFilledIntoTheResolvedPipeline) {
  Simulation sim(resolve_pipeline_text(kGood, "good.yaml"));
  EXPECT_EQ(sim.pipeline().value["run"]["output_dir"], "results");
  EXPECT_EQ(sim.pipeline().value["components"]["a"]["role"], "solver");
}

// As `vibrobed check` runs: packings still to be poured are replaced by their stand_in.
struct CheckMode {
  CheckMode() { set_check_mode(true); }
  ~CheckMode() { set_check_mode(false); }
};

TEST(PipelineValidation, EveryShippedPipelinePassesCheck) {
  namespace fs = std::filesystem;
  const CheckMode check;
  int checked = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(VIBROBED_SOURCE_DIR) / "pipelines")) {
    if (e.path().extension() != ".yaml") continue;
    // Scene files are completed by the method files that extend them, and the files in
    // pipelines/methods/ are the fragments those method files add to a scene.
    if (e.path().filename().string().rfind("scene", 0) == 0) continue;
    if (e.path().parent_path().filename() == "methods") continue;
    // Sweep files (schemas/sweep.json) list runs of the pipelines beside them; each of their runs
    // is resolved and validated.
    if (e.path().filename().string().rfind("sweep", 0) == 0) {
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW({
        const auto plan = sweep::load_sweep(e.path().string());
        if (e.path().parent_path().filename() != "paper")  // PaperSweep checks the full case's 31 runs
          for (const auto& r : plan.runs) Simulation(resolve_pipeline(r.pipeline, r.sets)).setup(nullptr);
      });
      ++checked;
      continue;
    }
    // The full case's methods read packings that its pour pipelines make (a cluster run): they
    // are checked with the stand_in packings their scene declares, as `vibrobed check` does.
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW({
      Simulation sim(resolve_pipeline(e.path().string()));
      sim.setup(nullptr);
    });
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// The full reference case is complete and consistent: every method pipeline validates and builds
// (grid, coupling, walls, plate separation, time-step checks) with the stand-in packings its
// scene declares for `vibrobed check`, placed where the pours put theirs; without check mode
// the missing pours are an error.
TEST(PipelineValidation, PaperMethodsCheckWithStandInPackings) {
  for (const char* m : {"method1", "method1o", "method2", "method3", "method4", "method4o"}) {
    SCOPED_TRACE(m);
    const auto file = std::string(VIBROBED_SOURCE_DIR) + "/pipelines/paper/" + m + ".yaml";
    if (!std::filesystem::exists(std::string(VIBROBED_SOURCE_DIR) + "/results/paper_pour_bed/bed.h5")) {
      const auto msg = test_support::error_of([&] { Simulation sim(resolve_pipeline(file)); });
      EXPECT_NE(msg.find("components.bed.file: particle file"), std::string::npos) << msg;
      EXPECT_NE(msg.find("not found (its stand_in is used only by vibrobed check and graph)"), std::string::npos) << msg;
    }
    const CheckMode check;
    EXPECT_NO_THROW({
      Simulation sim(resolve_pipeline(file));
      sim.setup(nullptr);
      // 8 s of 1e-6 s DEM steps inside 1e-4 s gas steps.
      EXPECT_EQ(sim.end_tick(), 8000000);
      EXPECT_EQ(sim.schedule().macro_ticks, 100);
    });
  }
}

}  // namespace
}  // namespace vb
