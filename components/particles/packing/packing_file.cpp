#include "components/particles/packing/packing_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <hdf5.h>

#include "framework/core/errors.hpp"
#include "framework/io/h5.hpp"

namespace vb {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, ',')) out.push_back(trim(cur));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return errno == 0 && end && *end == '\0';
}

class Problems {
 public:
  void add(std::string msg) {
    if (messages_.size() < 20) messages_.push_back(std::move(msg));
    ++count_;
  }
  void throw_if_any(const std::string& name) const {
    if (!count_) return;
    std::string m = std::to_string(count_) + " problem" + (count_ == 1 ? "" : "s") + " in particle file " + name + ":";
    for (const auto& s : messages_) m += "\n  " + s;
    if (count_ > messages_.size()) m += "\n  ... and " + std::to_string(count_ - messages_.size()) + " more";
    throw ConfigError(m);
  }

 private:
  std::vector<std::string> messages_;
  std::size_t count_ = 0;
};

void check_values(const Packing& p, const std::string& name, const std::vector<std::size_t>& lines, Problems& problems) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string where = name + ":" + std::to_string(lines.empty() ? i + 1 : lines[i]);
    if (!p.position[i].allFinite()) problems.add(where + ": position is not finite");
    if (!(p.diameter[i] > 0.0) || !std::isfinite(p.diameter[i]))
      problems.add(where + ": d: diameter must be positive and finite, found " + std::to_string(p.diameter[i]));
    if (p.kind[i] > 1) problems.add(where + ": kind: expected 0 (free) or 1 (prescribed), found " + std::to_string(p.kind[i]));
  }
}

// A 1-D dataset compressed with shuffle + deflate: positions of a settled bed are close to each
// other in every byte but the lowest, so shuffling first roughly thirds a packing's size (the peer
// scene: 1.36 MB of CSV, 0.43 MB of HDF5). Readers need nothing special: HDF5 undoes the filters.
// Without the deflate filter in the library the data are stored plain, which any reader reads too.
void write_compressed(io::Hid loc, const char* name, io::Hid file_type, io::Hid mem_type, const void* data,
                      std::size_t n) {
  io::silence_hdf5_errors();
  const hsize_t dims[1] = {hsize_t(n)};
  io::H5Dataspace space(H5Screate_simple(1, dims, nullptr));
  io::H5PropList dcpl(H5Pcreate(H5P_DATASET_CREATE));
  if (!space || !dcpl) io::throw_h5_error(loc, "create dataset", name);
  if (n > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    // Chunks of at most 2^16 values (512 KiB of doubles) stay inside HDF5's default chunk cache.
    const hsize_t chunk[1] = {std::min<hsize_t>(n, 65536)};
    if (H5Pset_chunk(dcpl.id(), 1, chunk) < 0 || H5Pset_shuffle(dcpl.id()) < 0 || H5Pset_deflate(dcpl.id(), 6) < 0)
      io::throw_h5_error(loc, "set compression of dataset", name);
  }
  io::H5Dataset ds(H5Dcreate2(loc, name, file_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT));
  if (!ds) io::throw_h5_error(loc, "create dataset", name);
  if (n > 0 && H5Dwrite(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    io::throw_h5_error(loc, "write dataset", name);
}

}  // namespace

Packing parse_packing_csv(const std::string& text, const std::string& name) {
  // Spreadsheets saving "CSV UTF-8" (Excel, LibreOffice) start the file with a byte-order mark,
  // which would otherwise become part of the first column's name ("header has no column 'x'").
  const bool utf8_bom = text.rfind("\xEF\xBB\xBF", 0) == 0;
  if (text.rfind("\xFF\xFE", 0) == 0 || text.rfind("\xFE\xFF", 0) == 0)
    throw ConfigError(name + ":1: the file is UTF-16 text; save it as UTF-8 or ASCII CSV");
  std::istringstream in(utf8_bom ? text.substr(3) : text);
  std::string line;
  std::size_t line_no = 0;
  std::map<std::string, std::size_t> column;
  Packing p;
  Problems problems;
  std::vector<std::size_t> lines;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split_csv(t);
    if (column.empty()) {
      for (std::size_t c = 0; c < cells.size(); ++c) column[cells[c]] = c;
      for (const char* need : {"x", "y", "z", "d"})
        if (!column.count(need))
          problems.add(name + ":" + std::to_string(line_no) + ": header has no column '" + need +
                       "' (expected a header line naming x, y, z, d and optionally kind)");
      problems.throw_if_any(name);
      continue;
    }
    double v[4];
    bool ok = true;
    const char* names[4] = {"x", "y", "z", "d"};
    for (int k = 0; k < 4; ++k) {
      const std::size_t c = column[names[k]];
      if (c >= cells.size() || !parse_double(cells[c], v[k])) {
        problems.add(name + ":" + std::to_string(line_no) + ": " + names[k] + ": expected a number, found '" +
                     (c < cells.size() ? cells[c] : std::string("<missing>")) + "'");
        ok = false;
      }
    }
    double kind = 0.0;
    if (column.count("kind")) {
      const std::size_t c = column["kind"];
      if (c >= cells.size() || !parse_double(cells[c], kind) || kind != std::floor(kind) || kind < 0 || kind > 255) {
        problems.add(name + ":" + std::to_string(line_no) + ": kind: expected 0 or 1, found '" +
                     (c < cells.size() ? cells[c] : std::string("<missing>")) + "'");
        ok = false;
      }
    }
    if (!ok) continue;
    p.position.emplace_back(v[0], v[1], v[2]);
    p.diameter.push_back(v[3]);
    p.kind.push_back(std::uint8_t(kind));
    lines.push_back(line_no);
  }
  if (column.empty()) problems.add(name + ": no header line (expected x, y, z, d and optionally kind)");
  check_values(p, name, lines, problems);
  problems.throw_if_any(name);
  return p;
}

Packing read_packing(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw ConfigError(path + ": particle file not found");
  const auto ext = fs::path(path).extension().string();
  if (ext == ".h5" || ext == ".hdf5") {
    Packing p;
    Problems problems;
    try {
      auto f = io::H5File::open_read(path);
      const auto x = io::read_double_dataset(f.id(), "x"), y = io::read_double_dataset(f.id(), "y"),
                 z = io::read_double_dataset(f.id(), "z"), d = io::read_double_dataset(f.id(), "d");
      if (x.size() != d.size() || y.size() != d.size() || z.size() != d.size())
        throw ConfigError(path + ": datasets x, y, z, d have different lengths (" + std::to_string(x.size()) + ", " +
                          std::to_string(y.size()) + ", " + std::to_string(z.size()) + ", " + std::to_string(d.size()) + ")");
      std::vector<std::int64_t> kind(d.size(), 0);
      if (io::link_exists(f.id(), "kind")) kind = io::read_int64_dataset(f.id(), "kind");
      if (kind.size() != d.size()) throw ConfigError(path + ": dataset kind has " + std::to_string(kind.size()) + " entries, d has " + std::to_string(d.size()));
      for (std::size_t i = 0; i < d.size(); ++i) {
        p.position.emplace_back(x[i], y[i], z[i]);
        p.diameter.push_back(d[i]);
        p.kind.push_back(kind[i] >= 0 && kind[i] < 256 ? std::uint8_t(kind[i]) : std::uint8_t(255));
      }
    } catch (const RunError& e) {
      throw ConfigError(path + ": cannot read particle file: " + e.what());
    }
    check_values(p, path + " row", {}, problems);
    problems.throw_if_any(path);
    return p;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open particle file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_packing_csv(ss.str(), path);
}

void write_packing_csv(const std::string& path, const Packing& p) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw RunError("cannot write particle file " + path);
    out << "x,y,z,d,kind\n";
    char buf[160];
    for (std::size_t i = 0; i < p.size(); ++i) {
      // 17 significant digits: a packing read back is bitwise the one written.
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%d\n", p.position[i].x(), p.position[i].y(),
                    p.position[i].z(), p.diameter[i], int(p.kind[i]));
      out << buf;
    }
  }
  std::filesystem::rename(tmp, path);
}

void write_packing_h5(const std::string& path, const Packing& p) {
  const std::string tmp = path + ".tmp";
  {
    auto f = io::H5File::create(tmp, true);
    std::vector<double> x(p.size()), y(p.size()), z(p.size());
    std::vector<std::int64_t> kind(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      x[i] = p.position[i].x();
      y[i] = p.position[i].y();
      z[i] = p.position[i].z();
      kind[i] = p.kind[i];
    }
    const std::pair<const char*, const std::vector<double>*> columns[] = {{"x", &x}, {"y", &y}, {"z", &z}, {"d", &p.diameter}};
    for (const auto& [name, v] : columns)
      write_compressed(f.id(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v->data(), v->size());
    write_compressed(f.id(), "kind", H5T_STD_I64LE, H5T_NATIVE_INT64, kind.data(), kind.size());
    io::write_string_attribute(f.id(), "units", "m");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace vb
