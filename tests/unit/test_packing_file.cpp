// Particle files: CSV and HDF5 packings, with every bad row reported by file:line and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

TEST(PackingFile, ReadsThePeerScene) {
  const auto p = read_packing(std::string(VIBROBED_SOURCE_DIR) + "/../shared/peer-scene/packing.csv");
  EXPECT_EQ(p.size(), 21193u);
  EXPECT_EQ(p.diameter[0], 5e-4);
}

}  // namespace
}  // namespace vb
