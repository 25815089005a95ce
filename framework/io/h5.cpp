#include "framework/io/h5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <string_view>
#include <thread>
#include <type_traits>

#include "framework/core/errors.hpp"

static_assert(std::is_same_v<hid_t, vb::io::Hid>, "h5.hpp assumes hid_t is int64_t (HDF5 >= 1.10)");

namespace vb::io {
namespace {

// The stacks of the last few HDF5 errors, by the message thrown for each: a message may be
// wrapped on its way up (the component and time are added), so the run driver finds the stack
// by the text the wrapped message still contains.
struct RecordedStack {
  std::string message;
  std::string stack;
};
std::mutex g_stacks_mutex;
std::deque<RecordedStack> g_stacks;
thread_local std::string t_pending_stack;  // taken by hdf5_error_detail, claimed by throw_hdf5

[[noreturn]] void throw_hdf5(const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(g_stacks_mutex);
    g_stacks.push_back({message, std::exchange(t_pending_stack, {})});
    if (g_stacks.size() > 8) g_stacks.pop_front();
  }
  throw RunError(message);
}

// The innermost entry of HDF5's error stack is the most specific ("No such file or
// directory", "object 'x' doesn't exist"); the outer ones only repeat the API call.
herr_t take_innermost(unsigned n, const H5E_error2_t* err, void* out) {
  if (n == 0 && err->desc) *static_cast<std::string*>(out) = err->desc;
  return 0;
}

// HDF5's whole error stack as its own printer writes it (one entry per API level, with source
// lines): too long for a message, kept for run.log.
std::string hdf5_error_stack() {
  char* buf = nullptr;
  std::size_t size = 0;
  FILE* mem = open_memstream(&buf, &size);
  if (!mem) return {};
  H5Eprint2(H5E_DEFAULT, mem);
  std::fclose(mem);
  std::string text(buf ? buf : "", size);
  std::free(buf);
  return text;
}

// What HDF5 said, as the one readable line of an error message; the whole stack is kept for
// the throw_hdf5 that follows. Must run before any other HDF5 call, which clears the stack.
std::string hdf5_error_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &detail);
  t_pending_stack = hdf5_error_stack();
  return readable_hdf5_message(detail);
}

void check(herr_t status, Hid loc, const std::string& action, const std::string& object) {
  if (status < 0) throw_h5_error(loc, action, object);
}

Hid checked(Hid id, Hid loc, const std::string& action, const std::string& object) {
  if (id < 0) throw_h5_error(loc, action, object);
  return id;
}

[[noreturn]] void throw_attr_error(Hid obj, const std::string& action, const std::string& attr) {
  const std::string detail = hdf5_error_detail();
  std::string msg = "HDF5: cannot " + action + " attribute '" + attr + "' of '" +
                    object_path(obj) + "' in " + file_name(obj);
  if (!detail.empty()) msg += ": " + detail;
  throw_hdf5(msg);
}

Hid checked_attr(Hid id, Hid obj, const std::string& action, const std::string& attr) {
  if (id < 0) throw_attr_error(obj, action, attr);
  return id;
}

// A problem HDF5 did not detect itself (wrong type, wrong shape): "'<object>' in <file> <problem>".
[[noreturn]] void throw_content_error(Hid loc, const std::string& object, const std::string& what) {
  throw RunError("HDF5: '" + object_path(loc, object) + "' in " + file_name(loc) + " " + what);
}

std::uint64_t element_count(const Dims& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::uint64_t{1}, std::multiplies<>());
}

// A link-creation property list that makes missing parent groups on the way.
H5PropList make_parents_lcpl() {
  H5PropList lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  return lcpl;
}

H5Attribute open_attribute(Hid obj, const std::string& name) {
  silence_hdf5_errors();
  return H5Attribute(checked_attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), obj, "open", name));
}

// Attributes cannot be overwritten in place with a different type or shape, so replace them.
H5Attribute recreate_attribute(Hid obj, const std::string& name, Hid type, Hid space) {
  silence_hdf5_errors();
  if (has_attribute(obj, name) && H5Adelete(obj, name.c_str()) < 0)
    throw_attr_error(obj, "replace", name);
  return H5Attribute(checked_attr(
      H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), obj, "create", name));
}

H5Dataspace simple_space(const Dims& shape) {
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  return H5Dataspace(H5Screate_simple(int(dims.size()), dims.data(), nullptr));
}

void write_raw_dataset(Hid loc, const std::string& path, Hid file_type, Hid mem_type,
                       const void* data, std::size_t count, Dims shape) {
  silence_hdf5_errors();
  if (shape.empty()) shape = {count};
  if (element_count(shape) != count)
    throw_content_error(loc, path, "cannot be written: shape does not match the number of values");
  H5Dataspace space = simple_space(shape);
  H5PropList lcpl = make_parents_lcpl();
  H5Dataset ds(checked(H5Dcreate2(loc, path.c_str(), file_type, space.id(), lcpl.id(), H5P_DEFAULT,
                                  H5P_DEFAULT),
                       loc, "create dataset", path));
  // An empty dataset has nothing to write, and HDF5 rejects a null buffer.
  if (count > 0)
    check(H5Dwrite(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), loc, "write dataset",
          path);
}

// Opens a dataset, checks it holds numbers, and reads it whole as `mem_type`.
template <class T>
std::vector<T> read_numeric(Hid loc, const std::string& path, Hid mem_type, bool allow_float,
                            Dims* shape) {
  H5Dataset ds = open_dataset(loc, path);
  H5Type type(H5Dget_type(ds.id()));
  const H5T_class_t cls = H5Tget_class(type.id());
  if (cls != H5T_INTEGER && !(allow_float && cls == H5T_FLOAT))
    throw_content_error(loc, path, allow_float ? "is not numeric" : "does not hold integers");
  const Dims dims = dataset_shape(ds.id());
  std::vector<T> out(element_count(dims));
  if (!out.empty())
    check(H5Dread(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), loc,
          "read dataset", path);
  if (shape) *shape = dims;
  return out;
}

// Fixed-length strings may be NUL-terminated, NUL-padded or space-padded; cut the padding.
std::string trim_fixed(const char* p, std::size_t size, H5T_str_t pad) {
  std::string s(p, size);
  if (pad == H5T_STR_SPACEPAD) {
    s.erase(s.find_last_not_of(' ') + 1);
  } else if (auto nul = s.find('\0'); nul != std::string::npos) {
    s.resize(nul);
  }
  return s;
}

H5Type variable_string_type(H5T_cset_t cset) {
  H5Type t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id(), H5T_VARIABLE);
  H5Tset_cset(t.id(), cset);
  return t;
}

H5Type fixed_string_type(std::size_t size) {
  H5Type t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id(), size);
  H5Tset_strpad(t.id(), H5T_STR_NULLPAD);  // no terminator needed when a string fills its slot
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  return t;
}

// Reads `count` strings held by a dataset or attribute with file type `ftype`; `read` performs
// the H5Dread/H5Aread into a buffer of the given memory type.
template <class ReadFn>
std::vector<std::string> read_strings(Hid ftype, Hid space, std::size_t count, ReadFn read) {
  std::vector<std::string> out;
  out.reserve(count);
  if (count == 0) return out;
  if (H5Tis_variable_str(ftype) > 0) {
    H5Type mem = variable_string_type(H5Tget_cset(ftype));
    std::vector<char*> buf(count, nullptr);
    read(mem.id(), buf.data());
    for (char* s : buf) out.emplace_back(s ? s : "");
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(mem.id(), space, H5P_DEFAULT, buf.data());
#else
    H5Dvlen_reclaim(mem.id(), space, H5P_DEFAULT, buf.data());
#endif
  } else {
    const std::size_t size = H5Tget_size(ftype);
    const H5T_str_t pad = H5Tget_strpad(ftype);
    H5Type mem(H5Tcopy(ftype));
    std::vector<char> buf(count * size);
    read(mem.id(), buf.data());
    for (std::size_t i = 0; i < count; ++i) out.push_back(trim_fixed(&buf[i * size], size, pad));
  }
  return out;
}

}  // namespace

// ---- handles and files ----------------------------------------------------------------------

void close_hid(H5Kind kind, Hid id) noexcept {
  switch (kind) {
    case H5Kind::file: H5Fclose(id); break;
    case H5Kind::group: H5Gclose(id); break;
    case H5Kind::dataset: H5Dclose(id); break;
    case H5Kind::dataspace: H5Sclose(id); break;
    case H5Kind::datatype: H5Tclose(id); break;
    case H5Kind::attribute: H5Aclose(id); break;
    case H5Kind::plist: H5Pclose(id); break;
    case H5Kind::object: H5Oclose(id); break;
  }
}

namespace {
// HDF5 registers H5close with atexit. When a file could not be flushed (a full disk), the failed
// H5Fclose leaves a half-closed file behind, and H5close at exit then crashes on it (HDF5
// 1.10.8: SIGSEGV in H5F__close_cb), turning a diagnosed error into exit 139. Every file is
// closed by its owner before exit, so the library's own shutdown has nothing left to do.
// H5dont_atexit only works before the library initialises, hence a static initialiser.
const bool g_no_atexit = [] {
  H5dont_atexit();
  return true;
}();

// Files are opened and created without HDF5's advisory locks. With them, the writer's
// exclusive lock makes every reader fail while a run writes (h5py: "unable to lock file,
// errno = 11"), and a reader's shared lock makes the writer fail when it opens a file again
// (field snapshots reopen theirs for every snapshot). Readers instead rely on the writers'
// discipline: every time-series row and every field snapshot is flushed as it is written (see
// "Reading results while a run writes" in README.md). HDF5_USE_FILE_LOCKING set by the user
// still overrides this (HDF5 gives the variable precedence over the property).
H5PropList file_access() {
  H5PropList fapl(H5Pcreate(H5P_FILE_ACCESS));
#if H5_VERSION_GE(1, 10, 7)
  H5Pset_file_locking(fapl.id(), false, true);
#else
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", /*overwrite=*/0);  // read at each open before 1.10.7
#endif
  return fapl;
}
}  // namespace

void silence_hdf5_errors() {
  // The automatic printer is per thread in thread-safe HDF5 builds, so remember per thread.
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

H5File H5File::create(const std::string& path, bool truncate, unsigned root_members) {
  silence_hdf5_errors();
  if (!truncate && std::filesystem::exists(path))
    throw RunError("HDF5: cannot create file '" + path + "': it already exists");
  const unsigned flags = truncate ? H5F_ACC_TRUNC : H5F_ACC_EXCL;
  H5PropList fcpl(H5Pcreate(H5P_FILE_CREATE));
  // The root group keeps its members in symbol nodes of 2 * leaf_k names; a full node splits
  // in two, and a reader that had opened the file before the split then fails to find names
  // (HDF5: "component not found"). Room for every expected member avoids the split.
  if (root_members > 0) H5Pset_sym_k(fcpl.id(), 16, std::clamp((root_members + 1) / 2, 4u, 32767u));
  const H5PropList fapl = file_access();  // closed after the error is read: H5Pclose clears it
  const Hid id = H5Fcreate(path.c_str(), flags, fcpl.id(), fapl.id());
  if (id < 0) throw_hdf5("HDF5: cannot create file '" + path + "': " + hdf5_error_detail());
  return H5File(id, path);
}

namespace {
Hid open_file(const std::string& path, unsigned flags) {
  silence_hdf5_errors();
  if (!std::filesystem::exists(path))
    throw RunError("HDF5: cannot open file '" + path + "': no such file");
  const H5PropList fapl = file_access();  // closed after the error is read: H5Pclose clears it
  const Hid id = H5Fopen(path.c_str(), flags, fapl.id());
  if (id < 0) throw_hdf5("HDF5: cannot open file '" + path + "': " + hdf5_error_detail());
  return id;
}
}  // namespace

H5File H5File::open_read(const std::string& path) { return H5File(open_file(path, H5F_ACC_RDONLY), path); }
H5File H5File::open_rw(const std::string& path) { return H5File(open_file(path, H5F_ACC_RDWR), path); }

void H5File::flush() {
  silence_hdf5_errors();
  if (H5Fflush(id(), H5F_SCOPE_LOCAL) < 0)
    throw_hdf5("HDF5: cannot flush file '" + path_ + "': " + hdf5_error_detail());
}

void H5File::close() {
  if (!handle_) return;
  silence_hdf5_errors();
  if (H5Fclose(handle_.release()) < 0)
    throw_hdf5("HDF5: cannot close file '" + path_ + "': " + hdf5_error_detail());
}

// ---- errors ---------------------------------------------------------------------------------

void throw_h5_error(Hid loc, const std::string& action, const std::string& object) {
  // Read the error stack first: the name look-ups below are API calls and clear it.
  const std::string detail = hdf5_error_detail();
  std::string msg = "HDF5: cannot " + action + " '" + object_path(loc, object) + "'";
  if (loc >= 0) msg += " in " + file_name(loc);
  if (!detail.empty()) msg += ": " + detail;
  throw_hdf5(msg);
}

std::string readable_hdf5_message(std::string desc) {
  for (char& c : desc)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  // The operating system's reason, when HDF5 quotes one.
  std::string reason;
  if (const auto m = desc.find("error message = '"); m != std::string::npos) {
    const auto b = m + 17, e = desc.find('\'', b);
    if (e != std::string::npos) reason = desc.substr(b, e - b);
  }
  if (const auto n = desc.find("errno = "); !reason.empty() && n != std::string::npos) {
    const auto b = n + 8, e = desc.find_first_not_of("0123456789", b);
    if (e > b) reason += " (errno " + desc.substr(b, e == std::string::npos ? e : e - b) + ")";
  }
  // Drop the "key = value, ..." dump (time, file descriptor, buffer address, sizes) that
  // follows the description proper.
  std::string head = desc;
  if (const auto eq = desc.find(" = "); eq != std::string::npos) {
    const auto sep = desc.find_last_of(",:", eq);
    head = sep == std::string::npos ? std::string() : desc.substr(0, sep);
  }
  while (!head.empty() && head.back() == ' ') head.pop_back();
  while (!head.empty() && head.front() == ' ') head.erase(head.begin());
  if (reason.empty()) return head;
  return head.empty() ? reason : head + ": " + reason;
}

std::string hdf5_error_stack_for(const std::string& what) {
  std::lock_guard<std::mutex> lock(g_stacks_mutex);
  for (auto it = g_stacks.rbegin(); it != g_stacks.rend(); ++it)
    if (!it->stack.empty() && what.find(it->message) != std::string::npos) return it->stack;
  return {};
}

void retry_hdf5_read(const std::function<void()>& read) {
  auto pause = std::chrono::milliseconds(50);
  for (int attempt = 1;; ++attempt, pause *= 2) {
    try {
      read();
      return;
    } catch (const RunError& e) {
      if (attempt == 5 || std::string_view(e.what()).substr(0, 5) != "HDF5:") throw;
    }
    std::this_thread::sleep_for(pause);
  }
}

std::string object_path(Hid loc, const std::string& name) {
  if (!name.empty() && name.front() == '/') return name;
  std::string path(1, '/');  // when `loc` has no name (or is -1), treat it as the root
  const ssize_t n = loc >= 0 ? H5Iget_name(loc, nullptr, 0) : -1;
  if (n > 0) {
    path.resize(std::size_t(n) + 1);
    H5Iget_name(loc, path.data(), path.size());
    path.resize(std::size_t(n));
  }
  if (name.empty()) return path;
  if (path.back() != '/') path.push_back('/');
  return path.append(name);
}

std::string file_name(Hid loc) {
  const ssize_t n = loc >= 0 ? H5Fget_name(loc, nullptr, 0) : -1;
  if (n <= 0) return "<unknown file>";
  std::string s(std::size_t(n) + 1, '\0');
  H5Fget_name(loc, s.data(), s.size());
  s.resize(std::size_t(n));
  return s;
}

// ---- groups, links, shapes ------------------------------------------------------------------

bool link_exists(Hid loc, const std::string& path) {
  silence_hdf5_errors();
  // H5Lexists fails (rather than answering no) when an intermediate group is missing, so
  // test each prefix in turn.
  if (path.empty()) return false;
  std::size_t pos = path.front() == '/' ? 1 : 0;
  while (pos <= path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    const std::string prefix = path.substr(0, next);
    if (next > pos) {
      const htri_t r = H5Lexists(loc, prefix.c_str(), H5P_DEFAULT);
      if (r < 0) throw_h5_error(loc, "look up", prefix);
      if (r == 0) return false;
    }
    pos = next + 1;
  }
  return true;
}

H5Group create_group(Hid loc, const std::string& path, bool track_creation_order) {
  silence_hdf5_errors();
  H5PropList lcpl = make_parents_lcpl();
  H5PropList gcpl(H5Pcreate(H5P_GROUP_CREATE));
  if (track_creation_order)
    H5Pset_link_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  return H5Group(checked(H5Gcreate2(loc, path.c_str(), lcpl.id(), gcpl.id(), H5P_DEFAULT), loc,
                         "create group", path));
}

H5Group open_group(Hid loc, const std::string& path) {
  silence_hdf5_errors();
  return H5Group(checked(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), loc, "open group", path));
}

std::vector<std::string> list_members(Hid group) {
  silence_hdf5_errors();  // the creation-order probe below may fail by design
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) throw_h5_error(group, "list group", "");
  if (info.nlinks == 0) return {};
  const bool ordered = H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, 0,
                                          nullptr, 0, H5P_DEFAULT) >= 0;
  const H5_index_t index = ordered ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) throw_h5_error(group, "list group", "");
    std::string name(std::size_t(n) + 1, '\0');
    H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    name.resize(std::size_t(n));
    names.push_back(std::move(name));
  }
  return names;
}

namespace {
#if H5_VERSION_GE(1, 12, 0)
using ObjectInfo = H5O_info2_t;
#else
using ObjectInfo = H5O_info_t;
#endif

herr_t collect_dataset(Hid, const char* name, const ObjectInfo* info, void* out) noexcept {
  try {
    if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(out)->push_back(name);
    return 0;
  } catch (...) {
    return -1;  // exceptions must not unwind through HDF5's C frames
  }
}
}  // namespace

std::vector<std::string> list_datasets(Hid loc) {
  silence_hdf5_errors();
  std::vector<std::string> names;
#if H5_VERSION_GE(1, 12, 0)
  const herr_t r = H5Ovisit3(loc, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &names, H5O_INFO_BASIC);
#else
  const herr_t r = H5Ovisit2(loc, H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &names, H5O_INFO_BASIC);
#endif
  if (r < 0) throw_h5_error(loc, "list the datasets in", "");
  std::sort(names.begin(), names.end());  // depth-first visiting is not plain string order
  return names;
}

H5Dataset open_dataset(Hid loc, const std::string& path) {
  silence_hdf5_errors();
  return H5Dataset(checked(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), loc, "open dataset", path));
}

Dims dataset_shape(Hid dataset) {
  silence_hdf5_errors();
  H5Dataspace space(checked(H5Dget_space(dataset), dataset, "get the shape of", ""));
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) throw_h5_error(dataset, "get the shape of", "");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  // A null dataspace (no elements at all) reports rank 0 like a scalar; tell them apart.
  if (H5Sget_simple_extent_type(space.id()) == H5S_NULL) return Dims{0};
  return Dims(dims.begin(), dims.end());
}

Dims dataset_shape(Hid loc, const std::string& path) {
  H5Dataset ds = open_dataset(loc, path);
  return dataset_shape(ds.id());
}

// ---- attributes -----------------------------------------------------------------------------

bool has_attribute(Hid obj, const std::string& name) {
  silence_hdf5_errors();
  const htri_t r = H5Aexists(obj, name.c_str());
  if (r < 0) throw_attr_error(obj, "look up", name);
  return r > 0;
}

void write_string_attribute(Hid obj, const std::string& name, const std::string& value) {
  // Variable-length UTF-8, as h5py writes them, so Python reads back a str rather than bytes.
  H5Type type = variable_string_type(H5T_CSET_UTF8);
  H5Dataspace space(H5Screate(H5S_SCALAR));
  H5Attribute attr = recreate_attribute(obj, name, type.id(), space.id());
  const char* text = value.c_str();
  if (H5Awrite(attr.id(), type.id(), &text) < 0) throw_attr_error(obj, "write", name);
}

std::string read_string_attribute(Hid obj, const std::string& name) {
  H5Attribute attr = open_attribute(obj, name);
  H5Type ftype(H5Aget_type(attr.id()));
  H5Dataspace space(H5Aget_space(attr.id()));
  if (H5Tget_class(ftype.id()) != H5T_STRING || H5Sget_simple_extent_npoints(space.id()) != 1)
    throw_content_error(obj, "", "has attribute '" + name + "', but it is not a single string");
  auto strings = read_strings(ftype.id(), space.id(), 1, [&](Hid mem, void* buf) {
    if (H5Aread(attr.id(), mem, buf) < 0) throw_attr_error(obj, "read", name);
  });
  return strings.front();
}

void write_double_attribute(Hid obj, const std::string& name, double value) {
  H5Dataspace space(H5Screate(H5S_SCALAR));
  H5Attribute attr = recreate_attribute(obj, name, H5T_IEEE_F64LE, space.id());
  if (H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, &value) < 0) throw_attr_error(obj, "write", name);
}

double read_double_attribute(Hid obj, const std::string& name) {
  const std::vector<double> v = read_doubles_attribute(obj, name);
  if (v.size() != 1)
    throw_content_error(obj, "", "has attribute '" + name + "', but it is not a single number");
  return v.front();
}

void write_doubles_attribute(Hid obj, const std::string& name, std::span<const double> values) {
  H5Dataspace space = simple_space({values.size()});
  H5Attribute attr = recreate_attribute(obj, name, H5T_IEEE_F64LE, space.id());
  if (!values.empty() && H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, values.data()) < 0)
    throw_attr_error(obj, "write", name);
}

std::vector<double> read_doubles_attribute(Hid obj, const std::string& name) {
  H5Attribute attr = open_attribute(obj, name);
  H5Type ftype(H5Aget_type(attr.id()));
  const H5T_class_t cls = H5Tget_class(ftype.id());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    throw_content_error(obj, "", "has attribute '" + name + "', but it is not numeric");
  H5Dataspace space(H5Aget_space(attr.id()));
  std::vector<double> out(std::size_t(H5Sget_simple_extent_npoints(space.id())));
  if (!out.empty() && H5Aread(attr.id(), H5T_NATIVE_DOUBLE, out.data()) < 0)
    throw_attr_error(obj, "read", name);
  return out;
}

// ---- datasets -------------------------------------------------------------------------------

void write_double_dataset(Hid loc, const std::string& path, std::span<const double> data,
                          const Dims& shape) {
  write_raw_dataset(loc, path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data.data(), data.size(), shape);
}

void write_double_dataset_2d(Hid loc, const std::string& path, std::span<const double> data,
                             std::uint64_t rows, std::uint64_t cols) {
  write_double_dataset(loc, path, data, {rows, cols});
}

void write_int64_dataset(Hid loc, const std::string& path, std::span<const std::int64_t> data,
                         const Dims& shape) {
  write_raw_dataset(loc, path, H5T_STD_I64LE, H5T_NATIVE_INT64, data.data(), data.size(), shape);
}

std::vector<double> read_double_dataset(Hid loc, const std::string& path, Dims* shape) {
  return read_numeric<double>(loc, path, H5T_NATIVE_DOUBLE, true, shape);
}

std::vector<std::int64_t> read_int64_dataset(Hid loc, const std::string& path, Dims* shape) {
  return read_numeric<std::int64_t>(loc, path, H5T_NATIVE_INT64, false, shape);
}

void write_string_dataset(Hid loc, const std::string& path, const std::vector<std::string>& data,
                          StringLayout layout) {
  if (layout == StringLayout::variable) {
    H5Type type = variable_string_type(H5T_CSET_UTF8);
    std::vector<const char*> ptrs;
    ptrs.reserve(data.size());
    for (const auto& s : data) ptrs.push_back(s.c_str());
    write_raw_dataset(loc, path, type.id(), type.id(), ptrs.data(), ptrs.size(), {});
    return;
  }
  std::size_t width = 1;  // HDF5 has no zero-length fixed strings
  for (const auto& s : data) width = std::max(width, s.size());
  H5Type type = fixed_string_type(width);
  std::vector<char> buf(data.size() * width, '\0');
  for (std::size_t i = 0; i < data.size(); ++i) data[i].copy(&buf[i * width], width);
  write_raw_dataset(loc, path, type.id(), type.id(), buf.data(), data.size(), {});
}

std::vector<std::string> read_string_dataset(Hid loc, const std::string& path) {
  H5Dataset ds = open_dataset(loc, path);
  H5Type ftype(H5Dget_type(ds.id()));
  if (H5Tget_class(ftype.id()) != H5T_STRING)
    throw_content_error(loc, path, "does not hold strings");
  H5Dataspace space(H5Dget_space(ds.id()));
  const auto count = std::size_t(H5Sget_simple_extent_npoints(space.id()));
  return read_strings(ftype.id(), space.id(), count, [&](Hid mem, void* buf) {
    check(H5Dread(ds.id(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf), loc, "read dataset", path);
  });
}

}  // namespace vb::io
