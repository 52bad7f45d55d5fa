// The G-map clip prototype (bench/gmap_clip_map.h) against ImageMap's
// arrangement on the same paints over background: the same area and number
// of regions per label, both partitioning the screen.
#include <gtest/gtest.h>

#include "bench/gmap_clip_map.h"
#include "bench/gmap_clip_replay.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// Paints both maps, then compares them merged.
std::vector<std::string> compare_on(const std::vector<RecordedPaint>& paints, int width, int height, double cell,
                                    std::size_t gmap_paints = std::size_t(-1)) {
  ImageMap arrangement(width, height);
  GMapClip gmap(width, height, cell);
  for (std::size_t k = 0; k < paints.size(); ++k) {
    replay(arrangement, paints[k]);
    if (k < gmap_paints) replay(gmap, paints[k]);
  }
  EXPECT_TRUE(gmap.is_valid());
  const LabelSummary a = merged_summary(arrangement), g = merged_summary(gmap);
  EXPECT_TRUE(gmap.is_valid());
  return disagreements(a, g, width, height);
}

// A few overlapping polygons: neighbours sharing vertex objects and an
// edge, a T-junction, one inside a cell (a hole in the background), one
// across several cells, one wholly hidden, one along a grid line.
std::vector<RecordedPaint> small_scene() {
  const ExactPoint2 a(10, 10), b(50, 12), c(30, 40), d(60, 45);
  const ExactPoint2 mid(40, 26);  // on edge b-c: a T-junction
  return {
      {{a, b, c}, 0},
      {{b, d, c}, 1},                                                           // shares edge b-c
      {{mid, ExactPoint2(70, 20), ExactPoint2(75, 30)}, 2},                     // vertex on b-c
      {{ExactPoint2(100.5, 5.5), ExactPoint2(110.25, 6), ExactPoint2(104, 20)}, 3},  // inside cell (3, 0)
      {{ExactPoint2(20, 5), ExactPoint2(150, 8), ExactPoint2(140, 90), ExactPoint2(15, 80)}, 4},  // many cells
      {{ExactPoint2(30, 20), ExactPoint2(35, 20), ExactPoint2(33, 24)}, 5},     // under label 0: hidden
      {{ExactPoint2(160, 0), ExactPoint2(192, 64), ExactPoint2(160, 90)}, 6},   // along grid line x = 160, from the border
      {{ExactPoint2(128, 10), ExactPoint2(190, 10), ExactPoint2(128, 60)}, 7},  // along x = 128, over label 6
  };
}

TEST(GMapClip, AgreesWithTheArrangementOnSmallOverlaps) {
  const auto paints = small_scene();
  EXPECT_EQ(joined(compare_on(paints, 200, 100, 32)), "");
}

// Independently of the arrangement: two neighbours sharing an edge keep
// their exact areas, and three regions partition the screen.
TEST(GMapClip, NeighboursKeepTheirExactAreas) {
  const auto paints = small_scene();
  GMapClip gmap(200, 100, 32);
  replay(gmap, paints[0]);
  replay(gmap, paints[1]);
  ASSERT_TRUE(gmap.is_valid());
  gmap.merge_grid();
  const auto areas = gmap.areas();
  EXPECT_EQ(areas.at(0), ExactFT(580));  // ((50-10)(40-10) - (30-10)(12-10)) / 2
  EXPECT_EQ(areas.at(1), ExactFT(470));  // ((60-50)(40-12) + (45-12)(50-30)) / 2
  EXPECT_EQ(areas.at(GMapClip::kBackground), ExactFT(200 * 100 - 580 - 470));
  const auto regions = gmap.regions();
  EXPECT_EQ(regions.at(0), 1u);
  EXPECT_EQ(regions.at(1), 1u);
  EXPECT_EQ(regions.at(GMapClip::kBackground), 1u);
}

TEST(GMapClip, AgreesWithoutTheGrid) {
  const auto paints = small_scene();
  EXPECT_EQ(joined(compare_on(paints, 200, 100, 0)), "");
}

TEST(GMapClip, AHoleIsJoinedByOneFictiveEdge) {
  GMapClip gmap(100, 100, 0);
  gmap.paint({ExactPoint2(40, 40), ExactPoint2(60, 41), ExactPoint2(50, 60)}, 3);
  EXPECT_EQ(gmap.counters().bridges, 1u);
  EXPECT_TRUE(gmap.is_valid());
  const auto regions = gmap.regions();
  EXPECT_EQ(regions.at(GMapClip::kBackground), 1u);  // one 2-cell with a hole
  EXPECT_EQ(regions.at(3), 1u);
  EXPECT_EQ(gmap.areas().at(3), ExactFT(195));  // (20·20 - 10·1) / 2
}

TEST(GMapClip, TheComparisonSeesAMissingPaint) {
  const auto paints = small_scene();
  EXPECT_NE(joined(compare_on(paints, 200, 100, 32, paints.size() - 1)), "");
}

// The bunny's whole recorded sequence (about 1570 paints).
TEST(GMapClip, AgreesWithTheArrangementOnTheBunny) {
  const RecordedScene bunny = record_paints(test::data_path("scenes/bunny.json"));
  ASSERT_GT(bunny.paints.size(), 1000u);
  EXPECT_EQ(joined(compare_on(bunny.paints, bunny.width, bunny.height, 32)), "");
}

}  // namespace
}  // namespace faisceau
