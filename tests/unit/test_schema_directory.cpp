// Where the schemas are read from (framework/config/schema_validation.hpp): the environment
// variable, else the schemas installed beside the executable, else the source tree's. The
// expected paths are built here by hand from the layout `cmake --install` makes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "framework/config/schema_validation.hpp"
#include "test_support.hpp"

namespace vb {
namespace {

namespace fs = std::filesystem;
const std::string kRelative = "../share/vibrobed/schemas";
const std::string kBuiltIn = "/src/schemas";

TEST(SchemaDirectory, InstalledBesideTheExecutable) {
  test_support::TempDir tmp;
  const fs::path prefix = tmp.dir();
  fs::create_directories(prefix / "share/vibrobed/schemas");
  std::ofstream(prefix / "share/vibrobed/schemas/pipeline.json") << "{}";
  const std::string exe = (prefix / "bin/vibrobed").string();
  EXPECT_EQ(resolve_schema_directory(nullptr, exe, kRelative, kBuiltIn), (prefix / "share/vibrobed/schemas").string());
  // An empty variable counts as unset.
  EXPECT_EQ(resolve_schema_directory("", exe, kRelative, kBuiltIn), (prefix / "share/vibrobed/schemas").string());
  // The variable overrides the installed copy.
  EXPECT_EQ(resolve_schema_directory("/elsewhere", exe, kRelative, kBuiltIn), "/elsewhere");
}

TEST(SchemaDirectory, BuildTreeFallsBackToTheSourceSchemas) {
  test_support::TempDir tmp;
  const fs::path prefix = tmp.dir();
  // A share/vibrobed/schemas folder without pipeline.json is not a schema directory.
  fs::create_directories(prefix / "share/vibrobed/schemas");
  EXPECT_EQ(resolve_schema_directory(nullptr, (prefix / "bin/vibrobed").string(), kRelative, kBuiltIn), kBuiltIn);
  // Nothing at all beside the executable (a build tree), or an unknown executable path.
  EXPECT_EQ(resolve_schema_directory(nullptr, (prefix / "build/vibrobed").string(), kRelative, kBuiltIn), kBuiltIn);
  EXPECT_EQ(resolve_schema_directory(nullptr, "", kRelative, kBuiltIn), kBuiltIn);
}

// The running test binary is a build-tree binary: it reads the source tree's schemas (unless the
// environment says otherwise), which is what every other test relies on.
TEST(SchemaDirectory, TestBinaryUsesTheSourceTree) {
  if (std::getenv("VIBROBED_SCHEMA_DIR")) GTEST_SKIP() << "VIBROBED_SCHEMA_DIR is set";
  EXPECT_EQ(fs::path(schema_directory()), fs::path(VIBROBED_SOURCE_DIR) / "schemas");
}

}  // namespace
}  // namespace vb
