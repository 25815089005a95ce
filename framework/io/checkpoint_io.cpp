#include "framework/io/checkpoint_io.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "framework/core/errors.hpp"
#include "framework/io/h5.hpp"

namespace vb::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFormat = "vibrobed-checkpoint";
constexpr double kFormatVersion = 1;

void check_component_name(const std::string& path, const std::string& name) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    throw RunError("checkpoint " + path + ": invalid component name '" + name + "'");
}

// Keys become HDF5 paths below the component group: no empty or "." segments.
void check_key(const std::string& path, const std::string& component, const std::string& key) {
  bool ok = !key.empty() && key.front() != '/' && key.back() != '/' &&
            key.find("//") == std::string::npos;
  for (std::size_t pos = 0; ok && pos <= key.size();) {
    std::size_t end = key.find('/', pos);
    if (end == std::string::npos) end = key.size();
    ok = key.compare(pos, end - pos, ".") != 0 && key.compare(pos, end - pos, "..") != 0;
    pos = end + 1;
  }
  if (!ok)
    throw RunError("checkpoint " + path + ": component '" + component + "' has invalid key '" +
                   key + "'");
}

void write_component(Hid file, const std::string& path, const std::string& name,
                     const StateArchive& archive) {
  check_component_name(path, name);
  H5Group g = create_group(file, name);
  for (const auto& [key, values] : archive.all_reals()) {
    check_key(path, name, key);
    if (archive.all_ints().count(key))
      throw RunError("checkpoint " + path + ": component '" + name + "' uses key '" + key +
                     "' for both reals and integers");
    write_double_dataset(g.id(), key, values);
  }
  for (const auto& [key, values] : archive.all_ints()) {
    check_key(path, name, key);
    write_int64_dataset(g.id(), key, values);
  }
}

// Data must reach the disk before the rename publishes it, or a power cut could leave a
// complete-looking name over incomplete contents.
void sync_path(const std::string& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) return;  // best effort: some filesystems do not allow opening directories
  ::fsync(fd);
  ::close(fd);
}

void write_file(const std::string& tmp, const std::string& path, const CheckpointData& components) {
  H5File file = H5File::create(tmp, /*truncate=*/true);  // a leftover .tmp is just garbage
  write_string_attribute(file.id(), "format", kFormat);
  write_double_attribute(file.id(), "format_version", kFormatVersion);
  for (const auto& [name, archive] : components) write_component(file.id(), path, name, archive);
  file.close();
}

StateArchive read_component(Hid file, const std::string& path, const std::string& name) {
  H5Group g = open_group(file, name);
  StateArchive archive;
  for (const std::string& key : list_datasets(g.id())) {
    H5Dataset ds = open_dataset(g.id(), key);
    H5Type type(H5Dget_type(ds.id()));
    switch (H5Tget_class(type.id())) {
      case H5T_FLOAT: archive.put(key, read_double_dataset(g.id(), key)); break;
      case H5T_INTEGER: archive.put(key, read_int64_dataset(g.id(), key)); break;
      default:
        throw RunError("checkpoint " + path + ": dataset '/" + name + "/" + key +
                       "' is neither float nor integer");
    }
  }
  return archive;
}

}  // namespace

void write_checkpoint(const std::string& path, const CheckpointData& components) {
  const std::string tmp = path + ".tmp";
  try {
    write_file(tmp, path, components);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);  // do not leave a partial file for the next run to wonder about
    throw;
  }
  sync_path(tmp, O_RDONLY);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw RunError("checkpoint: cannot rename '" + tmp + "' to '" + path +
                   "': " + std::strerror(errno));
  const fs::path parent = fs::path(path).parent_path();
  sync_path(parent.empty() ? "." : parent.string(), O_RDONLY | O_DIRECTORY);
}

CheckpointData read_checkpoint(const std::string& path) {
  H5File file = H5File::open_read(path);
  if (!has_attribute(file.id(), "format") || read_string_attribute(file.id(), "format") != kFormat)
    throw RunError("checkpoint " + path + " is not a vibrobed checkpoint (no format attribute '" +
                   kFormat + "')");
  const double version = read_double_attribute(file.id(), "format_version");
  if (version != kFormatVersion)
    throw RunError("checkpoint " + path + " has format version " + std::to_string(version) +
                   ", this build reads version 1");
  CheckpointData out;
  H5Group root = open_group(file.id(), "/");
  for (const std::string& name : list_members(root.id())) out[name] = read_component(file.id(), path, name);
  return out;
}

}  // namespace vb::io
