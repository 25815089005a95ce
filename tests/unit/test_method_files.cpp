// The six paper method pipelines differ only in the components they select and their settings
// (issue 5): resolve each (extend chain, schema defaults filled in), diff the whole tree against
// the scene they extend, and check that the run and scene parts are untouched apart from
// run.output_dir and that the component keys that differ are exactly those of the paper's
// Tables 2 and 3 (gravity, distributor motion, plate, side walls, inlet).
#include <gtest/gtest.h>

#include <set>

#include "framework/config/pipeline_file.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace {

nlohmann::json resolved(const std::string& file) {
  ResolvedPipeline p = resolve_pipeline(std::string(VIBROBED_SOURCE_DIR) + "/pipelines/paper/" + file);
  validate_pipeline(p);  // defaults in, so a value set to its default is no difference
  return p.value;
}

// Paths (--set style) at which a and b differ: a leaf that differs, or a key only one side has.
void diff(const nlohmann::json& a, const nlohmann::json& b, const std::string& path, std::set<std::string>& out) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key())) out.insert(SourceMap::join(path, it.key()));
      else diff(it.value(), b[it.key()], SourceMap::join(path, it.key()), out);
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) out.insert(SourceMap::join(path, it.key()));
    return;
  }
  if (a != b) out.insert(path);
}

// "components.box.side_motion" -> "box.side_motion"; a whole component -> its name.
std::set<std::string> component_keys(const std::set<std::string>& paths) {
  std::set<std::string> out;
  for (const auto& p : paths)
    if (p.rfind("components.", 0) == 0) {
      const std::string rest = p.substr(11);
      const auto dot = rest.find('.');
      out.insert(dot == std::string::npos ? rest : rest.substr(0, rest.find('.', dot + 1)));
    }
  return out;
}

std::set<std::string> other_keys(const std::set<std::string>& paths) {
  std::set<std::string> out;
  for (const auto& p : paths)
    if (p.rfind("components.", 0) != 0) out.insert(p);
  return out;
}

using Keys = std::set<std::string>;
// Tables 2-3 as the component keys each method changes in the scene:
const Keys kMovingFrameGravity = {"gravity.type", "gravity.shaker", "shaker.phase"};  // g - delta''; phase pi: the paper's formula
const Keys kDistributorMoves = {"distributor.motion"};
const Keys kPlateMoves = {"plate.motion"};
const Keys kNoPlate = {"plate", "dem.walls", "dem.separating_wall"};  // the plate and the DEM's use of it
// The side walls slide for the particles only: the case files keep the gas walls still
// (bc_vw_g = 0 in Method 4/vibbubbling.mfx; docs/CASE.md). pipelines/methods/gas_walls_slide.yaml
// is the named variant that moves them for the gas too.
const Keys kSideWallsSlide = {"box.side_motion"};
const Keys kInletFollowsShaker = {"inlet.shaker_velocity_factor"};     // U -/+ delta'(t)

Keys join(std::initializer_list<Keys> parts) {
  Keys out;
  for (const auto& k : parts) out.insert(k.begin(), k.end());
  return out;
}

TEST(PaperMethodFiles, DifferOnlyInTheComponentsOfTables2And3) {
  const nlohmann::json scene = resolved("scene.yaml");
  const std::map<std::string, Keys> expected = {
      {"method1", join({kMovingFrameGravity, kInletFollowsShaker})},
      {"method1o", kMovingFrameGravity},  // inlet constant: U
      {"method2", join({kDistributorMoves, kNoPlate})},
      {"method3", join({kDistributorMoves, kPlateMoves})},
      {"method4", join({kDistributorMoves, kPlateMoves, kSideWallsSlide})},
      {"method4o", join({kDistributorMoves, kPlateMoves, kSideWallsSlide, kInletFollowsShaker})},
  };
  std::map<std::string, nlohmann::json> trees;
  for (const auto& [method, keys] : expected) {
    SCOPED_TRACE(method);
    trees[method] = resolved(method + ".yaml");
    std::set<std::string> d;
    diff(scene, trees[method], "", d);
    EXPECT_EQ(other_keys(d), Keys{"run.output_dir"});
    EXPECT_EQ(component_keys(d), keys);
    EXPECT_EQ(trees[method]["run"]["output_dir"], "results/paper_" + method);
  }
  // Pairwise, too: Method 4 is Method 3 plus the side walls; 4o is 4 plus the inlet; 1o is 1
  // without the inlet (the inlet factor of 1o is the default 0, of 1 it is -1).
  auto between = [&](const std::string& a, const std::string& b) {
    std::set<std::string> d;
    diff(trees[a], trees[b], "", d);
    d.erase("run.output_dir");
    return component_keys(d);
  };
  EXPECT_EQ(between("method3", "method4"), kSideWallsSlide);
  EXPECT_EQ(between("method4", "method4o"), kInletFollowsShaker);
  EXPECT_EQ(between("method1", "method1o"), kInletFollowsShaker);
  EXPECT_EQ(between("method2", "method3"), join({kNoPlate}));
  EXPECT_EQ(trees["method1"]["components"]["inlet"]["shaker_velocity_factor"], -1.0);
  EXPECT_EQ(trees["method4o"]["components"]["inlet"]["shaker_velocity_factor"], 1.0);
}

}  // namespace
}  // namespace vb
