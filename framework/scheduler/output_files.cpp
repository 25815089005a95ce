#include "framework/scheduler/output_files.hpp"

#include <chrono>
#include <ctime>

namespace vb {

OutputFiles::OutputFiles(std::filesystem::path dir, std::string yaml)
    : dir_(std::move(dir)), pipeline_yaml_(std::move(yaml)) {}

OutputFiles::~OutputFiles() = default;

io::H5File& OutputFiles::probes() {
  if (!probes_) {
    const auto path = (dir_ / "probes.h5").string();
    probes_ = std::make_unique<io::H5File>(std::filesystem::exists(path) ? io::H5File::open_rw(path)
                                                                         : io::H5File::create(path));
    stamp(*probes_);
  }
  return *probes_;
}

void OutputFiles::stamp_once(const std::string& h5_path) {
  if (!stamped_.insert(h5_path).second) return;
  io::H5File file = io::H5File::open_rw(h5_path);
  stamp(file);
}

void OutputFiles::stamp(io::H5File& file) const {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  io::write_string_attribute(file.id(), "pipeline", pipeline_yaml_);
  io::write_string_attribute(file.id(), "vibrobed_version", VIBROBED_VERSION);
  io::write_string_attribute(file.id(), "created", when);
  file.flush();
}

}  // namespace vb
