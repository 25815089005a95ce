// What a component sees must not depend on what the components are called or on the order they
// are declared in (README "How the scheduler steps components"). Each case runs a pipeline through
// the real `vibrobed run`, then the same pipeline with every component renamed so that their
// alphabetical order is reversed and declared in reversed order, and requires every dataset of
// every HDF5 output (probes.h5, field snapshots) to be bitwise identical, names mapped back.
//
// The test-node graph is one the old rule ("a lagged edge is dropped from the graph, ties are
// broken by name") got wrong: a gas and a DEM lagged on each other, where the gas then saw the DEM
// either after all of its sub-steps or after all but one, depending on which name sorted first.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "framework/config/pipeline_file.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The renaming: component i of n (in name order) becomes "c<n-1-i>_<name>", which reverses the
// name order. Any string that is a component's name, or starts with "<name>." (data a component
// names after itself: gas.pressure, shaker.velocity), is renamed with it.
struct Renaming {
  std::map<std::string, std::string> to_new;
  std::string apply(const std::string& s) const {
    for (const auto& [from, to] : to_new) {
      if (s == from) return to;
      if (s.rfind(from + ".", 0) == 0) return to + s.substr(from.size());
    }
    return s;
  }
  std::string undo_path(const std::string& path) const {  // "/c03_laws/c01_shaker.velocity" -> "/laws/shaker.velocity"
    std::string out;
    std::size_t start = 1;
    while (start <= path.size()) {
      const std::size_t end = std::min(path.find('/', start), path.size());
      std::string seg = path.substr(start, end - start);
      for (const auto& [from, to] : to_new) {
        if (seg == to) seg = from;
        else if (seg.rfind(to + ".", 0) == 0) seg = from + seg.substr(to.size());
      }
      out += "/" + seg;
      start = end + 1;
    }
    return out;
  }
};

nlohmann::json rename_values(const nlohmann::json& v, const Renaming& r) {
  if (v.is_string()) return r.apply(v.get<std::string>());
  if (v.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(rename_values(x, r));
    return out;
  }
  if (v.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = v.begin(); it != v.end(); ++it) out[it.key()] = rename_values(it.value(), r);
    return out;
  }
  return v;
}

// Writes `pipeline` (resolved, paths absolute) renamed, with the components in reversed
// declaration order. JSON is YAML, and ordered_json keeps the order we write.
void write_renamed(const nlohmann::json& pipeline, const Renaming& r, const fs::path& file) {
  nlohmann::ordered_json out;
  for (auto it = pipeline.begin(); it != pipeline.end(); ++it)
    if (it.key() != "components") out[it.key()] = it.value();
  nlohmann::ordered_json comps = nlohmann::ordered_json::object();
  std::vector<std::string> names;
  for (auto it = pipeline["components"].begin(); it != pipeline["components"].end(); ++it) names.push_back(it.key());
  std::reverse(names.begin(), names.end());
  for (const auto& n : names) comps[r.apply(n)] = rename_values(pipeline["components"][n], r);
  out["components"] = comps;
  std::ofstream(file) << out.dump(1) << "\n";
}

struct Datasets {
  std::map<std::string, std::vector<double>> values;
};

herr_t collect(hid_t obj, const char* name, const H5O_info_t* info, void* data) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  const hid_t ds = H5Dopen2(obj, name, H5P_DEFAULT);
  const hid_t type = H5Dget_type(ds);
  if (H5Tget_class(type) == H5T_FLOAT) {
    const hid_t space = H5Dget_space(ds);
    std::vector<double> v(std::size_t(H5Sget_simple_extent_npoints(space)));
    if (!v.empty()) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    static_cast<Datasets*>(data)->values["/" + std::string(name)] = std::move(v);
    H5Sclose(space);
  }
  H5Tclose(type);
  H5Dclose(ds);
  return 0;
}

Datasets read_all(const fs::path& file) {
  Datasets d;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return d;
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, collect, &d, H5O_INFO_BASIC);
  H5Fclose(f);
  return d;
}

int run(const fs::path& pipeline, const fs::path& out, const std::vector<std::string>& sets) {
  std::string cmd = "OMP_NUM_THREADS=1 " + quoted(VIBROBED_BINARY) + " run " + quoted(pipeline.string()) + " -o " +
                    quoted(out.string()) + " --overwrite";
  for (const auto& s : sets) cmd += " --set " + quoted(s);
  cmd += " > " + quoted(out.string() + ".log") + " 2>&1";
  return std::system(cmd.c_str());
}

void expect_rename_invariant(const fs::path& pipeline, const std::vector<std::string>& sets, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_rename_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ResolvedPipeline resolved = resolve_pipeline(pipeline.string(), sets);
  validate_pipeline(resolved);  // defaults filled in, input files made absolute
  Renaming r;
  std::vector<std::string> names;
  for (auto it = resolved.value["components"].begin(); it != resolved.value["components"].end(); ++it) names.push_back(it.key());
  for (std::size_t i = 0; i < names.size(); ++i) {
    char prefix[16];
    std::snprintf(prefix, sizeof prefix, "c%02zu_", names.size() - 1 - i);
    r.to_new[names[i]] = prefix + names[i];
  }
  const fs::path renamed = dir / "renamed.yaml";
  write_renamed(resolved.value, r, renamed);
  ASSERT_EQ(run(pipeline, dir / "original", sets), 0) << "see " << (dir / "original.log");
  ASSERT_EQ(run(renamed, dir / "renamed", {}), 0) << "see " << (dir / "renamed.log");

  std::size_t compared = 0, values = 0;
  for (const auto& entry : fs::directory_iterator(dir / "original")) {
    if (entry.path().extension() != ".h5") continue;
    const Datasets a = read_all(entry.path());
    // A field snapshot's file is named after its component by default.
    const Datasets b = read_all(dir / "renamed" / (r.apply(entry.path().stem().string()) + ".h5"));
    std::map<std::string, const std::vector<double>*> b_by_original_name;
    for (const auto& [name, v] : b.values) b_by_original_name[r.undo_path(name)] = &v;
    EXPECT_EQ(a.values.size(), b.values.size()) << entry.path().filename();
    for (const auto& [name, v] : a.values) {
      auto it = b_by_original_name.find(name);
      ASSERT_NE(it, b_by_original_name.end()) << entry.path().filename() << name << " has no counterpart";
      ASSERT_EQ(v.size(), it->second->size()) << name;
      for (std::size_t k = 0; k < v.size(); ++k)
        ASSERT_EQ(std::memcmp(&v[k], &(*it->second)[k], sizeof(double)), 0)
            << tag << " " << entry.path().filename() << name << "[" << k << "]: " << v[k] << " vs " << (*it->second)[k];
      ++compared;
      values += v.size();
    }
  }
  EXPECT_GE(compared, 3u);
  std::printf("[ figures  ] %s: %zu components renamed and reversed, %zu datasets (%zu values) bitwise identical\n",
              tag.c_str(), names.size(), compared, values);
  fs::remove_all(dir);
}

const std::vector<std::string> kShortMini = {"run.end_time=0.003", "components.monitors.every=0.0005",
                                             "components.laws.every=0.0005", "components.frames.every=0.001",
                                             "components.frames.png=false", "components.fields.every=0.001",
                                             "run.checkpoint.every=-1"};

TEST(RenameInvariance, MiniMethod1) {
  expect_rename_invariant(fs::path(VIBROBED_SOURCE_DIR) / "pipelines/mini/method1.yaml", kShortMini, "method1");
}

TEST(RenameInvariance, MiniMethod4) {
  expect_rename_invariant(fs::path(VIBROBED_SOURCE_DIR) / "pipelines/mini/method4.yaml", kShortMini, "method4");
}

TEST(RenameInvariance, MutuallyLaggedTestNodes) {
  const fs::path file = fs::temp_directory_path() / ("vibrobed_lagged_graph_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << R"(run: {end_time: 3.0e-4}
components:
  gas: {type: test/node, dt: 1.0e-4, reads: [dem_out], writes: [gas_out], lagged: [dem_out]}
  dem: {type: test/node, dt: 1.0e-6, reads: [gas_out], writes: [dem_out], lagged: [gas_out]}
  probe: {type: probe/scalar_series, every: 1.0e-6, quantities: {dem: {data: dem_out, units: "1"}, gas: {data: gas_out, units: "1"}}}
)";
  expect_rename_invariant(file, {}, "test_nodes");
  fs::remove(file);
}

}  // namespace
}  // namespace vb
