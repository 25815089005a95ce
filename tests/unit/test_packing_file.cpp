// Particle files: CSV and HDF5 packings, with every bad row reported by file:line and column.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "components/particles/packing/packing_file.hpp"
#include "framework/core/errors.hpp"
#include "test_support.hpp"

namespace vb {
namespace {

using test_support::error_of;

TEST(PackingFile, CsvWithHeaderAnyColumnOrderAndKind) {
  auto p = parse_packing_csv("# comment\nd,z,y,x,kind\n5e-4,1,2,3,0\n\n4e-4,4,5,6,1\n", "t.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.position[0], Eigen::Vector3d(3, 2, 1));
  EXPECT_EQ(p.diameter[1], 4e-4);
  EXPECT_EQ(p.kind[1], 1);
}

// As a spreadsheet saves "CSV UTF-8" on Windows: a byte-order mark and CRLF line ends. It reads
// as the same file without them; UTF-16 is refused with a message that says what to do.
TEST(PackingFile, CsvWithByteOrderMarkAndCrlf) {
  const auto p = parse_packing_csv("\xEF\xBB\xBFx,y,z,d\r\n1,2,3,5e-4\r\n4,5,6,4e-4\r\n", "bom.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.position[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.position[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(p.diameter[0], 5e-4);
  EXPECT_EQ(p.diameter[1], 4e-4);
  // Only at the very start: a mark inside a header cell is still a wrong column name.
  EXPECT_NE(error_of([] { parse_packing_csv("x,y,\xEF\xBB\xBFz,d\n1,2,3,5e-4\n", "mid.csv"); })
                .find("mid.csv:1: header has no column 'z'"),
            std::string::npos);
  const std::string utf16("\xFF\xFEx\0,\0y\0", 9);
  EXPECT_NE(error_of([&] { parse_packing_csv(utf16, "u16.csv"); }).find("u16.csv:1: the file is UTF-16 text"),
            std::string::npos);
}

TEST(PackingFile, ReadsAByteOrderMarkedFile) {
  const test_support::TempDir tmp;
  const std::string path = tmp.file("bom.csv");
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBF# poured bed\nx,y,z,d,kind\n0.001,0.002,0.003,5e-4,1\n";
  const auto p = read_packing(path);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.position[0], Eigen::Vector3d(0.001, 0.002, 0.003));
  EXPECT_EQ(p.kind[0], 1);
}

TEST(PackingFile, EveryBadRowNamedWithLineAndColumn) {
  const auto msg = error_of([] { parse_packing_csv("x,y,z,d\n1,2,3,-1\n1,abc,3,0.1\n1,2,3\n1,2,nan,1e-3\n", "bad.csv"); });
  EXPECT_NE(msg.find("4 problems in particle file bad.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.csv:2: d: diameter must be positive"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.csv:3: y: expected a number, found 'abc'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.csv:4: d: expected a number, found '<missing>'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.csv:5: position is not finite"), std::string::npos) << msg;
}

TEST(PackingFile, MissingHeaderColumnAndMissingFile) {
  EXPECT_NE(error_of([] { parse_packing_csv("x,y,d\n1,2,3\n", "h.csv"); }).find("h.csv:1: header has no column 'z'"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_packing("/nonexistent/p.csv"); }).find("particle file not found"), std::string::npos);
  EXPECT_NE(error_of([] { parse_packing_csv("", "e.csv"); }).find("no header line"), std::string::npos);
}

TEST(PackingFile, CsvAndHdf5RoundTripBitwise) {
  Packing p;
  for (int i = 0; i < 50; ++i) {
    p.position.emplace_back(0.1 * i / 3.0, 1e-3 / (i + 1), 2.0 / 7.0 * i);
    p.diameter.push_back(4e-4 + 1e-6 * i / 3.0);
    p.kind.push_back(std::uint8_t(i % 2));
  }
  const auto dir = std::filesystem::temp_directory_path();
  const auto csv = (dir / "vb_packing_rt.csv").string(), h5 = (dir / "vb_packing_rt.h5").string();
  write_packing_csv(csv, p);
  write_packing_h5(h5, p);
  for (const auto& path : {csv, h5}) {
    const auto q = read_packing(path);
    ASSERT_EQ(q.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(q.position[i], p.position[i]);
      EXPECT_EQ(q.diameter[i], p.diameter[i]);
      EXPECT_EQ(q.kind[i], p.kind[i]);
    }
  }
  std::filesystem::remove(csv);
  std::filesystem::remove(h5);
}

// Which filters a dataset was stored with (HDF5's own record of the pipeline, not our writer's).
std::vector<H5Z_filter_t> filters_of(const std::string& file, const char* dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  std::vector<H5Z_filter_t> out;
  for (int i = 0, n = H5Pget_nfilters(dcpl); i < n; ++i) {
    unsigned flags = 0, cd[8];
    std::size_t ncd = 8;
    out.push_back(H5Pget_filter2(dcpl, unsigned(i), &flags, &ncd, cd, 0, nullptr, nullptr));
  }
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

// Pours write HDF5 packings shuffled and deflated, so a settled bed is a fraction of its raw size
// (the round trip above shows the values survive bitwise). Reference: the raw size, 5 columns of
// 8 bytes per particle, and the filter list HDF5 reports.
TEST(PackingFile, Hdf5PackingIsCompressed) {
  Packing p;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 40; ++i) {
        p.position.emplace_back(2.5e-4 + 5e-4 * i + 1e-6 * ((i * 7 + j) % 13), 2.5e-4 + 5e-4 * j, 2.5e-4 + 4.3e-4 * k);
        p.diameter.push_back(5e-4);
        p.kind.push_back(0);
      }
  const auto h5 = (std::filesystem::temp_directory_path() / "vb_packing_deflate.h5").string();
  write_packing_h5(h5, p);
  const std::vector<H5Z_filter_t> expected = {H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE};
  for (const char* name : {"x", "y", "z", "d", "kind"}) EXPECT_EQ(filters_of(h5, name), expected) << name;
  EXPECT_LT(std::filesystem::file_size(h5), 0.6 * 5 * 8 * p.size());
  std::filesystem::remove(h5);
}

// The DEM throughput scene as the repository keeps it (pipelines/dem/packings/peer_scene.h5,
// docs/CASE.md): the references are the scene's description - 21,193 beads of 0.5 mm in a
// 20 x 10 mm box resting on z = 0, a bed about 12 mm deep at a packing fraction of about 0.595 -
// and rows of the original CSV (first and last line, as text), which the stored doubles must equal
// bitwise, since the CSV reader's strtod and the conversion both round correctly.
TEST(PackingFile, ReadsThePeerScene) {
  const std::string path = std::string(VIBROBED_SOURCE_DIR) + "/pipelines/dem/packings/peer_scene.h5";
  const auto p = read_packing(path);
  ASSERT_EQ(p.size(), 21193u);
  EXPECT_EQ(filters_of(path, "x"), (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE}));
  EXPECT_EQ(p.position.front(), Eigen::Vector3d(6.641190000e-04, 2.468330000e-04, 2.462250000e-04));
  EXPECT_EQ(p.position.back(), Eigen::Vector3d(9.445000000e-03, 9.504780000e-03, 1.205150000e-02));
  Eigen::Vector3d lo = p.position[0], hi = p.position[0];
  double solid = 0.0;
  std::vector<double> z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.diameter[i], 5e-4) << "row " << i;
    EXPECT_EQ(p.kind[i], 0) << "row " << i;
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
    z.push_back(p.position[i].z());
    solid += std::numbers::pi / 6.0 * std::pow(p.diameter[i], 3);
  }
  // Every bead inside the box, none below the floor (centres at least a radius from each wall,
  // within the small overlaps of a settled Hertz bed).
  const double r = 2.5e-4, slack = 2e-5;
  EXPECT_GE(lo.x(), r - slack);
  EXPECT_GE(lo.y(), r - slack);
  EXPECT_GE(lo.z(), r - slack);
  EXPECT_LE(hi.x(), 0.02 - r + slack);
  EXPECT_LE(hi.y(), 0.01 - r + slack);
  // About 12 mm deep: the top of the highest bead. The solid fraction of the bed below its loose
  // top layer (up to the 99th percentile of the centre heights) near 0.595.
  EXPECT_NEAR(hi.z() + r, 0.012, 0.0005);
  std::nth_element(z.begin(), z.begin() + std::ptrdiff_t(0.99 * z.size()), z.end());
  const double surface = z[std::size_t(0.99 * z.size())];
  EXPECT_NEAR(solid / (0.02 * 0.01 * surface), 0.595, 0.01);
}

}  // namespace
}  // namespace vb
