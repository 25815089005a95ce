#include "framework/io/time_series.hpp"

#include <hdf5.h>

#include <algorithm>
#include <limits>

#include "framework/core/errors.hpp"

namespace vb::io {
namespace {

constexpr const char* kTime = "time";

// Chunks along time of `chunk_rows` rows, but no bigger than 64 KiB, so a wide column (a void
// fraction frame per row) stays far inside HDF5's chunk cache and a short run's file stays small
// (the first chunk is allocated whole).
hsize_t chunk_length(std::size_t chunk_rows, std::size_t width) {
  const std::size_t cap = std::max<std::size_t>(1, (std::size_t(1) << 16) / (8 * width));
  return hsize_t(std::clamp<std::size_t>(chunk_rows, 1, cap));
}

H5Dataset create_extendible(Hid group, const std::string& name, std::size_t width,
                            std::size_t chunk_rows) {
  const int rank = width == 1 ? 1 : 2;
  const hsize_t dims[2] = {0, width};
  const hsize_t maxdims[2] = {H5S_UNLIMITED, width};
  const hsize_t chunk[2] = {chunk_length(chunk_rows, width), width};
  H5Dataspace space(H5Screate_simple(rank, dims, maxdims));
  H5PropList dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.id(), rank, chunk);
  // A row that is not (yet) written reads NaN rather than 0: a reader that opens the file while
  // a row is being appended, or after a full disk cut one short, can tell it from data.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  H5Pset_fill_value(dcpl.id(), H5T_NATIVE_DOUBLE, &nan);
  const Hid id =
      H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT);
  if (id < 0) throw_h5_error(group, "create dataset", name);
  return H5Dataset(id);
}

std::size_t width_of(const Dims& shape) { return shape.size() == 2 ? shape[1] : 1; }

void set_rows(Hid ds, std::size_t rows) {
  const Dims shape = dataset_shape(ds);
  const hsize_t dims[2] = {rows, width_of(shape)};
  if (H5Dset_extent(ds, dims) < 0) throw_h5_error(ds, "resize dataset", "");
}

void write_row(Hid ds, std::size_t row, std::size_t width, const double* values) {
  H5Dataspace file_space(H5Dget_space(ds));
  const hsize_t start[2] = {row, 0};
  const hsize_t count[2] = {1, width};
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hsize_t n = width;
  H5Dataspace mem_space(H5Screate_simple(1, &n, nullptr));
  if (H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem_space.id(), file_space.id(), H5P_DEFAULT, values) < 0)
    throw_h5_error(ds, "append a row to dataset", "");
}

}  // namespace

TimeSeriesWriter::TimeSeriesWriter(H5File& file, std::string group, H5Group g,
                                   std::size_t chunk_rows)
    : file_(&file), group_name_(std::move(group)), group_(std::move(g)), chunk_rows_(chunk_rows) {}

TimeSeriesWriter::TimeSeriesWriter(H5File& file, const std::string& group, std::size_t chunk_rows)
    : file_(&file), group_name_(object_path(file.id(), group)), chunk_rows_(chunk_rows) {
  if (link_exists(file.id(), group_name_))
    fail("already exists (reopen it to append to an existing series)");
  group_ = create_group(file.id(), group_name_, /*track_creation_order=*/true);
  time_ = create_extendible(group_.id(), kTime, 1, chunk_rows_);
  write_string_attribute(time_.id(), "units", "s");
  file.flush();
}

TimeSeriesWriter TimeSeriesWriter::reopen(H5File& file, const std::string& group) {
  const std::string path = object_path(file.id(), group);
  if (!link_exists(file.id(), path))
    throw RunError("time series '" + path + "' in " + file.path() + " does not exist");
  TimeSeriesWriter w(file, path, open_group(file.id(), path), 1024);
  if (!link_exists(w.group_.id(), kTime)) w.fail("has no 'time' dataset");
  w.time_ = open_dataset(w.group_.id(), kTime);
  std::size_t rows = dataset_shape(w.time_.id()).at(0);
  bool ragged = false;
  for (const std::string& name : list_members(w.group_.id())) {
    if (name == kTime) continue;
    H5Dataset ds = open_dataset(w.group_.id(), name);
    const Dims shape = dataset_shape(ds.id());
    if (shape.empty() || shape.size() > 2) w.fail("column '" + name + "' is not 1-D or 2-D");
    const std::string units =
        has_attribute(ds.id(), "units") ? read_string_attribute(ds.id(), "units") : "";
    ragged = ragged || shape[0] != rows;
    rows = std::min<std::size_t>(rows, shape[0]);
    w.columns_.push_back({name, units, width_of(shape)});
    w.datasets_.push_back(std::move(ds));
  }
  ragged = ragged || dataset_shape(w.time_.id()).at(0) != rows;
  if (ragged) w.resize_all(rows);  // a crash mid-append left a partial row behind
  w.rows_ = rows;
  return w;
}

void TimeSeriesWriter::add_column(const std::string& name, const std::string& units,
                                  std::size_t width) {
  if (rows_ > 0) fail("cannot add column '" + name + "' after rows were written");
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    fail("invalid column name '" + name + "'");
  if (name == kTime) fail("'time' is reserved for the time axis");
  if (width == 0) fail("column '" + name + "' has width 0");
  for (const Column& c : columns_)
    if (c.name == name) fail("column '" + name + "' is declared twice");
  H5Dataset ds = create_extendible(group_.id(), name, width, chunk_rows_);
  write_string_attribute(ds.id(), "units", units);
  columns_.push_back({name, units, width});
  datasets_.push_back(std::move(ds));
}

std::size_t TimeSeriesWriter::row_width() const {
  std::size_t n = 0;
  for (const Column& c : columns_) n += c.width;
  return n;
}

void TimeSeriesWriter::append(double time, const std::vector<double>& values) {
  if (values.size() != row_width())
    fail("append got " + std::to_string(values.size()) + " values, expected " +
         std::to_string(row_width()));
  // Columns first and time last: a row whose time is present is complete.
  const double* v = values.data();
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    set_rows(datasets_[c].id(), rows_ + 1);
    write_row(datasets_[c].id(), rows_, columns_[c].width, v);
    v += columns_[c].width;
  }
  set_rows(time_.id(), rows_ + 1);
  write_row(time_.id(), rows_, 1, &time);
  ++rows_;
  file_->flush();
}

void TimeSeriesWriter::truncate_after(double time) {
  const std::vector<double> times = read_double_dataset(group_.id(), kTime);
  // A NaN time marks a row that was never completed (the run died while appending it).
  const auto keep = std::size_t(
      std::find_if(times.begin(), times.end(), [&](double t) { return !(t <= time); }) - times.begin());
  if (keep == rows_) return;
  resize_all(keep);
  rows_ = keep;
  file_->flush();
}

void TimeSeriesWriter::resize_all(std::size_t rows) {
  set_rows(time_.id(), rows);
  for (const H5Dataset& ds : datasets_) set_rows(ds.id(), rows);
}

void TimeSeriesWriter::fail(const std::string& what) const {
  throw RunError("time series '" + group_name_ + "' in " + file_->path() + ": " + what);
}

}  // namespace vb::io
