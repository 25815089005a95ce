#pragma once
// Particle snapshots: <dir>/<basename>.h5 holds one group per snapshot (/snapshot_000000, ...)
// with attributes `time`, `step` and `count`, one dataset per column, shape (count) or
// (count, 3), each with a `units` attribute, and `vertices` (0 .. count-1, the Polyvertex point
// list); <dir>/<basename>.xmf is an XDMF 3 temporal
// collection of Polyvertex grids over them (ParaView's XDMF readers open it directly); optionally
// <dir>/<basename>.dump holds the same frames as LAMMPS-style dump text (OVITO reads it).
//
// The .h5 is opened and closed around each snapshot and flushed before it is closed, the .dump is
// appended and flushed frame by frame, and the .xmf is rewritten atomically after each snapshot,
// so between snapshots every file is complete and other programs can read it while a run writes.
// A group's `count` attribute is written last: a group without it was cut short by a crash and is
// dropped on reopening, as is a dump frame without all its lines.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace vb::io {

struct ParticleColumn {
  std::string name;   // dataset and XDMF attribute name
  std::string units;  // SI, stored as the dataset's `units` attribute
  int width = 1;      // 1 (scalar) or 3 (vector)
  bool integer = false;              // stored as int64 (`whole`), else as float64 (`real`)
  std::vector<double> real;          // count * width values, particle after particle
  std::vector<std::int64_t> whole;
  // The column names in the dump text, one per component (empty: not in the dump), an offset
  // added to integer values there (LAMMPS atom types start at 1) and a factor on float values
  // (OVITO sizes spheres by a `radius` column; the .h5 keeps the diameter).
  std::vector<std::string> dump_names;
  std::int64_t dump_offset = 0;
  double dump_scale = 1.0;
};

struct ParticleFrame {
  double time = 0.0;
  std::int64_t step = 0;  // the dump's TIMESTEP (an integer step count)
  std::size_t count = 0;
  // The first column is the geometry: "position", width 3, float.
  std::vector<ParticleColumn> columns;
  // The dump's BOX BOUNDS.
  Eigen::Vector3d box_lo = Eigen::Vector3d::Zero(), box_hi = Eigen::Vector3d::Zero();
};

class ParticleSnapshotWriter {
 public:
  enum class Mode {
    create,     // fail if <basename>.h5 exists
    overwrite,  // start fresh files, replacing old output
    append,     // keep the snapshots with time <= keep_until and add after them (restart)
  };

  // `lammps_dump` also writes <basename>.dump. In append mode, snapshots later than `keep_until`
  // (written by a run that died after its last checkpoint) are removed from the .h5 and the .dump
  // so the appended ones continue them; a missing file is started afresh.
  ParticleSnapshotWriter(std::string dir, std::string basename, Mode mode, bool lammps_dump,
                         double keep_until = std::numeric_limits<double>::infinity());

  void write(const ParticleFrame& frame);

  std::size_t count() const { return snapshots_.size(); }
  std::string h5_path() const;
  std::string xmf_path() const;
  std::string dump_path() const;

 private:
  struct ColumnInfo {
    std::string name, units;
    int width = 1;
    bool integer = false;
  };
  struct Snapshot {
    std::string group;
    double time = 0.0;
    std::size_t count = 0;
    std::vector<ColumnInfo> columns;
  };

  void load_existing(double keep_until);
  void truncate_dump(double keep_until) const;
  void write_dump(const ParticleFrame& frame) const;
  void write_xmf() const;

  std::string dir_, basename_;
  bool dump_ = false;
  std::vector<Snapshot> snapshots_;
  std::size_t next_index_ = 0;
};

}  // namespace vb::io
