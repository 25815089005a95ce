#include "framework/io/diff.hpp"

#include <hdf5.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#include "framework/core/errors.hpp"
#include "framework/io/h5.hpp"

namespace vb::io {
namespace {

// ---- tolerances file ------------------------------------------------------------------------

[[noreturn]] void config_fail(const std::string& file, const YAML::Mark& mark,
                              const std::string& msg) {
  std::string where = file;
  if (mark.line >= 0)
    where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  throw ConfigError(where + ": " + msg);
}

double parse_tolerance_value(const std::string& file, const YAML::Node& v, const std::string& key) {
  if (!v.IsScalar()) config_fail(file, v.Mark(), key + ": expected a number");
  double x;
  try {
    x = v.as<double>();
  } catch (const YAML::Exception&) {
    config_fail(file, v.Mark(), key + ": expected a number, got '" + v.Scalar() + "'");
  }
  if (!std::isfinite(x) || x < 0)
    config_fail(file, v.Mark(), key + ": expected a non-negative number, got '" + v.Scalar() + "'");
  return x;
}

// An entry like {rtol: 1e-6, atol: 1e-3}; keys it leaves out keep their value from `base`.
Tolerance parse_entry(const std::string& file, const YAML::Node& node, Tolerance base,
                      const std::string& key) {
  if (!node.IsMap())
    config_fail(file, node.Mark(), key + ": expected a mapping like {rtol: 1.0e-9, atol: 0.0}");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (k == "rtol") {
      base.rtol = parse_tolerance_value(file, it->second, key + ".rtol");
    } else if (k == "atol") {
      base.atol = parse_tolerance_value(file, it->second, key + ".atol");
    } else {
      config_fail(file, it->first.Mark(),
                  key + "." + k + ": unknown key (expected 'rtol' or 'atol')");
    }
  }
  return base;
}

std::vector<ToleranceRule> parse_rules(const std::string& file, const YAML::Node& node,
                                       Tolerance defaults) {
  if (!node.IsMap())
    config_fail(file, node.Mark(), "datasets: expected a mapping from dataset path to tolerances");
  std::vector<ToleranceRule> rules;
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) config_fail(file, it->first.Mark(), "datasets: keys must be paths");
    const std::string pattern = it->first.Scalar();
    const std::string key = "datasets[\"" + pattern + "\"]";
    // A pattern that is not absolute would silently never match.
    if (pattern.empty() || (pattern.front() != '/' && pattern.front() != '*'))
      config_fail(file, it->first.Mark(), key + ": dataset paths start with '/'");
    if (!seen.insert(pattern).second)
      config_fail(file, it->first.Mark(), key + ": pattern given twice");
    rules.push_back({pattern, parse_entry(file, it->second, defaults, key)});
  }
  return rules;
}

// ---- report formatting ----------------------------------------------------------------------

// Shortest round-trip text, so a reported value can be pasted back and is exactly the stored one.
std::string num(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

std::string short_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string shape_text(const Dims& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(shape[i]);
  }
  return s + ")";
}

Dims unravel(std::uint64_t flat, const Dims& shape) {
  Dims idx(shape.size());
  for (std::size_t d = shape.size(); d-- > 0;) {
    idx[d] = shape[d] ? flat % shape[d] : 0;
    flat = shape[d] ? flat / shape[d] : 0;
  }
  return idx;
}

std::string quoted(const std::string& s) {
  constexpr std::size_t kMax = 80;
  return "\"" + (s.size() > kMax ? s.substr(0, kMax) + "..." : s) + "\"";
}

std::string tol_text(const Tolerance& t, const ToleranceRule* rule) {
  std::string s = "rtol=" + short_num(t.rtol) + ", atol=" + short_num(t.atol);
  if (rule) s += " from '" + rule->pattern + "'";
  return s;
}

// ---- dataset access -------------------------------------------------------------------------

enum class Kind { numeric, string, other };

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::numeric: return "numeric";
    case Kind::string: return "string";
    default: return "non-numeric, non-string";
  }
}

Kind kind_of(Hid type) {
  switch (H5Tget_class(type)) {
    case H5T_INTEGER:
    case H5T_FLOAT: return Kind::numeric;
    case H5T_STRING: return Kind::string;
    default: return Kind::other;
  }
}

std::uint64_t count_of(const Dims& shape) {
  std::uint64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

// Reads rows [row0, row0+nrows) along the first axis as doubles (HDF5 converts integers).
void read_rows(Hid ds, const Dims& shape, std::uint64_t row0, std::uint64_t nrows,
               std::vector<double>& buf) {
  if (shape.empty()) {  // scalar dataspace
    buf.resize(1);
    if (H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      throw_h5_error(ds, "read", "");
    return;
  }
  std::vector<hsize_t> start(shape.size(), 0), count(shape.begin(), shape.end());
  start[0] = row0;
  count[0] = nrows;
  const hsize_t n = nrows * (count_of(shape) / std::max<std::uint64_t>(shape[0], 1));
  buf.resize(n);
  H5Dataspace file_space(H5Dget_space(ds));
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  H5Dataspace mem_space(H5Screate_simple(1, &n, nullptr));
  if (H5Dread(ds, H5T_NATIVE_DOUBLE, mem_space.id(), file_space.id(), H5P_DEFAULT, buf.data()) < 0)
    throw_h5_error(ds, "read", "");
}

// The time of row `row` of `path`, when its group has a 1-D numeric `time` dataset with one
// entry per row (the layout TimeSeriesWriter produces).
std::optional<double> row_time(Hid file, const std::string& path, const Dims& shape,
                               std::uint64_t row) {
  if (shape.empty()) return std::nullopt;
  const std::string time_path = path.substr(0, path.rfind('/')) + "/time";
  if (time_path == path || !link_exists(file, time_path)) return std::nullopt;
  const Hid id = H5Dopen2(file, time_path.c_str(), H5P_DEFAULT);
  if (id < 0) return std::nullopt;  // a group called "time", say
  H5Dataset ds(id);
  H5Type type(H5Dget_type(ds.id()));
  const Dims tshape = dataset_shape(ds.id());
  if (kind_of(type.id()) != Kind::numeric || tshape.size() != 1 || tshape[0] != shape[0])
    return std::nullopt;
  std::vector<double> t;
  read_rows(ds.id(), tshape, row, 1, t);
  return t.front();
}

// ---- comparisons ----------------------------------------------------------------------------

struct Mismatch {
  std::uint64_t index = 0;
  double a = 0, b = 0;
};

struct NumericResult {
  std::uint64_t mismatches = 0;
  std::uint64_t nans = 0;
  std::optional<Mismatch> first_nan;
  std::optional<Mismatch> worst;  // largest |a-b| among finite-valued mismatches
};

void compare_values(const std::vector<double>& va, const std::vector<double>& vb,
                    std::uint64_t offset, Tolerance tol, NumericResult& r) {
  for (std::size_t i = 0; i < va.size(); ++i) {
    const double a = va[i], b = vb[i];
    if (std::isnan(a) || std::isnan(b)) {
      ++r.mismatches;
      ++r.nans;
      if (!r.first_nan) r.first_nan = Mismatch{offset + i, a, b};
      continue;
    }
    if (within_tolerance(a, b, tol)) continue;
    ++r.mismatches;
    if (!r.worst || std::abs(a - b) > std::abs(r.worst->a - r.worst->b))
      r.worst = Mismatch{offset + i, a, b};
  }
}

NumericResult compare_numeric(Hid da, Hid db, const Dims& shape, Tolerance tol) {
  NumericResult r;
  const std::uint64_t total = count_of(shape);
  if (total == 0) return r;
  // Compare in blocks of whole rows so a large field never needs two full copies in memory.
  constexpr std::uint64_t kBlockElements = 1 << 20;
  const std::uint64_t rows = shape.empty() ? 1 : shape[0];
  const std::uint64_t per_row = total / rows;
  const std::uint64_t block = std::max<std::uint64_t>(1, kBlockElements / per_row);
  std::vector<double> va, vb;
  for (std::uint64_t row = 0; row < rows; row += block) {
    const std::uint64_t n = std::min(block, rows - row);
    read_rows(da, shape, row, n, va);
    read_rows(db, shape, row, n, vb);
    compare_values(va, vb, row * per_row, tol, r);
  }
  return r;
}

void report_numeric(std::ostream& out, Hid file_a, const std::string& path, const Dims& shape,
                    const NumericResult& r, const std::string& tol) {
  out << path << ": " << r.mismatches << " of " << count_of(shape) << " elements differ ("
      << tol << ")\n";
  const std::uint64_t per_row = shape.empty() || shape[0] == 0 ? 1 : count_of(shape) / shape[0];
  auto time_note = [&](std::uint64_t flat) {
    auto t = row_time(file_a, path, shape, flat / per_row);
    return t ? " at time " + num(*t) : std::string();
  };
  if (r.worst) {
    const Mismatch& w = *r.worst;
    const double abs = std::abs(w.a - w.b);
    const double rel = abs / std::max(std::abs(w.a), std::abs(w.b));
    out << "  worst at " << shape_text(unravel(w.index, shape)) << time_note(w.index)
        << ": A=" << num(w.a) << " B=" << num(w.b) << " abs=" << short_num(abs)
        << " rel=" << short_num(rel) << "\n";
  }
  if (r.first_nan) {
    const Mismatch& n = *r.first_nan;
    const bool in_a = std::isnan(n.a), in_b = std::isnan(n.b);
    const std::string where = in_a && in_b ? "in both files"
                              : in_a       ? "in A (B=" + num(n.b) + ")"
                                           : "in B (A=" + num(n.a) + ")";
    out << "  " << r.nans << " NaN element(s); first at " << shape_text(unravel(n.index, shape))
        << time_note(n.index) << ", NaN " << where << "\n";
  }
}

bool compare_strings(std::ostream& out, Hid file_a, Hid file_b, const std::string& path,
                     const Dims& shape) {
  const auto sa = read_string_dataset(file_a, path);
  const auto sb = read_string_dataset(file_b, path);
  std::uint64_t mismatches = 0, first = 0;
  for (std::size_t i = 0; i < sa.size(); ++i)
    if (sa[i] != sb[i] && mismatches++ == 0) first = i;
  if (mismatches == 0) return false;
  out << path << ": " << mismatches << " of " << sa.size() << " strings differ\n"
      << "  first at " << shape_text(unravel(first, shape)) << ": A=" << quoted(sa[first])
      << " B=" << quoted(sb[first]) << "\n";
  return true;
}

// Compound, enum, opaque... datasets: byte-for-byte, when both use the same type and it holds
// no pointers (variable-length data or references would compare addresses, not values).
bool compare_other(std::ostream& out, Hid da, Hid db, Hid ta, Hid tb, const std::string& path,
                   const Dims& shape) {
  if (H5Tequal(ta, tb) <= 0) {
    out << path << ": datatypes differ\n";
    return true;
  }
  if (H5Tdetect_class(ta, H5T_VLEN) > 0 || H5Tdetect_class(ta, H5T_REFERENCE) > 0) {
    out << path << ": not compared (variable-length or reference datatype)\n";
    return true;
  }
  const std::uint64_t total = count_of(shape);
  if (total == 0) return false;
  H5Type mem(H5Tget_native_type(ta, H5T_DIR_DEFAULT));
  const std::size_t size = H5Tget_size(mem.id());
  std::vector<unsigned char> ba(total * size), bb(total * size);
  if (H5Dread(da, mem.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ba.data()) < 0) throw_h5_error(da, "read", "");
  if (H5Dread(db, mem.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bb.data()) < 0) throw_h5_error(db, "read", "");
  std::uint64_t mismatches = 0, first = 0;
  for (std::uint64_t i = 0; i < total; ++i)
    if (std::memcmp(&ba[i * size], &bb[i * size], size) != 0 && mismatches++ == 0) first = i;
  if (mismatches == 0) return false;
  out << path << ": " << mismatches << " of " << total << " elements differ (compared bytewise)\n"
      << "  first at " << shape_text(unravel(first, shape)) << "\n";
  return true;
}

// Returns true when the dataset differs; writes what differs to `out`.
bool compare_dataset(std::ostream& out, Hid file_a, Hid file_b, const std::string& path,
                     const ToleranceTable& tols, std::vector<bool>& rule_used) {
  H5Dataset da = open_dataset(file_a, path), db = open_dataset(file_b, path);
  H5Type ta(H5Dget_type(da.id())), tb(H5Dget_type(db.id()));
  const Kind ka = kind_of(ta.id()), kb = kind_of(tb.id());
  if (ka != kb) {
    out << path << ": type differs: " << kind_name(ka) << " in A, " << kind_name(kb) << " in B\n";
    return true;
  }
  const Dims sa = dataset_shape(da.id()), sb = dataset_shape(db.id());
  if (sa != sb) {
    out << path << ": shape differs: " << shape_text(sa) << " in A, " << shape_text(sb)
        << " in B\n";
    return true;
  }
  if (ka == Kind::string) return compare_strings(out, file_a, file_b, path, sa);
  if (ka == Kind::other) return compare_other(out, da.id(), db.id(), ta.id(), tb.id(), path, sa);

  const ToleranceRule* rule = tols.match(path);
  if (rule) rule_used[std::size_t(rule - tols.rules.data())] = true;
  const Tolerance tol = rule ? rule->tol : tols.defaults;
  const NumericResult r = compare_numeric(da.id(), db.id(), sa, tol);
  if (r.mismatches == 0) return false;
  report_numeric(out, file_a, path, sa, r, tol_text(tol, rule));
  return true;
}

H5File open_input(const std::string& path, const char* label) {
  namespace fs = std::filesystem;
  silence_hdf5_errors();
  const std::string what = std::string("cannot open file ") + label + " '" + path + "': ";
  if (!fs::exists(path)) throw RunError(what + "no such file");
  if (!fs::is_regular_file(path)) throw RunError(what + "not a regular file");
#if H5_VERSION_GE(1, 12, 0)
  const htri_t is_h5 = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
  const htri_t is_h5 = H5Fis_hdf5(path.c_str());
#endif
  if (is_h5 <= 0) throw RunError(what + "not an HDF5 file");
  return H5File::open_read(path);
}

std::vector<std::string> absolute_datasets(const H5File& f) {
  std::vector<std::string> names;
  for (const std::string& n : list_datasets(f.id())) names.push_back(std::string(1, '/').append(n));
  return names;
}

struct Counts {
  std::size_t compared = 0, differing = 0, missing = 0, extra = 0;
};

void summarize(std::ostream& out, const Counts& c) {
  if (c.differing == 0 && c.missing == 0 && c.extra == 0) {
    out << "files agree: " << c.compared << " datasets compared\n";
    return;
  }
  out << "files differ: " << c.differing << " of " << c.compared << " datasets differ, "
      << c.missing << " missing in B, " << c.extra << " extra in B\n";
}

int compare_files(const H5File& fa, const H5File& fb, const ToleranceTable& tols,
                  std::ostream& out) {
  const std::vector<std::string> a = absolute_datasets(fa), b = absolute_datasets(fb);
  std::vector<bool> rule_used(tols.rules.size(), false);
  Counts c;
  // Both lists are sorted, so one merge pass finds common, missing and extra datasets.
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i] < b[j])) {
      out << "missing in B: " << a[i++] << "\n";
      ++c.missing;
    } else if (i == a.size() || b[j] < a[i]) {
      out << "extra in B: " << b[j++] << "\n";
      ++c.extra;
    } else {
      ++c.compared;
      if (compare_dataset(out, fa.id(), fb.id(), a[i], tols, rule_used)) ++c.differing;
      ++i, ++j;
    }
  }
  // A pattern that matched nothing is usually a typo that leaves a dataset on the defaults.
  for (std::size_t r = 0; r < tols.rules.size(); ++r)
    if (!rule_used[r]) out << "note: tolerance pattern '" << tols.rules[r].pattern
                           << "' matched no numeric dataset\n";
  summarize(out, c);
  return c.differing + c.missing + c.extra == 0 ? 0 : 1;
}

}  // namespace

// ---- public ---------------------------------------------------------------------------------

bool glob_match(std::string_view p, std::string_view t) {
  // Greedy match with one backtrack point: on a mismatch, let the last '*' eat one more char.
  std::size_t pi = 0, ti = 0, star = std::string_view::npos, mark = 0;
  while (ti < t.size()) {
    if (pi < p.size() && p[pi] == '*') {
      star = pi++;
      mark = ti;
    } else if (pi < p.size() && p[pi] == t[ti]) {
      ++pi, ++ti;
    } else if (star != std::string_view::npos) {
      pi = star + 1;
      ti = ++mark;
    } else {
      return false;
    }
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

bool within_tolerance(double a, double b, Tolerance tol) {
  if (std::isnan(a) || std::isnan(b)) return false;
  if (a == b) return true;  // also equal infinities, whose difference is NaN
  if (std::isinf(a) || std::isinf(b)) return false;  // else rtol*inf would accept anything
  return std::abs(a - b) <= std::max(tol.rtol * std::max(std::abs(a), std::abs(b)), tol.atol);
}

const ToleranceRule* ToleranceTable::match(const std::string& dataset) const {
  const ToleranceRule* best = nullptr;
  auto stars = [](const std::string& s) { return std::count(s.begin(), s.end(), '*'); };
  for (const ToleranceRule& r : rules) {
    if (!glob_match(r.pattern, dataset)) continue;
    if (!best || r.pattern.size() > best->pattern.size() ||
        (r.pattern.size() == best->pattern.size() && stars(r.pattern) < stars(best->pattern)))
      best = &r;
  }
  return best;
}

Tolerance ToleranceTable::for_dataset(const std::string& dataset) const {
  const ToleranceRule* r = match(dataset);
  return r ? r->tol : defaults;
}

ToleranceTable load_tolerances(const std::string& path, Tolerance cli) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError("cannot read tolerances file '" + path + "'");
  } catch (const YAML::Exception& e) {
    config_fail(path, e.mark, e.msg);
  }
  ToleranceTable table{cli, {}};
  if (root.IsNull()) return table;  // an empty file: command-line tolerances everywhere
  if (!root.IsMap())
    config_fail(path, root.Mark(), "expected a mapping with keys 'default' and 'datasets'");
  std::optional<YAML::Node> datasets;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (key == "default") {
      table.defaults = parse_entry(path, it->second, cli, "default");
    } else if (key == "datasets") {
      datasets = it->second;
    } else {
      config_fail(path, it->first.Mark(), key + ": unknown key (expected 'default' or 'datasets')");
    }
  }
  // Parsed after the loop: entries inherit from `default` wherever it appears in the file.
  if (datasets && !datasets->IsNull()) table.rules = parse_rules(path, *datasets, table.defaults);
  return table;
}

int diff_files(const std::string& a, const std::string& b, const DiffOptions& options,
               std::ostream& report) {
  const Tolerance cli{options.rtol, options.atol};
  if (!(cli.rtol >= 0) || !(cli.atol >= 0)) {
    report << "diff: rtol and atol must be non-negative\n";
    return 2;
  }
  try {
    const ToleranceTable tols = options.tolerances_file.empty()
                                    ? ToleranceTable{cli, {}}
                                    : load_tolerances(options.tolerances_file, cli);
    // Either file may be one a run is still writing: a comparison that meets an append is made
    // again, and only the report of the one that went through is printed.
    std::ostringstream lines;
    int code = 2;
    try {
      retry_hdf5_read([&] {
        lines.str("");
        const H5File fa = open_input(a, "A");
        const H5File fb = open_input(b, "B");
        code = compare_files(fa, fb, tols, lines);
      });
    } catch (...) {
      report << lines.str();
      throw;
    }
    report << lines.str();
    return code;
  } catch (const std::exception& e) {  // ConfigError, RunError, yaml-cpp, bad_alloc
    report << "diff: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace vb::io
