// Depth averaging and region selection for the paper's analysis (components/analysis).
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "components/analysis/field2d.hpp"

using namespace vb::analysis;

TEST(AnalysisField, PaperRegionSelectsThirtyOneRowsOfTwoMillimetreCells) {
  // The case's grid: 100 × 80 cells of 2 mm; z = 64–126 mm is cells 32..62 (64–66 … 124–126 mm).
  const Field2D f = Field2D::filled(100, 80, 0.0, 0.0, 0.002, 0.002);
  const CellBox b = cells_in(f, paper_region_of_interest());
  EXPECT_EQ(b.k_begin, 32);
  EXPECT_EQ(b.k_end, 63);
  EXPECT_EQ(b.rows(), 31);
  EXPECT_EQ(b.i_begin, 0);
  EXPECT_EQ(b.i_end, 100);
  EXPECT_EQ(b.count(), 3100u);
}

TEST(AnalysisField, RegionBoundsOnCellCentresAreInclusiveAndOutsideIsEmpty) {
  const Field2D f = Field2D::filled(10, 10, -0.01, 0.0, 0.002, 0.002);
  // Centres of x cells: -9, -7, …, 9 mm. [-7, 7] mm holds cells 1..8.
  const CellBox b = cells_in(f, Region{-1.0, 1.0, -0.007, 0.007});
  EXPECT_EQ(b.i_begin, 1);
  EXPECT_EQ(b.i_end, 9);
  EXPECT_TRUE(cells_in(f, Region{0.5, 0.6}).empty());
  EXPECT_TRUE(cells_in(f, Region{0.0101, 0.0109}).empty());  // between two centres
  EXPECT_THROW(crop(f, Region{0.5, 0.6}), std::invalid_argument);
}

TEST(AnalysisField, CropKeepsValuesAndMovesTheOrigin) {
  Field2D f = Field2D::filled(4, 5, 1.0, 2.0, 0.5, 0.25);
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 4; ++i) f(k, i) = 10 * k + i;
  const Field2D c = crop(f, Region{2.3, 2.9, 1.5, 3.0});  // z centres 2.375..2.875, x 1.75, 2.25, 2.75
  EXPECT_EQ(c.nz, 3);
  EXPECT_EQ(c.nx, 3);
  EXPECT_DOUBLE_EQ(c.x0, 1.5);
  EXPECT_DOUBLE_EQ(c.z0, 2.25);
  EXPECT_EQ(c(0, 0), 11.0);
  EXPECT_EQ(c(2, 2), 33.0);
}

TEST(AnalysisField, DepthAverageOfRawCellArrayIsTheMeanOverY) {
  const int nz = 3, ny = 4, nx = 5;
  std::vector<double> v(nz * ny * nx);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) v[(k * ny + j) * nx + i] = 100.0 * k + i + j;  // mean over j: +1.5
  const Field2D f = depth_average(v, nz, ny, nx, 0.0, 0.01, 0.002, 0.003);
  ASSERT_EQ(f.nx, nx);
  ASSERT_EQ(f.nz, nz);
  EXPECT_DOUBLE_EQ(f.z_centre(0), 0.0115);
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) EXPECT_DOUBLE_EQ(f(k, i), 100.0 * k + i + 1.5);
  EXPECT_THROW(depth_average(std::span(v).first(10), nz, ny, nx, 0, 0, 1, 1), std::invalid_argument);
}

TEST(AnalysisField, DepthAverageOfGridFieldUsesOwnedCellsOnly) {
  vb::GridSpec g;
  g.origin = Eigen::Vector3d(0.0, 0.0, 0.004);
  g.spacing = Eigen::Vector3d(0.002, 0.002, 0.002);
  g.cells = {6, 5, 4};
  g.halo = 1;
  vb::GridField field;
  field.allocate(g, 2, -1000.0);  // halo cells keep -1000 and must not leak into the mean
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        field(i, j, k, 0) = i + 10.0 * k + j;  // mean over j = 0..4: +2
        field(i, j, k, 1) = 7.0;
      }
  const Field2D f = depth_average(field, 0);
  ASSERT_EQ(f.nx, 6);
  ASSERT_EQ(f.nz, 4);
  EXPECT_DOUBLE_EQ(f.z0, 0.004);
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(f(k, i), i + 10.0 * k + 2.0);
  EXPECT_DOUBLE_EQ(depth_average(field, 1)(3, 5), 7.0);
  EXPECT_THROW(depth_average(field, 2), std::invalid_argument);
}
