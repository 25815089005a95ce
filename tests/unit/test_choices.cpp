// Enumerated settings: every choice table the code registers (framework/config/choices.hpp)
// lists exactly the values its schema's `enum` allows, every string `enum` of a component schema
// is decoded through a table, and a value outside a table is an error with file:line:col, the
// key and the known values (the schema is bypassed to reach the component's own decoding).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "framework/config/choices.hpp"
#include "framework/config/pipeline_file.hpp"
#include "framework/config/schema_validation.hpp"
#include "framework/core/component.hpp"
#include "test_support.hpp"

namespace vb {
namespace {

using nlohmann::json;

// String enums of component schemas that are not decoded into a choice of the code:
// {component type, key path} -> why. None at present.
const std::map<std::pair<std::string, std::string>, std::string> kNotDecoded = {};

// The keys without defaults each component needs before it reaches its choices; a table of a
// component not listed here fails the located-error test and asks for an entry.
const std::map<std::string, json> kRequired = {
    {"coupling/cfd_dem", json{{"dt", 0.001}}},
    {"distributor/porous", json{{"dt", 0.001}, {"z_range", {0.01, 0.02}}, {"voidage", 0.45}, {"diameter", 5e-4}}},
    {"gas/vans", json{{"dt", 0.001}, {"inlet", "inlet"},
                      {"grid", {{"lo", {0.0, 0.0, 0.0}}, {"hi", {1.0, 1.0, 1.0}}, {"cells", {2, 2, 2}}}}}},
    {"particles/dem", json{{"dt", 1e-5}, {"groups", {"bed"}}, {"walls", json::array()},
                           {"domain", {{"lo", {0.0, 0.0, 0.0}}, {"hi", {1.0, 1.0, 1.0}}}},
                           {"materials", {{"glass", {{"youngs_modulus", 1e6}, {"poisson_ratio", 0.22}}}}}}},
    {"probe/packing_writer", json{{"file", "bed.csv"}, {"every", 1.0}}},
    {"probe/particle_snapshot", json{{"every", 1.0}}},
    {"probe/scalar_series", json{{"every", 1.0}, {"quantities", {{"q", {{"particles", "particles"}, {"reduce", "count"}}}}}}},
    {"test/fault_injector", json{{"dt", 0.001}, {"at", 0.0}}},
    {"test/node", json::object()},
};

// Keys a value of a choice needs beside it, merged into the mapping that holds the choice:
// {component type, key path, value ("*": every value)} -> keys.
const std::map<std::tuple<std::string, std::string, std::string>, json> kAlongside = {
    {{"probe/scalar_series", "quantities.*.reduce", "centre_of_mass"}, json{{"component", "z"}}},
    {{"probe/scalar_series", "quantities.*.reduce", "mean_velocity"}, json{{"component", "z"}}},
    {{"probe/scalar_series", "quantities.*.reduce", "height_percentile"}, json{{"percentile", 50.0}}},
    {{"probe/scalar_series", "quantities.*.component", "*"}, json{{"reduce", "centre_of_mass"}}},
    // The gas split over ranks solves the pressure with hypre's PFMG (multigrid split is refused).
    {{"gas/vans", "solver.decomposition", "z_slabs"}, json{{"pressure_solver", "pfmg"}}},
    {{"gas/vans", "solver.decomposition", "x_slabs"}, json{{"pressure_solver", "pfmg"}}},
    {{"gas/vans", "solver.decomposition", "boxes"}, json{{"pressure_solver", "pfmg"}}},
};

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> out(1);
  for (char c : path) {
    if (c == '.') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

// The sub-schema at a key path in the tables' notation ("solver.convection", "x[].y", "*.z").
const json* schema_at(const json& schema, const std::string& path) {
  const json* node = &schema;
  for (const auto& seg : split(path)) {
    const auto cut = seg.find('[');
    const std::string name = seg.substr(0, cut);
    if (name == "*") {
      if (!node->contains("additionalProperties") || !(*node)["additionalProperties"].is_object()) return nullptr;
      node = &(*node)["additionalProperties"];
    } else {
      if (!node->contains("properties") || !(*node)["properties"].contains(name)) return nullptr;
      node = &(*node)["properties"][name];
    }
    for (std::size_t i = cut; i != std::string::npos && i < seg.size(); i += 2) {
      if (seg.compare(i, 2, "[]") != 0 || !node->contains("items")) return nullptr;
      node = &(*node)["items"];
    }
  }
  return node;
}

// Every `enum` of strings in `schema`, by key path in the tables' notation.
void string_enums(const json& schema, const std::string& path, std::map<std::string, std::set<std::string>>& out) {
  if (!schema.is_object()) return;
  if (schema.contains("enum") && schema["enum"].is_array()) {
    bool strings = !schema["enum"].empty();
    for (const auto& v : schema["enum"]) strings = strings && v.is_string();
    if (strings) out[path] = schema["enum"].get<std::set<std::string>>();
  }
  if (schema.contains("properties"))
    for (const auto& [key, sub] : schema["properties"].items()) string_enums(sub, SourceMap::join(path, key), out);
  if (schema.contains("additionalProperties")) string_enums(schema["additionalProperties"], SourceMap::join(path, "*"), out);
  if (schema.contains("items")) string_enums(schema["items"], path + "[]", out);
  for (const char* k : {"oneOf", "anyOf", "allOf"})
    if (schema.contains(k))
      for (const auto& sub : schema[k]) string_enums(sub, path, out);
}

std::string describe(const std::set<std::string>& s) {
  return quoted_list(std::vector<std::string>(s.begin(), s.end()));
}

TEST(Choices, EveryTableMatchesItsSchemaEnum) {
  ASSERT_FALSE(ChoiceRegistry::instance().tables().empty());
  for (const auto& t : ChoiceRegistry::instance().tables()) {
    const ComponentInfo* info = ComponentRegistry::instance().find(t.component);
    ASSERT_NE(info, nullptr) << "choice table of unknown component type '" << t.component << "'";
    const json& schema = load_schema(info->schema);
    const std::set<std::string> code(t.names.begin(), t.names.end());
    for (const auto& key : t.keys) {
      const json* node = schema_at(schema, key);
      ASSERT_NE(node, nullptr) << t.component << ": no key '" << key << "' in " << info->schema;
      ASSERT_TRUE(node->contains("enum")) << t.component << ": key '" << key << "' has no enum in " << info->schema;
      const auto allowed = (*node)["enum"].get<std::set<std::string>>();
      std::set<std::string> only_schema, only_code;
      for (const auto& v : allowed)
        if (!code.count(v)) only_schema.insert(v);
      for (const auto& v : code)
        if (!allowed.count(v)) only_code.insert(v);
      EXPECT_TRUE(only_schema.empty()) << t.component << " " << key << ": the schema allows " << describe(only_schema)
                                       << ", which the code's table does not know";
      EXPECT_TRUE(only_code.empty()) << t.component << " " << key << ": the code's table has " << describe(only_code)
                                     << ", which the schema does not allow";
    }
  }
}

TEST(Choices, EverySchemaEnumHasATable) {
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& type : ComponentRegistry::instance().types()) {
    std::map<std::string, std::set<std::string>> enums;
    string_enums(load_schema(ComponentRegistry::instance().find(type)->schema), "", enums);
    for (const auto& [path, values] : enums) {
      seen.insert({type, path});
      if (kNotDecoded.count({type, path})) continue;
      EXPECT_NE(ChoiceRegistry::instance().find(type, path), nullptr)
          << type << ": the schema enum at '" << path << "' (" << describe(values)
          << ") is decoded through no choice table; decode it with ConfigView::choice or list it in kNotDecoded";
    }
  }
  for (const auto& [key, why] : kNotDecoded)
    EXPECT_TRUE(seen.count(key)) << "kNotDecoded lists " << key.first << " " << key.second << ", which is no schema enum";
}

// The component `type` built from its required keys, with `key` set to `value` in the pipeline
// text (a "*" segment is the first key kRequired gives that mapping); schema defaults are filled
// in but the schema is not checked. `path` receives the full key path of the value.
void build_with(const std::string& type, const std::string& key, const std::string& value, ResolvedPipeline& p,
                std::string& path) {
  json spec = kRequired.at(type);
  spec["type"] = type;
  json* node = &spec;
  path = "components.c";
  const auto segs = split(key);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    std::string seg = segs[i];
    if (seg == "*") {
      if (!node->is_object() || node->empty()) throw std::logic_error("kRequired of " + type + " gives no entry for " + key);
      seg = node->begin().key();
    }
    if (i + 1 == segs.size()) {
      for (const std::string& v : {value, std::string("*")})
        if (auto it = kAlongside.find({type, key, v}); it != kAlongside.end()) node->merge_patch(it->second);
    }
    node = &(*node)[seg];
    path += "." + seg;
  }
  *node = value;
  p = resolve_pipeline_text(to_yaml(json{{"components", {{"c", spec}}}}), "choices.yaml");
  json& built = p.value["components"]["c"];
  apply_defaults(built, load_schema(ComponentRegistry::instance().find(type)->schema));
  const ConfigView cfg(built, "components.c", p.marks);
  ComponentRegistry::instance().create(type, "c", cfg);
}

TEST(Choices, EveryKnownValueIsAcceptedAndAnUnknownOneIsALocatedError) {
  for (const auto& t : ChoiceRegistry::instance().tables()) {
    ASSERT_TRUE(kRequired.count(t.component)) << "add the required keys of '" << t.component << "' to kRequired";
    for (const auto& key : t.keys) {
      ASSERT_EQ(key.find('['), std::string::npos) << "extend build_with to lists for " << key;
      for (const auto& name : t.names) {
        ResolvedPipeline p;
        std::string path;
        EXPECT_EQ(test_support::error_of([&] { build_with(t.component, key, name, p, path); }), "<no error>")
            << t.component << " " << key << ": " << name;
      }
      ResolvedPipeline p;
      std::string path;
      const std::string error = test_support::error_of([&] { build_with(t.component, key, "not_a_choice", p, path); });
      ASSERT_TRUE(p.marks.entries().count(path)) << path;
      const SourceLocation at = p.marks.find(path);
      EXPECT_EQ(at.file, "choices.yaml");
      EXPECT_GT(at.line, 0);
      EXPECT_EQ(error, at.str() + ": " + path + ": unknown value \"not_a_choice\"; the values this build knows: " +
                           quoted_list(t.names))
          << t.component;
    }
  }
}

TEST(Choices, KeyPathsMatchTheirLastSegments) {
  EXPECT_TRUE(choice_key_matches("components.c.drag_law", "drag_law"));
  EXPECT_TRUE(choice_key_matches("drag_law", "drag_law"));
  EXPECT_TRUE(choice_key_matches("components.c.solver.convection", "solver.convection"));
  EXPECT_FALSE(choice_key_matches("components.c.convection", "solver.convection"));
  EXPECT_FALSE(choice_key_matches("components.c.x_drag_law", "drag_law"));
  EXPECT_TRUE(choice_key_matches("components.c.walls[2].kind", "walls[].kind"));
  EXPECT_FALSE(choice_key_matches("components.c.walls.kind", "walls[].kind"));
  EXPECT_TRUE(choice_key_matches("components.c.quantities.mass.kind", "quantities.*.kind"));
}

}  // namespace
}  // namespace vb
