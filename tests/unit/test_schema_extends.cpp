// Schemas that extend another ("x-vibrobed-extends"): the base with the variant's own file
// applied as a JSON merge patch, so a variant holds only what differs from its base.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>

#include "framework/config/schema_validation.hpp"
#include "test_support.hpp"

namespace vb {
namespace {

using test_support::TempDir;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Every leaf of `j` that is not "x-vibrobed-extends" sits under a "description" key.
void expect_only_descriptions(const nlohmann::json& j, const std::string& path) {
  for (const auto& [key, value] : j.items()) {
    if (path.empty() && key == "x-vibrobed-extends") continue;
    if (value.is_object()) expect_only_descriptions(value, path + "/" + key);
    else EXPECT_EQ(key, "description") << path + "/" + key << " is not a description";
  }
}

TEST(SchemaExtends, DistributorIsTheGroupWithItsOwnDescriptions) {
  const nlohmann::json& base = load_schema("components/particles.group.json");
  const nlohmann::json& derived = load_schema("components/distributor.packed.json");
  EXPECT_FALSE(derived.contains("x-vibrobed-extends"));
  // Equal to the base but for descriptions that it overrides.
  const nlohmann::json diff = nlohmann::json::diff(base, derived);
  EXPECT_FALSE(diff.empty());
  for (const auto& op : diff) {
    EXPECT_EQ(op["op"], "replace") << op.dump();
    EXPECT_TRUE(ends_with(op["path"].get<std::string>(), "/description")) << op.dump();
  }
  EXPECT_EQ(derived["properties"]["motion"]["description"], "motion law the distributor follows (omit: fixed)");
  EXPECT_EQ(derived["properties"].size(), base["properties"].size());
  // The file itself holds nothing but those descriptions: no copy of the base.
  std::ifstream in(schema_directory() + "/components/distributor.packed.json");
  const nlohmann::json file = nlohmann::json::parse(in);
  EXPECT_EQ(file["x-vibrobed-extends"], "components/particles.group.json");
  expect_only_descriptions(file, "");
}

// A schema directory of its own (VIBROBED_SCHEMA_DIR) for the duration of a test.
class SchemaExtendsFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* old = std::getenv("VIBROBED_SCHEMA_DIR")) old_ = old, had_ = true;
    setenv("VIBROBED_SCHEMA_DIR", tmp.dir().c_str(), 1);
  }
  void TearDown() override {
    if (had_) setenv("VIBROBED_SCHEMA_DIR", old_.c_str(), 1);
    else unsetenv("VIBROBED_SCHEMA_DIR");
  }
  // Names are unique per test and process: load_schema caches by name.
  std::string write(const std::string& name, const std::string& text) {
    const std::string unique = std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" + name;
    std::ofstream(tmp.file(unique)) << text;
    return unique;
  }
  TempDir tmp;
  std::string old_;
  bool had_ = false;
};

TEST_F(SchemaExtendsFiles, MergePatchOverridesDeletesAddsAndChains) {
  const std::string base = write("base.json", R"({"type": "object", "required": ["a"], "properties": {
      "a": {"type": "number", "minimum": 0, "description": "a, m"},
      "b": {"type": "string", "description": "b"}}})");
  const std::string child = write("child.json", R"({"x-vibrobed-extends": ")" + base + R"(",
      "required": ["a", "c"], "properties": {"a": {"description": "a of the child, m"}, "b": null,
      "c": {"type": "integer"}}})");
  const std::string grandchild =
      write("grandchild.json", R"({"x-vibrobed-extends": ")" + child + R"(", "description": "the third"})");
  const nlohmann::json& c = load_schema(child);
  EXPECT_EQ(c, nlohmann::json::parse(R"({"type": "object", "required": ["a", "c"], "properties": {
      "a": {"type": "number", "minimum": 0, "description": "a of the child, m"}, "c": {"type": "integer"}}})"));
  nlohmann::json want = c;
  want["description"] = "the third";
  EXPECT_EQ(load_schema(grandchild), want);
  EXPECT_EQ(load_schema(base)["properties"].size(), 2u);  // the base is unchanged
}

TEST_F(SchemaExtendsFiles, CyclesAndBadBasesAreErrors) {
  const std::string a = ::testing::UnitTest::GetInstance()->current_test_info()->name() + std::string("_a.json");
  const std::string b = write("b.json", R"({"x-vibrobed-extends": ")" + a + R"("})");
  write("a.json", R"({"x-vibrobed-extends": ")" + b + R"("})");
  const std::string msg = test_support::error_of([&] { load_schema(a); });
  EXPECT_NE(msg.find("makes a cycle: " + a + " -> " + b + " -> " + a), std::string::npos) << msg;
  const std::string missing = write("missing.json", R"({"x-vibrobed-extends": "nowhere.json"})");
  EXPECT_NE(test_support::error_of([&] { load_schema(missing); }).find("nowhere.json not found"), std::string::npos);
  const std::string bad = write("bad.json", R"({"x-vibrobed-extends": 3})");
  EXPECT_NE(test_support::error_of([&] { load_schema(bad); }).find("must name a schema file"), std::string::npos);
}

}  // namespace
}  // namespace vb
