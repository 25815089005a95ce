#pragma once
// The results directory of one run and the files components write into it. Every HDF5 file
// carries the resolved pipeline (provenance travels with the data, as WarpX does).
#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include "framework/io/h5.hpp"
#include "framework/io/time_series.hpp"

namespace vb {

class OutputFiles {
 public:
  OutputFiles(std::filesystem::path dir, std::string resolved_pipeline_yaml);
  ~OutputFiles();

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& resolved_pipeline() const { return pipeline_yaml_; }
  // <dir>/probes.h5, shared by every time-series probe; opened on first use.
  io::H5File& probes();
  // A probe's time series in probes.h5 reopened for a restart: rows after `restart_time` (written
  // by a run that died after its last checkpoint) are dropped, so the appended rows continue it.
  std::unique_ptr<io::TimeSeriesWriter> reopen_series(const std::string& group, double restart_time) {
    auto w = std::make_unique<io::TimeSeriesWriter>(io::TimeSeriesWriter::reopen(probes(), group));
    w->truncate_after(restart_time);
    return w;
  }
  // Stamps a file a component created itself (by path) with the pipeline, version and creation
  // time, once per run: later calls for the same file do nothing.
  void stamp_once(const std::string& h5_path);

 private:
  void stamp(io::H5File& file) const;

  std::filesystem::path dir_;
  std::string pipeline_yaml_;
  std::unique_ptr<io::H5File> probes_;
  std::set<std::string> stamped_;
};

}  // namespace vb
