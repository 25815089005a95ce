// HDF5 wrapper and time-series writer: round trips, error messages, restart appends.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "framework/core/errors.hpp"
#include "test_support.hpp"
#include "framework/io/h5.hpp"
#include "framework/io/time_series.hpp"

namespace fs = std::filesystem;
using namespace vb::io;

namespace {

using vb::test_support::TempDir;

class IoH5 : public ::testing::Test {
 protected:
  TempDir tmp;
};
class IoTimeSeries : public ::testing::Test {
 protected:
  TempDir tmp;
};

std::string error_of(const std::function<void()>& f) { return vb::test_support::error_of<vb::RunError>(f); }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

// ---- H5File -----------------------------------------------------------------------------------

TEST_F(IoH5, CreateFailsIfExistsUnlessTruncate) {
  const std::string path = tmp.file("a.h5");
  H5File::create(path).close();
  EXPECT_NE(error_of([&] { H5File::create(path); }).find("already exists"), std::string::npos);
  H5File f = H5File::create(path, /*truncate=*/true);
  EXPECT_TRUE(f.is_open());
  EXPECT_EQ(f.path(), path);
}

TEST_F(IoH5, OpenMissingOrInvalidFileNamesPath) {
  const std::string missing = tmp.file("missing.h5");
  EXPECT_NE(error_of([&] { H5File::open_read(missing); }).find(missing), std::string::npos);
  const std::string text = tmp.file("text.h5");
  std::ofstream(text) << "not hdf5\n";
  const std::string msg = error_of([&] { H5File::open_rw(text); });
  EXPECT_NE(msg.find(text), std::string::npos) << msg;
}

// What HDF5 1.10.8 reports for a full disk and a locked file (its H5FD_sec2 messages), and a
// message without details, made one readable line each.
TEST(IoH5Errors, ReadableMessageKeepsTheReasonAndDropsTheDump) {
  EXPECT_EQ(readable_hdf5_message(
                "file write failed: time = Thu Dec 17 09:33:18 2026\n, filename = 'r/probes.h5', "
                "file descriptor = 5, errno = 28, error message = 'No space left on device', buf = "
                "0x55be33a04928, total write size = 96, bytes this sub-write = 96, bytes actually "
                "written = 18446744073709551615, offset = 0"),
            "file write failed: No space left on device (errno 28)");
  EXPECT_EQ(readable_hdf5_message("unable to lock file, errno = 11, error message = 'Resource "
                                  "temporarily unavailable'"),
            "unable to lock file: Resource temporarily unavailable (errno 11)");
  EXPECT_EQ(readable_hdf5_message("unable to open file: name = 'x.h5', tent_flags = 0"),
            "unable to open file");
  EXPECT_EQ(readable_hdf5_message("object 'nothing' doesn't exist"), "object 'nothing' doesn't exist");
}

// The message stays one line; the whole stack is found again by any message that quotes it.
TEST_F(IoH5, ErrorStackIsKeptForTheLog) {
  const std::string text = tmp.file("text.h5");
  std::ofstream(text) << "not hdf5\n";
  const std::string msg = error_of([&] { H5File::open_read(text); });
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  const std::string stack = hdf5_error_stack_for("run stopped at t = 1 s: " + msg + " (wrapped)");
  EXPECT_NE(stack.find("H5Fopen"), std::string::npos) << stack;
  EXPECT_NE(stack.find("#000"), std::string::npos) << stack;
  EXPECT_GT(std::count(stack.begin(), stack.end(), '\n'), 3) << stack;
  EXPECT_EQ(hdf5_error_stack_for("an error that is not HDF5's"), "");
}

TEST(IoH5Errors, RetryRepeatsOnlyHdf5Errors) {
  int calls = 0;
  EXPECT_NO_THROW(retry_hdf5_read([&] {
    if (++calls < 3) throw vb::RunError("HDF5: cannot read dataset '/s/time' in x.h5: addr overflow");
  }));
  EXPECT_EQ(calls, 3);
  calls = 0;
  EXPECT_THROW(retry_hdf5_read([&] {
    ++calls;
    throw vb::RunError("HDF5: cannot open file 'x.h5': truncated file");
  }), vb::RunError);
  EXPECT_EQ(calls, 5);
  calls = 0;
  EXPECT_THROW(retry_hdf5_read([&] {
    ++calls;
    throw vb::RunError("x.h5: group 'map' holds no void_fraction frames");
  }), vb::RunError);
  EXPECT_EQ(calls, 1);
}

// Live reading across processes. The reader is plain HDF5 with its default settings, file
// locks included, as h5py and ParaView open files: it opens the file a writer of this layer
// holds open, sees every row appended so far, and while it holds two files open the writer
// keeps appending to one and reopens the other for writing (a field snapshot's pattern).
TEST_F(IoH5, AReaderWithLocksOpensWhatIsWrittenAndNeverBlocksTheWriter) {
  const std::string series = tmp.file("series.h5"), held = tmp.file("held.h5");
  H5File::create(held).close();
  int to_parent[2], to_child[2];
  ASSERT_EQ(pipe(to_parent), 0);
  ASSERT_EQ(pipe(to_child), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the writer
    char c = 0;
    try {
      H5File f = H5File::create(series);
      TimeSeriesWriter w(f, "s");
      w.add_column("a", "m");
      for (int r = 0; r < 3; ++r) w.append(r, {10.0 * r});
      if (write(to_parent[1], "A", 1) != 1 || read(to_child[0], &c, 1) != 1) _exit(4);
      for (int r = 3; r < 5; ++r) w.append(r, {10.0 * r});
      H5File h = H5File::open_rw(held);
      write_double_dataset(h.id(), "written_while_held", std::vector<double>{1, 2});
      h.close();
      f.close();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "writer: %s\n", e.what());
      _exit(3);
    }
    _exit(write(to_parent[1], "C", 1) == 1 ? 0 : 5);
  }
  char c = 0;
  ASSERT_EQ(read(to_parent[0], &c, 1), 1);
  const hid_t fs = H5Fopen(series.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t fh = H5Fopen(held.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(fs, 0);
  ASSERT_GE(fh, 0);
  EXPECT_EQ(read_double_dataset(fs, "/s/time"), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(read_double_dataset(fs, "/s/a"), (std::vector<double>{0, 10, 20}));
  ASSERT_EQ(write(to_child[1], "B", 1), 1);
  const bool done = read(to_parent[0], &c, 1) == 1 && c == 'C';
  int status = 0;
  waitpid(pid, &status, 0);
  H5Fclose(fs);
  H5Fclose(fh);
  ASSERT_TRUE(done && WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the writer failed";
  H5File f = H5File::open_read(series);
  EXPECT_EQ(read_double_dataset(f.id(), "/s/time"), (std::vector<double>{0, 1, 2, 3, 4}));
  H5File h = H5File::open_read(held);
  EXPECT_EQ(read_double_dataset(h.id(), "written_while_held"), (std::vector<double>{1, 2}));
}

TEST_F(IoH5, AttributesRoundTrip) {
  const std::string path = tmp.file("attrs.h5");
  {
    H5File f = H5File::create(path);
    H5Group g = create_group(f.id(), "/a/b");  // parents are created
    write_string_attribute(g.id(), "units", "m/s");
    write_string_attribute(g.id(), "empty", "");
    write_double_attribute(g.id(), "time", 0.1);
    write_doubles_attribute(g.id(), "origin", std::vector<double>{1, 2, 3});
    write_string_attribute(g.id(), "units", "Pa");  // replacing is allowed
    write_string_attribute(f.id(), "format", "test");
  }
  H5File f = H5File::open_read(path);
  H5Group g = open_group(f.id(), "/a/b");
  EXPECT_TRUE(has_attribute(g.id(), "units"));
  EXPECT_FALSE(has_attribute(g.id(), "nothing"));
  EXPECT_EQ(read_string_attribute(g.id(), "units"), "Pa");
  EXPECT_EQ(read_string_attribute(g.id(), "empty"), "");
  EXPECT_EQ(read_double_attribute(g.id(), "time"), 0.1);
  EXPECT_EQ(read_doubles_attribute(g.id(), "origin"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(read_string_attribute(f.id(), "format"), "test");
  const std::string msg = error_of([&] { read_double_attribute(g.id(), "nothing"); });
  EXPECT_NE(msg.find("nothing"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/a/b"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST_F(IoH5, NumericDatasetsRoundTripBitwise) {
  const std::string path = tmp.file("data.h5");
  const double nan_payload = std::bit_cast<double>(std::uint64_t(0x7ff800000000beefULL));
  const std::vector<double> v1 = {0.1, -0.0, std::numeric_limits<double>::denorm_min(),
                                  std::numeric_limits<double>::infinity(), nan_payload};
  const std::vector<double> v2 = {1, 2, 3, 4, 5, 6};
  const std::vector<std::int64_t> ints = {std::numeric_limits<std::int64_t>::min(), -1, 0,
                                          std::numeric_limits<std::int64_t>::max()};
  {
    H5File f = H5File::create(path);
    write_double_dataset(f.id(), "/g/v1", v1);
    write_double_dataset_2d(f.id(), "/g/v2", v2, 2, 3);
    write_int64_dataset(f.id(), "ints", ints);
    write_double_dataset(f.id(), "empty", std::vector<double>{});
  }
  H5File f = H5File::open_read(path);
  Dims shape;
  EXPECT_TRUE(same_bits(read_double_dataset(f.id(), "/g/v1", &shape), v1));
  EXPECT_EQ(shape, Dims{5});
  EXPECT_EQ(read_double_dataset(f.id(), "/g/v2", &shape), v2);
  EXPECT_EQ(shape, (Dims{2, 3}));
  EXPECT_EQ(read_int64_dataset(f.id(), "ints"), ints);
  EXPECT_TRUE(read_double_dataset(f.id(), "empty", &shape).empty());
  EXPECT_EQ(shape, Dims{0});
  // Integers read as doubles; doubles never silently read as integers.
  EXPECT_EQ(read_double_dataset(f.id(), "ints")[1], -1.0);
  EXPECT_NE(error_of([&] { read_int64_dataset(f.id(), "/g/v1"); }).find("/g/v1"),
            std::string::npos);
  EXPECT_EQ(dataset_shape(f.id(), "/g/v2"), (Dims{2, 3}));
}

TEST_F(IoH5, ShapeMustMatchValueCount) {
  H5File f = H5File::create(tmp.file("bad.h5"));
  const std::string msg =
      error_of([&] { write_double_dataset(f.id(), "x", std::vector<double>{1, 2, 3}, {2, 2}); });
  EXPECT_NE(msg.find("/x"), std::string::npos) << msg;
}

TEST_F(IoH5, StringDatasetsVariableAndFixed) {
  const std::string path = tmp.file("strings.h5");
  const std::vector<std::string> words = {"alpha", "", "a much longer string", "ü"};
  {
    H5File f = H5File::create(path);
    write_string_dataset(f.id(), "var", words, StringLayout::variable);
    write_string_dataset(f.id(), "fixed", words, StringLayout::fixed);
  }
  H5File f = H5File::open_read(path);
  EXPECT_EQ(read_string_dataset(f.id(), "var"), words);
  EXPECT_EQ(read_string_dataset(f.id(), "fixed"), words);
  H5Dataset ds = open_dataset(f.id(), "fixed");
  H5Type type(H5Dget_type(ds.id()));
  EXPECT_EQ(H5Tis_variable_str(type.id()), 0);
}

TEST_F(IoH5, ErrorsNameFileAndObject) {
  const std::string path = tmp.file("err.h5");
  H5File f = H5File::create(path);
  create_group(f.id(), "/g");
  H5Group g = open_group(f.id(), "/g");
  const std::string msg = error_of([&] { open_dataset(g.id(), "missing"); });
  EXPECT_NE(msg.find("/g/missing"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("open dataset"), std::string::npos) << msg;
}

TEST_F(IoH5, LinkExistsAndListing) {
  H5File f = H5File::create(tmp.file("list.h5"));
  write_double_dataset(f.id(), "/b/x", std::vector<double>{1});
  write_double_dataset(f.id(), "/a", std::vector<double>{1});
  write_double_dataset(f.id(), "/b/c/y", std::vector<double>{1});
  EXPECT_TRUE(link_exists(f.id(), "/b/c/y"));
  EXPECT_FALSE(link_exists(f.id(), "/nope/deeper/still"));  // missing parent is just "no"
  EXPECT_EQ(list_datasets(f.id()), (std::vector<std::string>{"a", "b/c/y", "b/x"}));
  H5Group b = open_group(f.id(), "b");
  EXPECT_EQ(list_datasets(b.id()), (std::vector<std::string>{"c/y", "x"}));
}

TEST_F(IoH5, HandlesAreMoveOnlyAndClose) {
  H5File f = H5File::create(tmp.file("h.h5"));
  H5Group g = create_group(f.id(), "g");
  const Hid id = g.id();
  H5Group moved = std::move(g);
  EXPECT_FALSE(g);
  EXPECT_EQ(moved.id(), id);
  moved.reset();
  EXPECT_LE(H5Iis_valid(id), 0);
}

// ---- TimeSeriesWriter -------------------------------------------------------------------------

TEST_F(IoTimeSeries, RoundTrip) {
  const std::string path = tmp.file("ts.h5");
  {
    H5File f = H5File::create(path);
    TimeSeriesWriter w(f, "probes", /*chunk_rows=*/2);  // several chunks for 5 rows
    w.add_column("pressure", "Pa");
    w.add_column("velocity", "m/s", 3);
    EXPECT_EQ(w.row_width(), 4u);
    for (int r = 0; r < 5; ++r) w.append(0.1 * r, {1.0 / (r + 1), r + 0.5, r + 0.25, -double(r)});
    EXPECT_EQ(w.rows(), 5u);
  }
  H5File f = H5File::open_read(path);
  Dims shape;
  const auto t = read_double_dataset(f.id(), "/probes/time", &shape);
  EXPECT_EQ(shape, Dims{5});
  for (int r = 0; r < 5; ++r) EXPECT_EQ(t[r], 0.1 * r);  // exact: stored bitwise
  const auto p = read_double_dataset(f.id(), "/probes/pressure", &shape);
  EXPECT_EQ(shape, Dims{5});
  for (int r = 0; r < 5; ++r) EXPECT_EQ(p[r], 1.0 / (r + 1));
  const auto v = read_double_dataset(f.id(), "/probes/velocity", &shape);
  EXPECT_EQ(shape, (Dims{5, 3}));
  for (int r = 0; r < 5; ++r) {
    EXPECT_EQ(v[3 * r + 0], r + 0.5);
    EXPECT_EQ(v[3 * r + 2], -double(r));
  }
  for (const char* ds : {"time", "pressure", "velocity"}) {
    H5Dataset d = open_dataset(f.id(), std::string("/probes/") + ds);
    EXPECT_TRUE(has_attribute(d.id(), "units")) << ds;
  }
  H5Dataset d = open_dataset(f.id(), "/probes/time");
  EXPECT_EQ(read_string_attribute(d.id(), "units"), "s");
  H5Dataset vel = open_dataset(f.id(), "/probes/velocity");
  EXPECT_EQ(read_string_attribute(vel.id(), "units"), "m/s");
}

TEST_F(IoTimeSeries, ReopenAndAppend) {
  const std::string path = tmp.file("ts.h5");
  {
    H5File f = H5File::create(path);
    TimeSeriesWriter w(f, "/monitors/bed");
    w.add_column("zeta", "m", 2);  // declared first, so first in every row
    w.add_column("alpha", "1");
    w.append(0.0, {1, 2, 3});
    w.append(0.5, {4, 5, 6});
  }
  {
    H5File f = H5File::open_rw(path);
    TimeSeriesWriter w = TimeSeriesWriter::reopen(f, "/monitors/bed");
    EXPECT_EQ(w.rows(), 2u);
    ASSERT_EQ(w.columns().size(), 2u);
    EXPECT_EQ(w.columns()[0].name, "zeta");  // declaration order, not alphabetical
    EXPECT_EQ(w.columns()[0].width, 2u);
    EXPECT_EQ(w.columns()[0].units, "m");
    EXPECT_EQ(w.columns()[1].name, "alpha");
    w.append(1.0, {7, 8, 9});
    EXPECT_NE(error_of([&] { w.add_column("late", "m"); }).find("late"), std::string::npos);
  }
  H5File f = H5File::open_read(path);
  EXPECT_EQ(read_double_dataset(f.id(), "/monitors/bed/time"), (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(read_double_dataset(f.id(), "/monitors/bed/zeta"),
            (std::vector<double>{1, 2, 4, 5, 7, 8}));
  EXPECT_EQ(read_double_dataset(f.id(), "/monitors/bed/alpha"), (std::vector<double>{3, 6, 9}));
}

TEST_F(IoTimeSeries, ReopenTrimsPartialRow) {
  const std::string path = tmp.file("ts.h5");
  {
    H5File f = H5File::create(path);
    TimeSeriesWriter w(f, "s");
    w.add_column("a", "m");
    w.add_column("b", "m");
    w.append(0.0, {1, 2});
    w.append(1.0, {3, 4});
    // Simulate a crash inside append: column `a` already has a third row, the rest do not.
    H5Dataset a = open_dataset(f.id(), "/s/a");
    const hsize_t three = 3;
    ASSERT_GE(H5Dset_extent(a.id(), &three), 0);
  }
  {
    H5File f = H5File::open_rw(path);
    TimeSeriesWriter w = TimeSeriesWriter::reopen(f, "s");
    EXPECT_EQ(w.rows(), 2u);
    w.append(2.0, {5, 6});
  }
  H5File f = H5File::open_read(path);
  EXPECT_EQ(read_double_dataset(f.id(), "/s/a"), (std::vector<double>{1, 3, 5}));
  EXPECT_EQ(read_double_dataset(f.id(), "/s/b"), (std::vector<double>{2, 4, 6}));
  EXPECT_EQ(read_double_dataset(f.id(), "/s/time"), (std::vector<double>{0, 1, 2}));
}

TEST_F(IoTimeSeries, TruncateAfterDropsLaterRows) {
  H5File f = H5File::create(tmp.file("ts.h5"));
  TimeSeriesWriter w(f, "s");
  w.add_column("a", "m", 2);
  for (int r = 0; r < 5; ++r) w.append(r, {double(r), double(-r)});
  w.truncate_after(2.5);
  EXPECT_EQ(w.rows(), 3u);
  w.append(3.0, {30, -30});
  EXPECT_EQ(read_double_dataset(f.id(), "/s/time"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(read_double_dataset(f.id(), "/s/a"), (std::vector<double>{0, 0, 1, -1, 2, -2, 30, -30}));
}

// A row a reader meets half-appended, or one a full disk cut short, reads NaN rather than a
// plausible 0, and a restart drops it.
TEST_F(IoTimeSeries, UnwrittenValuesReadNaNAndRestartDropsThem) {
  const std::string path = tmp.file("ts.h5");
  {
    H5File f = H5File::create(path);
    TimeSeriesWriter w(f, "s");
    w.add_column("a", "m");
    w.append(0.0, {1});
    w.append(1.0, {2});
    // As if the writer stopped after extending `time` for a third row and before writing it.
    H5Dataset t = open_dataset(f.id(), "/s/time");
    H5Dataset a = open_dataset(f.id(), "/s/a");
    const hsize_t three = 3;
    ASSERT_GE(H5Dset_extent(t.id(), &three), 0);
    ASSERT_GE(H5Dset_extent(a.id(), &three), 0);
  }
  {
    H5File f = H5File::open_read(path);
    const auto t = read_double_dataset(f.id(), "/s/time"), a = read_double_dataset(f.id(), "/s/a");
    ASSERT_EQ(t.size(), 3u);
    EXPECT_TRUE(std::isnan(t[2]) && std::isnan(a[2]));
  }
  H5File f = H5File::open_rw(path);
  TimeSeriesWriter w = TimeSeriesWriter::reopen(f, "s");
  w.truncate_after(1e9);
  EXPECT_EQ(w.rows(), 2u);
  w.append(2.0, {3});
  EXPECT_EQ(read_double_dataset(f.id(), "/s/a"), (std::vector<double>{1, 2, 3}));
}

TEST_F(IoTimeSeries, MisuseIsReported) {
  H5File f = H5File::create(tmp.file("ts.h5"));
  TimeSeriesWriter w(f, "s");
  w.add_column("a", "m");
  EXPECT_NE(error_of([&] { w.add_column("a", "m"); }).find("twice"), std::string::npos);
  EXPECT_NE(error_of([&] { w.add_column("time", "s"); }).find("reserved"), std::string::npos);
  EXPECT_NE(error_of([&] { w.add_column("x/y", "m"); }).find("invalid"), std::string::npos);
  const std::string msg = error_of([&] { w.append(0, {1, 2}); });
  EXPECT_NE(msg.find("expected 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/s"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { TimeSeriesWriter again(f, "s"); }).find("already exists"),
            std::string::npos);
  EXPECT_NE(error_of([&] { TimeSeriesWriter::reopen(f, "nothing"); }).find("does not exist"),
            std::string::npos);
}

// A process that dies without closing the file must leave every appended row readable.
TEST_F(IoTimeSeries, RowsSurviveAProcessThatDies) {
  const std::string path = tmp.file("ts.h5");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      H5File f = H5File::create(path);
      TimeSeriesWriter w(f, "s");
      w.add_column("a", "m");
      for (int r = 0; r < 3; ++r) w.append(r, {10.0 * r});
      _exit(0);  // no destructors, no H5Fclose: as if killed
    } catch (...) {
      _exit(3);
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  H5File f = H5File::open_read(path);
  EXPECT_EQ(read_double_dataset(f.id(), "/s/time"), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(read_double_dataset(f.id(), "/s/a"), (std::vector<double>{0, 10, 20}));
}

}  // namespace
