#pragma once
// Cell-centred field snapshots on a uniform grid: <dir>/<basename>.h5 holds one group per
// snapshot (/snapshot_000000, ... with a `time` attribute and one dataset per field, shape
// (nz, ny, nx) or (nz, ny, nx, components), owned cells only), and <dir>/<basename>.xmf is an
// XDMF 3 temporal collection over them that ParaView opens directly. The .xmf is rewritten
// atomically after every snapshot, so it always describes complete snapshots only.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "framework/data/grid_field.hpp"

namespace vb::io {

// One field of a snapshot; `field` must outlive the write() call.
struct FieldRef {
  std::string name;
  const GridField* field = nullptr;
};

class FieldSnapshotWriter {
 public:
  enum class Mode {
    create,     // fail if <basename>.h5 exists
    overwrite,  // start a fresh file, replacing old output
    append,     // keep the snapshots already in the file and add after them (restart)
  };

  // In append mode, snapshots after `keep_until` (the checkpoint a run resumes from) are dropped
  // from the file first: a run that died after its last checkpoint wrote them, and the resumed
  // run writes them again.
  FieldSnapshotWriter(std::string dir, std::string basename, Mode mode = Mode::create,
                      double keep_until = std::numeric_limits<double>::infinity());

  // Writes one snapshot of `fields`, which must all live on the same grid, then rewrites the
  // .xmf. The .h5 is opened and closed around each snapshot so other programs (ParaView) can
  // read it between snapshots and a crash never leaves it open mid-run.
  void write(double time, const std::vector<FieldRef>& fields);

  std::size_t count() const { return snapshots_.size(); }
  std::string h5_path() const;
  std::string xmf_path() const;

 private:
  struct FieldInfo {
    std::string name;
    int components = 1;
    std::string units;
  };
  struct Snapshot {
    std::string group;
    double time = 0;
    GridSpec grid;
    std::vector<FieldInfo> fields;
  };

  void load_existing(double keep_until);
  void write_xmf() const;

  std::string dir_;
  std::string basename_;
  std::vector<Snapshot> snapshots_;
  std::size_t next_index_ = 0;
};

}  // namespace vb::io
