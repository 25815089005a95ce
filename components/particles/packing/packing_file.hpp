#pragma once
// Initial particle packings from files: how packings from other codes come in (MFiX writes
// particle_input.dat; our own pours write the same columns). Formats:
//  - CSV with a header naming the columns x, y, z, d (metres) and an optional kind
//    (0 = free, 1 = prescribed); other columns are ignored. Blank lines and lines starting with
//    '#' are skipped.
//  - HDF5 with 1-D datasets /x, /y, /z, /d and optionally /kind, any numeric type, compressed or
//    not (write_packing_h5 shuffles and deflates; HDF5 undoes any filter it has on reading).
// Every problem (missing column, unreadable number, NaN, non-positive diameter) is reported as
// file:line: column: message, all of them in one pass.
#include <string>

#include "framework/data/packing.hpp"

namespace vb {

Packing read_packing(const std::string& path);
Packing parse_packing_csv(const std::string& text, const std::string& name);
void write_packing_csv(const std::string& path, const Packing& p);
void write_packing_h5(const std::string& path, const Packing& p);

}  // namespace vb
