#include "framework/io/field_snapshot.hpp"

#include <hdf5.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/core/errors.hpp"
#include "framework/core/format.hpp"
#include "framework/io/h5.hpp"

namespace vb::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPrefix = "snapshot_";

std::string group_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%06zu", kPrefix, index);
  return buf;
}

// Shortest text that reads back to the same double, so the .xmf times match the .h5 exactly.
std::string num(double v) { return format_number(v); }

const char* attribute_type(int components) {
  switch (components) {
    case 1: return "Scalar";
    case 3: return "Vector";
    case 6: return "Tensor6";
    case 9: return "Tensor";
    default: return "Matrix";
  }
}

std::vector<double> xyz(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

bool same_grid(const GridSpec& a, const GridSpec& b) {
  return a.cells == b.cells && a.origin == b.origin && a.spacing == b.spacing;
}

// Owned cells only, in (k, j, i, component) order, which is C order for (nz, ny, nx, c).
std::vector<double> owned_values(const GridField& f) {
  const auto& n = f.grid.cells;
  const std::size_t run = std::size_t(n[0]) * f.components;  // one contiguous i-row
  std::vector<double> out(f.grid.owned_count() * f.components);
  double* dst = out.data();
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j, dst += run)
      std::memcpy(dst, &f.values[f.index(0, j, k, 0)], run * sizeof(double));
  return out;
}

Dims field_shape(const GridSpec& g, int components) {
  Dims shape = {std::uint64_t(g.cells[2]), std::uint64_t(g.cells[1]), std::uint64_t(g.cells[0])};
  if (components > 1) shape.push_back(std::uint64_t(components));
  return shape;
}

void check_field(const FieldRef& ref, const GridSpec& grid, const std::string& where) {
  if (!ref.field) throw RunError(where + ": field '" + ref.name + "' is null");
  if (ref.name.empty() || ref.name == "." || ref.name.find('/') != std::string::npos)
    throw RunError(where + ": invalid field name '" + ref.name + "'");
  const GridField& f = *ref.field;
  if (!same_grid(f.grid, grid))
    throw RunError(where + ": field '" + ref.name +
                   "' is on a different grid than the first field; a snapshot has one grid");
  const std::size_t expected = std::size_t(f.stride(0)) * f.stride(1) * f.stride(2) *
                               std::size_t(std::max(f.components, 0));
  if (f.components < 1 || f.values.size() != expected)
    throw RunError(where + ": field '" + ref.name + "' is not allocated for its grid");
}

// XDMF lists 3DCoRectMesh geometry and dimensions slowest axis first: z, y, x.
void render_grid(std::ostream& x, const std::string& group,
                 double time, const GridSpec& g, const std::vector<std::string>& attrs) {
  const auto& n = g.cells;
  x << "      <Grid Name=\"" << group << "\" GridType=\"Uniform\">\n"
    << "        <Time Value=\"" << num(time) << "\"/>\n"
    << "        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << n[2] + 1 << ' '
    << n[1] + 1 << ' ' << n[0] + 1 << "\"/>\n"
    << "        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
    << "          <DataItem Name=\"Origin\" Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
       "Format=\"XML\">"
    << num(g.origin.z()) << ' ' << num(g.origin.y()) << ' ' << num(g.origin.x()) << "</DataItem>\n"
    << "          <DataItem Name=\"Spacing\" Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
       "Format=\"XML\">"
    << num(g.spacing.z()) << ' ' << num(g.spacing.y()) << ' ' << num(g.spacing.x())
    << "</DataItem>\n"
    << "        </Geometry>\n";
  for (const std::string& a : attrs) x << a;
  x << "      </Grid>\n";
}

std::string render_attribute(const std::string& h5_name, const std::string& group,
                             const std::string& name, int components, const std::string& units,
                             const GridSpec& g) {
  std::ostringstream x;
  std::string dims;
  for (auto d : field_shape(g, components)) {
    if (!dims.empty()) dims += ' ';
    dims += std::to_string(d);
  }
  x << "        <Attribute Name=\"" << xml_escape(name) << "\" AttributeType=\""
    << attribute_type(components) << "\" Center=\"Cell\">\n";
  if (!units.empty())
    x << "          <Information Name=\"units\" Value=\"" << xml_escape(units) << "\"/>\n";
  x << "          <DataItem Dimensions=\"" << dims
    << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
    << xml_escape(h5_name + ":/" + group + "/" + name) << "</DataItem>\n"
    << "        </Attribute>\n";
  return x.str();
}

}  // namespace

FieldSnapshotWriter::FieldSnapshotWriter(std::string dir, std::string basename, Mode mode, double keep_until)
    : dir_(std::move(dir)), basename_(std::move(basename)) {
  if (basename_.empty() || basename_.find('/') != std::string::npos)
    throw RunError("field snapshots: invalid basename '" + basename_ + "'");
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw RunError("field snapshots: cannot create directory '" + dir_ + "': " + ec.message());
  if (mode == Mode::append) {
    load_existing(keep_until);
    if (!snapshots_.empty()) write_xmf();  // repair an .xmf lost with the crash, if any
    return;
  }
  // One root member per snapshot: room for 2048 of them (80 kB) keeps readers that open the
  // file during the run (ParaView, h5py) from losing names when the root's index would split.
  H5File::create(h5_path(), mode == Mode::overwrite, /*root_members=*/2048).close();
  // An .xmf from an earlier run would point into the file just replaced.
  fs::remove(xmf_path(), ec);
}

std::string FieldSnapshotWriter::h5_path() const { return (fs::path(dir_) / (basename_ + ".h5")).string(); }
std::string FieldSnapshotWriter::xmf_path() const { return (fs::path(dir_) / (basename_ + ".xmf")).string(); }

void FieldSnapshotWriter::write(double time, const std::vector<FieldRef>& fields) {
  const std::string where = "field snapshot at t=" + num(time) + " in " + h5_path();
  if (fields.empty()) throw RunError(where + ": no fields given");
  const GridSpec grid = fields.front().field ? fields.front().field->grid : GridSpec{};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    check_field(fields[i], grid, where);
    for (std::size_t j = 0; j < i; ++j)
      if (fields[j].name == fields[i].name)
        throw RunError(where + ": field '" + fields[i].name + "' given twice");
  }

  Snapshot snap{group_name(next_index_), time, grid, {}};
  H5File file = H5File::open_rw(h5_path());
  {
    H5Group g = create_group(file.id(), snap.group, /*track_creation_order=*/true);
    write_double_attribute(g.id(), "time", time);
    // The grid is stored too, so the .xmf can be rebuilt from the .h5 alone on restart.
    write_doubles_attribute(g.id(), "origin", xyz(grid.origin));
    write_doubles_attribute(g.id(), "spacing", xyz(grid.spacing));
    write_doubles_attribute(g.id(), "cells", std::vector<double>{double(grid.cells[0]),
                                                                 double(grid.cells[1]),
                                                                 double(grid.cells[2])});
    for (const FieldRef& ref : fields) {
      const GridField& f = *ref.field;
      write_double_dataset(g.id(), ref.name, owned_values(f), field_shape(grid, f.components));
      H5Dataset ds = open_dataset(g.id(), ref.name);
      write_string_attribute(ds.id(), "units", f.units);
      snap.fields.push_back({ref.name, f.components, f.units});
    }
  }
  file.flush();
  file.close();
  snapshots_.push_back(std::move(snap));
  ++next_index_;
  write_xmf();
}

void FieldSnapshotWriter::load_existing(double keep_until) {
  H5File file = H5File::open_rw(h5_path());
  H5Group root = open_group(file.id(), "/");
  std::vector<std::string> names;
  for (const std::string& name : list_members(root.id()))
    if (name.rfind(kPrefix, 0) == 0) names.push_back(name);
  std::sort(names.begin(), names.end());  // zero-padded, so name order is snapshot order
  for (const std::string& name : names) {
    const double time = [&] {
      H5Group g = open_group(file.id(), name);
      return read_double_attribute(g.id(), "time");
    }();
    if (time > keep_until + 1e-9 * std::max(1.0, std::abs(keep_until))) {
      silence_hdf5_errors();
      if (H5Ldelete(file.id(), name.c_str(), H5P_DEFAULT) < 0) throw_h5_error(file.id(), "delete", name);
      continue;
    }
    H5Group g = open_group(file.id(), name);
    Snapshot snap{name, time, GridSpec{}, {}};
    const auto origin = read_doubles_attribute(g.id(), "origin");
    const auto spacing = read_doubles_attribute(g.id(), "spacing");
    const auto cells = read_doubles_attribute(g.id(), "cells");
    if (origin.size() != 3 || spacing.size() != 3 || cells.size() != 3)
      throw RunError("field snapshots: group '/" + name + "' in " + h5_path() +
                     " has no valid grid attributes");
    for (int a = 0; a < 3; ++a) {
      snap.grid.origin[a] = origin[a];
      snap.grid.spacing[a] = spacing[a];
      snap.grid.cells[a] = int(cells[a]);
    }
    for (const std::string& field : list_members(g.id())) {
      H5Dataset ds = open_dataset(g.id(), field);
      const Dims shape = dataset_shape(ds.id());
      const int components = shape.size() == 4 ? int(shape[3]) : 1;
      const std::string units =
          has_attribute(ds.id(), "units") ? read_string_attribute(ds.id(), "units") : "";
      snap.fields.push_back({field, components, units});
    }
    snapshots_.push_back(std::move(snap));
    next_index_ = std::stoul(name.substr(std::strlen(kPrefix))) + 1;
  }
  file.flush();
}

void FieldSnapshotWriter::write_xmf() const {
  const std::string h5_name = basename_ + ".h5";  // relative, so the directory can be moved
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"" << xml_escape(basename_)
    << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Snapshot& s : snapshots_) {
    std::vector<std::string> attrs;
    for (const FieldInfo& f : s.fields)
      attrs.push_back(render_attribute(h5_name, s.group, f.name, f.components, f.units, s.grid));
    render_grid(x, s.group, s.time, s.grid, attrs);
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";

  // Write beside the target and rename over it: a reader (or a crash) never sees half a file.
  const std::string target = xmf_path();
  const std::string tmp = target + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << x.str();
    out.close();
    if (!out) throw RunError("field snapshots: cannot write '" + tmp + "'");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) throw RunError("field snapshots: cannot rename '" + tmp + "' to '" + target + "': " + ec.message());
}

}  // namespace vb::io
