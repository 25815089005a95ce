#pragma once
// Thin RAII layer over the HDF5 C API. Every failure becomes a vb::RunError whose message names
// the file and the object, instead of HDF5's default habit of printing its error stack to stderr.
//
// hdf5.h is deliberately not included here: hid_t is int64_t since HDF5 1.10 (checked in
// h5.cpp), so headers that only pass handles around stay cheap to compile.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace vb::io {

using Hid = std::int64_t;                 // == hid_t
using Dims = std::vector<std::uint64_t>;  // dataset shape, slowest axis first (C order)

// Which H5*close releases an identifier.
enum class H5Kind { file, group, dataset, dataspace, datatype, attribute, plist, object };

// Closes `id` with the function matching `kind`; errors are ignored (used from destructors).
void close_hid(H5Kind kind, Hid id) noexcept;

// Owns one HDF5 identifier. Move-only; an invalid handle holds -1.
template <H5Kind K>
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(Hid id) : id_(id) {}
  ~H5Handle() { reset(); }
  H5Handle(H5Handle&& o) noexcept : id_(std::exchange(o.id_, -1)) {}
  H5Handle& operator=(H5Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
    }
    return *this;
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;

  Hid id() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  Hid release() { return std::exchange(id_, -1); }
  void reset() noexcept {
    if (id_ >= 0) close_hid(K, id_);
    id_ = -1;
  }

 private:
  Hid id_ = -1;
};

using H5Group = H5Handle<H5Kind::group>;
using H5Dataset = H5Handle<H5Kind::dataset>;
using H5Dataspace = H5Handle<H5Kind::dataspace>;
using H5Type = H5Handle<H5Kind::datatype>;
using H5Attribute = H5Handle<H5Kind::attribute>;
using H5PropList = H5Handle<H5Kind::plist>;
using H5Object = H5Handle<H5Kind::object>;  // anything opened with H5Oopen

// An open HDF5 file. Remembers its path so error messages can name it.
class H5File {
 public:
  // Files are opened and created without HDF5's file locks, so readers can open what a run is
  // writing, and a reader never makes the writer fail (README: "Reading results while a run
  // writes").
  // Creates a new file; throws if `path` exists unless `truncate` is set. `root_members`: how
  // many members the root group is expected to get while the file is read (0: a few), so the
  // index of its names has room for them and never reorganises under a reader.
  static H5File create(const std::string& path, bool truncate = false, unsigned root_members = 0);
  static H5File open_read(const std::string& path);
  static H5File open_rw(const std::string& path);

  H5File() = default;
  Hid id() const { return handle_.id(); }
  const std::string& path() const { return path_; }
  bool is_open() const { return bool(handle_); }
  // Pushes HDF5's buffers to the OS so a process that dies later loses nothing written so far.
  void flush();
  // Closes explicitly and reports failure (the destructor closes silently).
  void close();

 private:
  H5File(Hid id, std::string path) : handle_(id), path_(std::move(path)) {}
  H5Handle<H5Kind::file> handle_;
  std::string path_;
};

// ---- errors -------------------------------------------------------------------------------
// Turns off HDF5's automatic error printing for the calling thread (idempotent, cheap). Every
// entry point in this layer calls it; call it yourself before using the C API directly.
void silence_hdf5_errors();

// Throws RunError "HDF5: cannot <action> '<object>' in <file>: <innermost HDF5 message>".
// `loc` is any identifier inside the file (or -1); `object` is relative to it.
[[noreturn]] void throw_h5_error(Hid loc, const std::string& action, const std::string& object);

// HDF5's innermost error description made one readable line: newlines removed, the dump of
// "key = value" details (time, descriptor, buffer address, sizes) dropped, and the operating
// system's reason kept: "file write failed: time = ..., errno = 28, error message = 'No space
// left on device', ..." becomes "file write failed: No space left on device (errno 28)".
std::string readable_hdf5_message(std::string desc);

// HDF5's whole error stack (as H5Eprint writes it) behind the latest error thrown by this layer
// whose message `what` contains (a wrapped message still contains the original), or "" if none.
// The last few errors are kept; the message stays one line and run.log gets the stack.
std::string hdf5_error_stack_for(const std::string& what);

// Runs `read`, which must open what it reads itself, and runs it again (up to 5 times in
// 0.75 s) when it fails with an HDF5 error. A file that a run is writing is read without locks
// (see H5File), and a read that overlaps an append can meet metadata newer than what it read
// first ("addr overflow", "truncated file"); read again, it sees the next complete state. A
// file that is really broken still fails, with the last error.
void retry_hdf5_read(const std::function<void()>& read);

// Full path of `name` below `loc` (e.g. "/probes/pressure"), and the file's name, for messages.
std::string object_path(Hid loc, const std::string& name = "");
std::string file_name(Hid loc);

// ---- groups, links, shapes ------------------------------------------------------------------
bool link_exists(Hid loc, const std::string& path);  // also false when a parent is missing
// Creates missing parents too. Tracking creation order lets a reader list the group's members
// in the order they were written (H5_INDEX_CRT_ORDER) rather than alphabetically.
H5Group create_group(Hid loc, const std::string& path, bool track_creation_order = false);
H5Group open_group(Hid loc, const std::string& path);
// Names of a group's direct members, in creation order when the group tracks it, else by name.
std::vector<std::string> list_members(Hid group);
// Every dataset below `loc` at any depth (H5Ovisit), as paths relative to it ("a/b/c"), in
// name order; each object is listed once even if hard-linked twice.
std::vector<std::string> list_datasets(Hid loc);
H5Dataset open_dataset(Hid loc, const std::string& path);
Dims dataset_shape(Hid dataset);
Dims dataset_shape(Hid loc, const std::string& path);

// ---- attributes (on any object: file, group or dataset); writing replaces an existing one ----
bool has_attribute(Hid obj, const std::string& name);
void write_string_attribute(Hid obj, const std::string& name, const std::string& value);
std::string read_string_attribute(Hid obj, const std::string& name);  // fixed or variable length
void write_double_attribute(Hid obj, const std::string& name, double value);
double read_double_attribute(Hid obj, const std::string& name);
void write_doubles_attribute(Hid obj, const std::string& name, std::span<const double> values);
std::vector<double> read_doubles_attribute(Hid obj, const std::string& name);

// ---- datasets -------------------------------------------------------------------------------
// `shape` empty means 1-D of data.size(); otherwise its product must equal data.size().
// Parents of `path` are created as needed. Values are stored bitwise (IEEE f64 / int64 LE).
void write_double_dataset(Hid loc, const std::string& path, std::span<const double> data,
                          const Dims& shape = {});
void write_double_dataset_2d(Hid loc, const std::string& path, std::span<const double> data,
                             std::uint64_t rows, std::uint64_t cols);
void write_int64_dataset(Hid loc, const std::string& path, std::span<const std::int64_t> data,
                         const Dims& shape = {});
// Read any integer or float dataset, converted by HDF5; `shape` (optional) receives the shape.
std::vector<double> read_double_dataset(Hid loc, const std::string& path, Dims* shape = nullptr);
std::vector<std::int64_t> read_int64_dataset(Hid loc, const std::string& path,
                                             Dims* shape = nullptr);

enum class StringLayout { variable, fixed };  // fixed: every element padded to the longest
void write_string_dataset(Hid loc, const std::string& path, const std::vector<std::string>& data,
                          StringLayout layout = StringLayout::variable);
std::vector<std::string> read_string_dataset(Hid loc, const std::string& path);

}  // namespace vb::io
