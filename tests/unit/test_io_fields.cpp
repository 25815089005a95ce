// Field snapshots: owned-cell HDF5 layout and the XDMF index ParaView reads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "framework/core/errors.hpp"
#include "test_support.hpp"
#include "framework/io/field_snapshot.hpp"
#include "framework/io/h5.hpp"

namespace fs = std::filesystem;
using namespace vb::io;
using vb::GridField;
using vb::GridSpec;

namespace {

using vb::test_support::TempDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string error_of(const std::function<void()>& f) { return vb::test_support::error_of<vb::RunError>(f); }

// Enough of XML to catch what a hand-written generator gets wrong: unbalanced or misnested
// elements, unquoted attributes, stray '<' or '&' in text. Returns "" when well-formed.
std::string xml_problem(const std::string& x) {
  std::vector<std::string> open;
  std::size_t i = 0;
  bool seen_root = false;
  while (i < x.size()) {
    if (x[i] != '<') {
      if (x[i] == '&' && x.find(';', i) > x.find_first_of(" <&", i + 1)) return "bare '&'";
      if (open.empty() && !std::isspace(static_cast<unsigned char>(x[i])))
        return "text outside the root element";
      ++i;
      continue;
    }
    const std::size_t end = x.find('>', i);
    if (end == std::string::npos) return "unterminated tag";
    const std::string tag = x.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.front() == '?' || tag.front() == '!') continue;  // declaration, DOCTYPE
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return "misnested </" + tag.substr(1) + ">";
      open.pop_back();
      continue;
    }
    const bool self_closing = tag.back() == '/';
    const std::string body = self_closing ? tag.substr(0, tag.size() - 1) : tag;
    const std::string name = body.substr(0, body.find_first_of(" \n\t"));
    // Attributes: name="value" pairs only.
    std::size_t p = name.size();
    while (p < body.size()) {
      while (p < body.size() && std::isspace(static_cast<unsigned char>(body[p]))) ++p;
      if (p == body.size()) break;
      const std::size_t eq = body.find('=', p);
      if (eq == std::string::npos || eq + 1 >= body.size() || body[eq + 1] != '"')
        return "unquoted attribute in <" + name + ">";
      const std::size_t close = body.find('"', eq + 2);
      if (close == std::string::npos) return "unterminated attribute in <" + name + ">";
      if (body.substr(eq + 2, close - eq - 2).find('<') != std::string::npos)
        return "'<' in attribute";
      p = close + 1;
    }
    if (open.empty() && seen_root) return "second root element <" + name + ">";
    seen_root = true;
    if (!self_closing) open.push_back(name);
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

GridSpec small_grid() {
  GridSpec g;
  g.origin = {1.0, 2.0, 3.0};
  g.spacing = {0.5, 0.25, 0.125};
  g.cells = {4, 3, 2};
  g.halo = 2;
  return g;
}

// Owned cells hold a code for their position; halo cells hold a value that must never appear.
GridField scalar_field(const GridSpec& g, double offset = 0) {
  GridField f;
  f.allocate(g, 1, -999.0);
  f.units = "Pa";
  for (int k = 0; k < g.cells[2]; ++k)
    for (int j = 0; j < g.cells[1]; ++j)
      for (int i = 0; i < g.cells[0]; ++i) f(i, j, k) = offset + 100 * k + 10 * j + i;
  return f;
}

GridField vector_field(const GridSpec& g) {
  GridField f;
  f.allocate(g, 3, -999.0);
  f.units = "m/s";
  for (int k = 0; k < g.cells[2]; ++k)
    for (int j = 0; j < g.cells[1]; ++j)
      for (int i = 0; i < g.cells[0]; ++i)
        for (int c = 0; c < 3; ++c) f(i, j, k, c) = 1000 * c + 100 * k + 10 * j + i;
  return f;
}

class IoFields : public ::testing::Test {
 protected:
  TempDir tmp;
};

TEST_F(IoFields, WritesOwnedCellsInZYXOrder) {
  const GridSpec g = small_grid();
  const GridField p = scalar_field(g), u = vector_field(g);
  FieldSnapshotWriter w(tmp.dir(), "fields");
  w.write(0.25, {{"pressure", &p}, {"velocity", &u}});

  H5File f = H5File::open_read(w.h5_path());
  Dims shape;
  const auto pv = read_double_dataset(f.id(), "/snapshot_000000/pressure", &shape);
  EXPECT_EQ(shape, (Dims{2, 3, 4}));  // (nz, ny, nx)
  const auto uv = read_double_dataset(f.id(), "/snapshot_000000/velocity", &shape);
  EXPECT_EQ(shape, (Dims{2, 3, 4, 3}));
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        const std::size_t cell = (std::size_t(k) * 3 + j) * 4 + i;
        EXPECT_EQ(pv[cell], 100 * k + 10 * j + i);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(uv[cell * 3 + c], 1000 * c + 100 * k + 10 * j + i);
      }
  EXPECT_EQ(std::count(pv.begin(), pv.end(), -999.0), 0);  // no halo cells

  H5Group s = open_group(f.id(), "/snapshot_000000");
  EXPECT_EQ(read_double_attribute(s.id(), "time"), 0.25);
  H5Dataset ds = open_dataset(f.id(), "/snapshot_000000/velocity");
  EXPECT_EQ(read_string_attribute(ds.id(), "units"), "m/s");
}

TEST_F(IoFields, XdmfIsWellFormedAndIndexesEverySnapshot) {
  const GridSpec g = small_grid();
  GridField p = scalar_field(g), u = vector_field(g);
  FieldSnapshotWriter w(tmp.dir(), "fields");
  w.write(0.0, {{"pressure", &p}, {"velocity", &u}});
  const std::string first = slurp(w.xmf_path());
  EXPECT_EQ(xml_problem(first), "") << first;
  EXPECT_FALSE(contains(first, "snapshot_000001"));

  p = scalar_field(g, 1.0);
  w.write(0.1, {{"pressure", &p}, {"velocity", &u}});
  EXPECT_EQ(w.count(), 2u);
  const std::string x = slurp(w.xmf_path());
  EXPECT_EQ(xml_problem(x), "") << x;
  EXPECT_TRUE(contains(x, "<Xdmf Version=\"3.0\"")) << x;
  EXPECT_TRUE(contains(x, "CollectionType=\"Temporal\"")) << x;
  EXPECT_TRUE(contains(x, "<Time Value=\"0\"/>")) << x;
  EXPECT_TRUE(contains(x, "<Time Value=\"0.1\"/>")) << x;
  // Node counts, origin and spacing slowest axis first: z y x.
  EXPECT_TRUE(contains(x, "TopologyType=\"3DCoRectMesh\" Dimensions=\"3 4 5\"")) << x;
  EXPECT_TRUE(contains(x, ">3 2 1</DataItem>")) << x;
  EXPECT_TRUE(contains(x, ">0.125 0.25 0.5</DataItem>")) << x;
  EXPECT_TRUE(contains(x, "Center=\"Cell\"")) << x;
  EXPECT_TRUE(contains(x, "AttributeType=\"Vector\"")) << x;
  EXPECT_TRUE(contains(x, "Dimensions=\"2 3 4 3\"")) << x;
  // Relative paths, so the output directory can be moved or copied.
  EXPECT_TRUE(contains(x, ">fields.h5:/snapshot_000000/pressure</DataItem>")) << x;
  EXPECT_TRUE(contains(x, ">fields.h5:/snapshot_000001/velocity</DataItem>")) << x;
  EXPECT_FALSE(fs::exists(w.xmf_path() + ".tmp"));

  // Every path the index names exists in the .h5.
  H5File f = H5File::open_read(w.h5_path());
  for (const char* path : {"/snapshot_000000/pressure", "/snapshot_000000/velocity",
                           "/snapshot_000001/pressure", "/snapshot_000001/velocity"})
    EXPECT_TRUE(link_exists(f.id(), path)) << path;
  EXPECT_EQ(read_double_dataset(f.id(), "/snapshot_000001/pressure")[0], 1.0);
}

TEST_F(IoFields, NamesAreEscapedInXml) {
  const GridSpec g = small_grid();
  const GridField p = scalar_field(g);
  FieldSnapshotWriter w(tmp.dir(), "fields");
  w.write(1.0, {{"p<&>\"", &p}});
  const std::string x = slurp(w.xmf_path());
  EXPECT_EQ(xml_problem(x), "") << x;
  EXPECT_TRUE(contains(x, "Name=\"p&lt;&amp;&gt;&quot;\"")) << x;
}

TEST_F(IoFields, ModesCreateOverwriteAppend) {
  const GridSpec g = small_grid();
  const GridField p = scalar_field(g);
  {
    FieldSnapshotWriter w(tmp.dir(), "out");
    w.write(0.0, {{"p", &p}});
    w.write(1.0, {{"p", &p}});
  }
  EXPECT_NE(error_of([&] { FieldSnapshotWriter again(tmp.dir(), "out"); }).find("already exists"),
            std::string::npos);
  {
    // Restart: numbering continues and the index keeps the earlier snapshots.
    FieldSnapshotWriter w(tmp.dir(), "out", FieldSnapshotWriter::Mode::append);
    EXPECT_EQ(w.count(), 2u);
    w.write(2.0, {{"p", &p}});
    const std::string x = slurp(w.xmf_path());
    EXPECT_EQ(xml_problem(x), "") << x;
    EXPECT_TRUE(contains(x, "<Time Value=\"1\"/>")) << x;
    EXPECT_TRUE(contains(x, "out.h5:/snapshot_000002/p")) << x;
    EXPECT_TRUE(contains(x, "<Information Name=\"units\" Value=\"Pa\"/>")) << x;
  }
  FieldSnapshotWriter w(tmp.dir(), "out", FieldSnapshotWriter::Mode::overwrite);
  EXPECT_EQ(w.count(), 0u);
  EXPECT_FALSE(fs::exists(w.xmf_path()));  // the old index pointed into the replaced file
  H5File f = H5File::open_read(w.h5_path());
  EXPECT_FALSE(link_exists(f.id(), "/snapshot_000000"));
}

// A run that died after its last checkpoint (t = 1) had written snapshots at t = 1.5 and 2; the
// resumed run writes them again, so appending from t = 1 drops them first: no time twice.
TEST_F(IoFields, AppendDropsSnapshotsAfterTheRestartTime) {
  const GridSpec g = small_grid();
  const GridField p = scalar_field(g);
  {
    FieldSnapshotWriter w(tmp.dir(), "out");
    for (double t : {0.0, 0.5, 1.0, 1.5, 2.0}) w.write(t, {{"p", &p}});
  }
  FieldSnapshotWriter w(tmp.dir(), "out", FieldSnapshotWriter::Mode::append, 1.0);
  EXPECT_EQ(w.count(), 3u);
  w.write(1.5, {{"p", &p}});
  const std::string x = slurp(w.xmf_path());
  EXPECT_EQ(xml_problem(x), "") << x;
  std::size_t times = 0;
  for (std::size_t at = x.find("<Time Value=\"1.5\"/>"); at != std::string::npos; at = x.find("<Time Value=\"1.5\"/>", at + 1)) ++times;
  EXPECT_EQ(times, 1u) << x;
  EXPECT_FALSE(contains(x, "<Time Value=\"2\"/>")) << x;
  H5File f = H5File::open_read(w.h5_path());
  EXPECT_TRUE(link_exists(f.id(), "/snapshot_000003"));   // the new t = 1.5
  EXPECT_FALSE(link_exists(f.id(), "/snapshot_000004"));  // the old t = 2 is gone
}

TEST_F(IoFields, RejectsInconsistentInput) {
  const GridSpec g = small_grid();
  GridSpec other = g;
  other.cells = {2, 2, 2};
  const GridField p = scalar_field(g), q = scalar_field(other);
  FieldSnapshotWriter w(tmp.dir(), "fields");
  EXPECT_NE(error_of([&] { w.write(0, {{"p", &p}, {"q", &q}}); }).find("different grid"),
            std::string::npos);
  EXPECT_NE(error_of([&] { w.write(0, {{"p", &p}, {"p", &p}}); }).find("twice"), std::string::npos);
  EXPECT_NE(error_of([&] { w.write(0, {}); }).find("no fields"), std::string::npos);
  GridField unallocated;
  unallocated.grid = g;
  EXPECT_NE(error_of([&] { w.write(0, {{"u", &unallocated}}); }).find("not allocated"),
            std::string::npos);
  EXPECT_EQ(w.count(), 0u);
  EXPECT_FALSE(fs::exists(w.xmf_path()));
}

}  // namespace
