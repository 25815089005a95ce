#include "framework/io/particle_snapshot.hpp"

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
// The point list 0 .. count-1 of the Polyvertex topology. XDMF 3 counts a topology's elements from
// its connectivity array, so without one ParaView's Xdmf3 readers would see points but no cells.
constexpr const char* kVertices = "vertices";

std::string group_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%06zu", kPrefix, index);
  return buf;
}

// Shortest text that reads back to the same double: the .xmf times and the dump's values are
// the .h5's exactly.
void put(std::string& out, double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, end);
}
std::string num(double v) { return format_number(v); }

bool valid_name(const std::string& n) { return !n.empty() && n != "." && n.find('/') == std::string::npos; }

void check_frame(const ParticleFrame& f, const std::string& where) {
  if (f.columns.empty() || f.columns.front().name != "position" || f.columns.front().width != 3 ||
      f.columns.front().integer)
    throw RunError(where + ": the first column must be 'position' (3 floats per particle)");
  for (std::size_t c = 0; c < f.columns.size(); ++c) {
    const ParticleColumn& col = f.columns[c];
    if (!valid_name(col.name) || col.name == kVertices) throw RunError(where + ": invalid column name '" + col.name + "'");
    if (col.width != 1 && col.width != 3) throw RunError(where + ": column '" + col.name + "' has width " + std::to_string(col.width) + "; 1 or 3");
    const std::size_t have = col.integer ? col.whole.size() : col.real.size();
    if (have != f.count * std::size_t(col.width))
      throw RunError(where + ": column '" + col.name + "' holds " + std::to_string(have) + " values for " +
                     std::to_string(f.count) + " particles");
    if (!col.dump_names.empty() && col.dump_names.size() != std::size_t(col.width))
      throw RunError(where + ": column '" + col.name + "' names " + std::to_string(col.dump_names.size()) + " dump columns for width " + std::to_string(col.width));
    for (std::size_t d = 0; d < c; ++d)
      if (f.columns[d].name == col.name) throw RunError(where + ": column '" + col.name + "' given twice");
  }
}

bool dataset_is_integer(Hid ds) {
  silence_hdf5_errors();
  const hid_t type = H5Dget_type(ds);
  if (type < 0) return false;
  const bool integer = H5Tget_class(type) == H5T_INTEGER;
  H5Tclose(type);
  return integer;
}

// Replaces `target` by `text` through a rename, so a reader (or a crash) never sees half a file.
void write_atomically(const std::string& target, const std::string& text) {
  const std::string tmp = target + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    out << text;
    out.close();
    if (!out) throw RunError("particle snapshots: cannot write '" + tmp + "'");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) throw RunError("particle snapshots: cannot rename '" + tmp + "' to '" + target + "': " + ec.message());
}

}  // namespace

ParticleSnapshotWriter::ParticleSnapshotWriter(std::string dir, std::string basename, Mode mode, bool lammps_dump,
                                               double keep_until)
    : dir_(std::move(dir)), basename_(std::move(basename)), dump_(lammps_dump) {
  if (!valid_name(basename_)) throw RunError("particle snapshots: invalid basename '" + basename_ + "'");
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw RunError("particle snapshots: cannot create directory '" + dir_ + "': " + ec.message());
  if (mode == Mode::append && fs::exists(h5_path())) {
    load_existing(keep_until);
    write_xmf();  // also repairs an .xmf lost or left stale by the crash
    if (dump_) truncate_dump(keep_until);
    return;
  }
  H5File::create(h5_path(), mode != Mode::create).close();
  // Files of an earlier run would describe the .h5 just replaced.
  fs::remove(xmf_path(), ec);
  fs::remove(dump_path(), ec);
  write_xmf();
  if (dump_) std::ofstream(dump_path(), std::ios::trunc);
}

std::string ParticleSnapshotWriter::h5_path() const { return (fs::path(dir_) / (basename_ + ".h5")).string(); }
std::string ParticleSnapshotWriter::xmf_path() const { return (fs::path(dir_) / (basename_ + ".xmf")).string(); }
std::string ParticleSnapshotWriter::dump_path() const { return (fs::path(dir_) / (basename_ + ".dump")).string(); }

void ParticleSnapshotWriter::write(const ParticleFrame& f) {
  const std::string where = "particle snapshot at t=" + num(f.time) + " in " + h5_path();
  check_frame(f, where);
  Snapshot snap{group_name(next_index_), f.time, f.count, {}};
  H5File file = H5File::open_rw(h5_path());
  {
    H5Group g = create_group(file.id(), snap.group, /*track_creation_order=*/true);
    write_double_attribute(g.id(), "time", f.time);
    write_double_attribute(g.id(), "step", double(f.step));
    for (const ParticleColumn& c : f.columns) {
      Dims shape = {std::uint64_t(f.count)};
      if (c.width > 1) shape.push_back(std::uint64_t(c.width));
      if (c.integer) write_int64_dataset(g.id(), c.name, c.whole, shape);
      else write_double_dataset(g.id(), c.name, c.real, shape);
      H5Dataset ds = open_dataset(g.id(), c.name);
      write_string_attribute(ds.id(), "units", c.units);
      snap.columns.push_back({c.name, c.units, c.width, c.integer});
    }
    std::vector<std::int64_t> vertices(f.count);
    for (std::size_t i = 0; i < f.count; ++i) vertices[i] = std::int64_t(i);
    write_int64_dataset(g.id(), kVertices, vertices);
    write_double_attribute(g.id(), "count", double(f.count));  // last: the group is complete
  }
  file.flush();
  file.close();
  if (dump_) write_dump(f);
  snapshots_.push_back(std::move(snap));
  ++next_index_;
  write_xmf();
}

void ParticleSnapshotWriter::load_existing(double keep_until) {
  H5File file = H5File::open_rw(h5_path());
  std::vector<std::string> names;
  {
    H5Group root = open_group(file.id(), "/");
    for (const std::string& name : list_members(root.id()))
      if (name.rfind(kPrefix, 0) == 0) names.push_back(name);
  }
  std::sort(names.begin(), names.end());  // zero-padded, so name order is snapshot order
  for (const std::string& name : names) {
    bool keep = false;
    Snapshot snap{name, 0.0, 0, {}};
    {
      H5Group g = open_group(file.id(), name);
      if (has_attribute(g.id(), "count") && has_attribute(g.id(), "time")) {
        snap.time = read_double_attribute(g.id(), "time");
        snap.count = std::size_t(read_double_attribute(g.id(), "count"));
        keep = snap.time <= keep_until;
      }
      if (keep) {
        for (const std::string& col : list_members(g.id())) {
          if (col == kVertices) continue;
          H5Dataset ds = open_dataset(g.id(), col);
          const Dims shape = dataset_shape(ds.id());
          const std::string units = has_attribute(ds.id(), "units") ? read_string_attribute(ds.id(), "units") : "";
          snap.columns.push_back({col, units, shape.size() == 2 ? int(shape[1]) : 1, dataset_is_integer(ds.id())});
        }
      }
    }
    if (keep) {
      snapshots_.push_back(std::move(snap));
    } else {
      silence_hdf5_errors();
      if (H5Ldelete(file.id(), name.c_str(), H5P_DEFAULT) < 0) throw_h5_error(file.id(), "delete", name);
    }
  }
  // Numbering continues after the last snapshot kept, so the names stay in time order.
  next_index_ = 0;
  for (const Snapshot& s : snapshots_) next_index_ = std::stoul(s.group.substr(std::strlen(kPrefix))) + 1;
  file.flush();
  file.close();
}

// Keeps the dump's complete frames up to keep_until: a frame is TIME, TIMESTEP, NUMBER OF
// ATOMS, BOX BOUNDS (3 lines), ATOMS (one line per atom), and the file is cut at the first frame
// that is later or incomplete.
void ParticleSnapshotWriter::truncate_dump(double keep_until) const {
  const std::string path = dump_path();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::ofstream(path, std::ios::trunc);
    return;
  }
  std::uintmax_t keep_bytes = 0, pos = 0;
  std::string line;
  auto next = [&](std::string& l) {
    if (!std::getline(in, l)) return false;
    if (in.eof()) return false;  // a last line without its newline was cut short
    pos += l.size() + 1;
    return true;
  };
  while (true) {
    std::string t_line, value;
    if (!next(t_line) || t_line != "ITEM: TIME" || !next(value)) break;
    double t = 0.0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), t);
    if (r.ec != std::errc() || t > keep_until) break;
    std::string l;
    if (!next(l) || l != "ITEM: TIMESTEP" || !next(l) || !next(l) || l != "ITEM: NUMBER OF ATOMS" || !next(value)) break;
    std::size_t n = 0;
    if (std::from_chars(value.data(), value.data() + value.size(), n).ec != std::errc()) break;
    if (!next(l) || l.rfind("ITEM: BOX BOUNDS", 0) != 0 || !next(l) || !next(l) || !next(l)) break;
    if (!next(l) || l.rfind("ITEM: ATOMS", 0) != 0) break;
    bool complete = true;
    for (std::size_t i = 0; i < n && complete; ++i) complete = next(l);
    if (!complete) break;
    keep_bytes = pos;
  }
  in.close();
  std::error_code ec;
  fs::resize_file(path, keep_bytes, ec);
  if (ec) throw RunError("particle snapshots: cannot truncate '" + path + "': " + ec.message());
}

void ParticleSnapshotWriter::write_dump(const ParticleFrame& f) const {
  std::string text;
  text.reserve(64 * (f.count + 8));
  text += "ITEM: TIME\n";
  put(text, f.time);
  text += "\nITEM: TIMESTEP\n" + std::to_string(f.step) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(f.count) +
          "\nITEM: BOX BOUNDS ff ff ff\n";
  for (int a = 0; a < 3; ++a) {
    put(text, f.box_lo[a]);
    text += ' ';
    put(text, f.box_hi[a]);
    text += '\n';
  }
  text += "ITEM: ATOMS";
  for (const ParticleColumn& c : f.columns)
    for (const std::string& n : c.dump_names) text += ' ' + n;
  text += '\n';
  for (std::size_t i = 0; i < f.count; ++i) {
    bool first = true;
    for (const ParticleColumn& c : f.columns) {
      if (c.dump_names.empty()) continue;
      for (int k = 0; k < c.width; ++k) {
        if (!first) text += ' ';
        first = false;
        const std::size_t at = i * std::size_t(c.width) + std::size_t(k);
        if (c.integer) text += std::to_string(c.whole[at] + c.dump_offset);
        else put(text, c.dump_scale == 1.0 ? c.real[at] : c.dump_scale * c.real[at]);
      }
    }
    text += '\n';
  }
  std::ofstream out(dump_path(), std::ios::app | std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw RunError("particle snapshots: cannot append to '" + dump_path() + "'");
}

void ParticleSnapshotWriter::write_xmf() const {
  const std::string h5_name = basename_ + ".h5";  // relative, so the directory can be moved
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"" << xml_escape(basename_) << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Snapshot& s : snapshots_) {
    // A grid of no points is not one every XDMF reader accepts; the .h5 still has the snapshot.
    if (s.count == 0) {
      x << "      <!-- " << s.group << " at t = " << num(s.time) << " s: no particle selected -->\n";
      continue;
    }
    auto item = [&](const ColumnInfo& c) {
      std::ostringstream d;
      d << "<DataItem Dimensions=\"" << s.count;
      if (c.width > 1) d << ' ' << c.width;
      d << "\" NumberType=\"" << (c.integer ? "Int" : "Float") << "\" Precision=\"8\" Format=\"HDF\">"
        << xml_escape(h5_name + ":/" + s.group + "/" + c.name) << "</DataItem>";
      return d.str();
    };
    x << "      <Grid Name=\"" << s.group << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << num(s.time) << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << s.count << "\" NodesPerElement=\"1\">\n"
      << "          " << item({kVertices, "", 1, true}) << "\n        </Topology>\n";
    for (const ColumnInfo& c : s.columns) {
      if (c.name == "position") {
        x << "        <Geometry GeometryType=\"XYZ\">\n          " << item(c) << "\n        </Geometry>\n";
        continue;
      }
      x << "        <Attribute Name=\"" << xml_escape(c.name) << "\" AttributeType=\"" << (c.width == 3 ? "Vector" : "Scalar")
        << "\" Center=\"Node\">\n";
      if (!c.units.empty()) x << "          <Information Name=\"units\" Value=\"" << xml_escape(c.units) << "\"/>\n";
      x << "          " << item(c) << "\n        </Attribute>\n";
    }
    x << "      </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_atomically(xmf_path(), x.str());
}

}  // namespace vb::io
