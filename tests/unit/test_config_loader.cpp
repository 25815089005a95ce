// Pipeline loading: YAML with locations, duplicate keys, extend chains and --set overrides.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/config/pipeline_file.hpp"
#include "framework/config/yaml_loader.hpp"
#include "framework/core/errors.hpp"
#include "test_support.hpp"

namespace vb {
namespace {

using test_support::error_of;

TEST(ConfigYaml, ScalarsFollowYamlCoreSchema) {
  auto y = parse_yaml("a: 1\nb: 1.5e-6\nc: true\nd: hello\ne: '12'\nf: ~\ng: [1, 2.0]\n", "t.yaml");
  EXPECT_TRUE(y.value["a"].is_number_integer());
  EXPECT_DOUBLE_EQ(y.value["b"].get<double>(), 1.5e-6);
  EXPECT_TRUE(y.value["c"].get<bool>());
  EXPECT_EQ(y.value["d"], "hello");
  EXPECT_TRUE(y.value["e"].is_string());  // quoted stays a string
  EXPECT_TRUE(y.value["f"].is_null());
  EXPECT_EQ(y.value["g"].size(), 2u);
}

TEST(ConfigYaml, RecordsLineAndColumnOfEveryKey) {
  auto y = parse_yaml("run:\n  end_time: 1\ncomponents:\n  gas:\n    points: [[1, 2], [3, 4]]\n", "p.yaml");
  EXPECT_EQ(y.marks.find("run.end_time").str(), "p.yaml:2:3");
  EXPECT_EQ(y.marks.find("components.gas.points").str(), "p.yaml:5:5");
  EXPECT_EQ(y.marks.find("components.gas.points[1]").line, 5);
  EXPECT_EQ(y.marks.find("components.gas.points[1]").column, 22);
}

TEST(ConfigYaml, DuplicateKeyIsAnErrorWithBothLines) {
  const auto msg = error_of([] { parse_yaml("run:\n  end_time: 1\n  end_time: 2\n", "dup.yaml"); });
  EXPECT_NE(msg.find("dup.yaml:3:3: run.end_time: duplicate key 'end_time' (first given at dup.yaml:2:3)"),
            std::string::npos)
      << msg;
}

TEST(ConfigYaml, AllDuplicatesReportedInOnePass) {
  const auto msg = error_of([] { parse_yaml("a: 1\na: 2\nb:\n  c: 1\n  c: {x: 1}\n", "d.yaml"); });
  EXPECT_NE(msg.find("d.yaml:2:1: a: duplicate key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("d.yaml:5:3: b.c: duplicate key"), std::string::npos) << msg;
}

TEST(ConfigYaml, SyntaxErrorNamesLine) {
  const auto msg = error_of([] { parse_yaml("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("invalid YAML"), std::string::npos) << msg;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vb_cfg_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::filesystem::path dir_;
};

using ConfigExtend = TempDir;

TEST_F(ConfigExtend, ChildOverridesSceneAndKeepsOrigins) {
  const auto scene = write("scene.yaml", "run:\n  end_time: 1.0\ncomponents:\n  a: {type: x, dt: 1}\n  b: {type: y}\n");
  const auto method = write("method.yaml", "extend: scene.yaml\nrun:\n  end_time: 2.0\ncomponents:\n  b: ~\n  c: {type: z}\n");
  auto p = resolve_pipeline(method);
  EXPECT_DOUBLE_EQ(p.value["run"]["end_time"].get<double>(), 2.0);
  EXPECT_EQ(p.value["components"]["a"]["dt"], 1);
  EXPECT_FALSE(p.value["components"].contains("b"));  // null deletes
  EXPECT_TRUE(p.value["components"].contains("c"));
  EXPECT_EQ(p.marks.find("components.a.dt").file, scene);
  EXPECT_EQ(p.marks.find("run.end_time").file, method);
  EXPECT_EQ(p.files.size(), 2u);
}

// A null deletes the key from every file merged before it, also when the null sits in a file
// that is itself extended and whose own bases define the same component: here the fragment
// extends a base that defines `d`, and its null must remove the `file` that the scene (merged
// before the fragment) gave `d`. Before the deletions were kept through the chain, the null was
// spent on the fragment's own base and the scene's key survived.
TEST_F(ConfigExtend, NullInAnExtendedFragmentDeletesFromEarlierFiles) {
  write("scene.yaml", "components:\n  d: {type: packed, file: layer.h5, material: glass}\n  e: {type: y}\n");
  write("base.yaml", "components:\n  d: {type: porous, material: ~}\n");
  write("fragment.yaml", "extend: base.yaml\ncomponents:\n  d: {file: ~, voidage: 0.4}\n  e: ~\n");
  const auto main = write("main.yaml", "extend: [scene.yaml, fragment.yaml]\n");
  const auto p = resolve_pipeline(main);
  const auto& d = p.value["components"]["d"];
  EXPECT_EQ(d["type"], "porous");
  EXPECT_FALSE(d.contains("file")) << d.dump();
  EXPECT_FALSE(d.contains("material")) << d.dump();
  EXPECT_EQ(d["voidage"], 0.4);
  EXPECT_FALSE(p.value["components"].contains("e"));
  // No deletion marker is left in the resolved pipeline.
  EXPECT_EQ(p.value.dump().find("null"), std::string::npos) << p.value.dump();
}

TEST_F(ConfigExtend, SetOverridesAnyKeyAndIsLocated) {
  const auto f = write("p.yaml", "run:\n  end_time: 1.0\ncomponents:\n  a: {type: x, pts: [1, 2]}\n");
  auto p = resolve_pipeline(f, {"run.end_time=3e-3", "components.a.pts[1]=7", "components.a.new.deep=[1,2]"});
  EXPECT_DOUBLE_EQ(p.value["run"]["end_time"].get<double>(), 3e-3);
  EXPECT_EQ(p.value["components"]["a"]["pts"][1], 7);
  EXPECT_EQ(p.value["components"]["a"]["new"]["deep"].size(), 2u);
  EXPECT_NE(p.marks.find("run.end_time").str().find("--set run.end_time=3e-3"), std::string::npos);
}

TEST_F(ConfigExtend, MissingBaseAndCycleAreErrors) {
  const auto f = write("p.yaml", "extend: nothere.yaml\nrun: {end_time: 1}\n");
  EXPECT_NE(error_of([&] { resolve_pipeline(f); }).find("p.yaml:1:1: extend: file"), std::string::npos);
  write("a.yaml", "extend: b.yaml\n");
  const auto b = write("b.yaml", "extend: a.yaml\n");
  EXPECT_NE(error_of([&] { resolve_pipeline(b); }).find("cycle"), std::string::npos);
}

TEST(ConfigYamlOut, ResolvedPipelineReadsBackIdentically) {
  auto p = resolve_pipeline_text("run: {end_time: 1.0, name: '1e3'}\ncomponents:\n  a: {type: x, v: [1, 2.5], b: true}\n", "t");
  const std::string text = to_yaml(p.value);
  auto again = parse_yaml(text, "again");
  EXPECT_EQ(again.value, p.value) << text;
}

}  // namespace
}  // namespace vb
