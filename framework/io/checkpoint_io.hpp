#pragma once
// Checkpoint files: every component's StateArchive in one HDF5 file, a group per component and
// a dataset per key (IEEE f64 for reals, int64 for integers), so values restore bitwise. A key
// containing '/' becomes nested groups. Writing is atomic: the file is built at <path>.tmp,
// synced and renamed over <path>, so a run killed mid-write leaves the previous checkpoint.
#include <map>
#include <string>

#include "framework/core/state_archive.hpp"

namespace vb::io {

using CheckpointData = std::map<std::string, StateArchive>;  // component name -> state

void write_checkpoint(const std::string& path, const CheckpointData& components);

// Throws RunError if the file is missing, is not a vibrobed checkpoint, or holds a dataset
// that is neither float nor integer.
CheckpointData read_checkpoint(const std::string& path);

}  // namespace vb::io
