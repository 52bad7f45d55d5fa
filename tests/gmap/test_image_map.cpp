// The image map's construction-grid queries (coverage culling asks them).
#include <gtest/gtest.h>

#include "gmap/image_map.h"

namespace faisceau {
namespace {

ImageMap::Compare takes(int label) {
  return [label](int) {
    ImageMap::Comparison c;
    c.label = label;
    return c;
  };
}

std::vector<ExactPoint2> box(double x0, double y0, double x1, double y1) {
  return {ExactPoint2(x0, y0), ExactPoint2(x1, y0), ExactPoint2(x1, y1), ExactPoint2(x0, y1)};
}

TEST(ImageMapCells, CellShowsTellsWhichCellsStillShowALabel) {
  ImageMap map(70, 48, 16);  // 5 x 3 cells, the last column 6 px wide
  ASSERT_EQ(map.cells_x(), 5);
  ASSERT_EQ(map.cells_y(), 3);
  EXPECT_EQ(map.cell_size(), 16);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(map.cell_shows(i, j, ImageMap::kBackground)) << i << " " << j;

  // Cells (0,0) and (1,0) covered exactly, (2,0) three quarters, the thin
  // last column wholly, by two paints that meet along x = 66.
  map.paint(box(0, 0, 44, 16), takes(7));
  map.paint(box(62, 0, 66, 48), takes(8));
  map.paint(box(66, 0, 70, 48), takes(9));
  EXPECT_FALSE(map.cell_shows(0, 0, ImageMap::kBackground));
  EXPECT_FALSE(map.cell_shows(1, 0, ImageMap::kBackground));
  EXPECT_TRUE(map.cell_shows(2, 0, ImageMap::kBackground));
  EXPECT_TRUE(map.cell_shows(0, 0, 7));
  EXPECT_FALSE(map.cell_shows(0, 0, 8));
  EXPECT_TRUE(map.cell_shows(3, 1, ImageMap::kBackground));  // x in [48, 64): 62..64 painted only
  EXPECT_TRUE(map.cell_shows(3, 1, 8));
  for (int j = 0; j < 3; ++j) {
    EXPECT_FALSE(map.cell_shows(4, j, ImageMap::kBackground)) << j;
    EXPECT_TRUE(map.cell_shows(4, j, 8)) << j;
    EXPECT_TRUE(map.cell_shows(4, j, 9)) << j;
  }

  // A hole: a ring around the centre of cell (1, 1) leaves background in it.
  map.paint(box(16, 16, 32, 32), takes(5));
  EXPECT_FALSE(map.cell_shows(1, 1, ImageMap::kBackground));
  map.paint(box(20, 20, 28, 28), [](int) {
    ImageMap::Comparison c;
    c.label = ImageMap::kBackground;
    return c;
  });
  EXPECT_TRUE(map.cell_shows(1, 1, ImageMap::kBackground));
  EXPECT_TRUE(map.cell_shows(1, 1, 5));
  EXPECT_TRUE(map.is_valid());
}

}  // namespace
}  // namespace faisceau
