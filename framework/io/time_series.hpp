#pragma once
// Row-by-row time series in HDF5: group /<group> holds an extendible 1-D `time` dataset and one
// extendible dataset per column (1-D, or (rows, width) for a multi-valued column), each with a
// `units` attribute. Every append is flushed, so a run that dies keeps all rows written so far
// and a reader that opens the file during the run sees every row appended before it opened; the
// time of a row is written after its columns, and a value not yet written reads NaN.
#include <cstddef>
#include <string>
#include <vector>

#include "framework/io/h5.hpp"

namespace vb::io {

class TimeSeriesWriter {
 public:
  struct Column {
    std::string name;
    std::string units;
    std::size_t width = 1;
  };

  // Creates `group` (it must not exist yet; parents are created) in `file`, which must stay
  // open for the writer's lifetime. `chunk_rows` sets the HDF5 chunk length along time.
  TimeSeriesWriter(H5File& file, const std::string& group, std::size_t chunk_rows = 256);

  // Reopens a series written earlier to keep appending (restart). Columns, their order and
  // units come from the file. If a crash left datasets with unequal lengths, all are cut back
  // to the shortest, so every remaining row is complete.
  static TimeSeriesWriter reopen(H5File& file, const std::string& group);

  // Declares a column; only allowed while the series has no rows.
  void add_column(const std::string& name, const std::string& units, std::size_t width = 1);

  // Appends one row: `values` holds every column's values, column after column, in the order
  // of declaration (row_width() numbers in all).
  void append(double time, const std::vector<double>& values);

  // Drops every row whose time is later than `time` or NaN (restart from an earlier checkpoint).
  void truncate_after(double time);

  std::size_t rows() const { return rows_; }
  std::size_t row_width() const;
  const std::vector<Column>& columns() const { return columns_; }
  const std::string& group_name() const { return group_name_; }

 private:
  TimeSeriesWriter(H5File& file, std::string group, H5Group g, std::size_t chunk_rows);
  void resize_all(std::size_t rows);
  [[noreturn]] void fail(const std::string& what) const;

  H5File* file_;
  std::string group_name_;
  H5Group group_;
  std::size_t chunk_rows_;
  H5Dataset time_;
  std::vector<Column> columns_;
  std::vector<H5Dataset> datasets_;  // parallel to columns_
  std::size_t rows_ = 0;
};

}  // namespace vb::io
