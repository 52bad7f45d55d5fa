// The image 2-G-map: holes joined by fictive edges, Euler's formula for the
// screen disc, regions read back from the 2-cells unchanged.
#include <gtest/gtest.h>

#include <algorithm>

#include "gmap/image_gmap.h"
#include "gmap/map_data.h"

namespace faisceau {
namespace {

using Ring = std::vector<glm::dvec2>;

Ring square(double x0, double y0, double x1, double y1, bool hole) {
  Ring r{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};  // positive shoelace area
  if (hole) std::reverse(r.begin(), r.end());
  return r;
}

// Rings compared as sets of directed edges: the starting vertex may differ.
std::vector<std::pair<std::pair<double, double>, std::pair<double, double>>> edges(const std::vector<Ring>& rings) {
  std::vector<std::pair<std::pair<double, double>, std::pair<double, double>>> out;
  for (const auto& r : rings)
    for (std::size_t k = 0; k < r.size(); ++k)
      out.push_back({{r[k].x, r[k].y}, {r[(k + 1) % r.size()].x, r[(k + 1) % r.size()].y}});
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ImageGMap, HolesAreJoinedByFictiveEdgesAndEulerHolds) {
  // A 10x10 screen: background with two holes, each a region; one of them
  // has a hole of its own holding a third region.
  std::vector<PlanarFace> faces;
  faces.push_back({-1, {square(0, 0, 10, 10, false), square(1, 1, 4, 4, true), square(6, 6, 9, 9, true)}});
  faces.push_back({7, {square(1, 1, 4, 4, false), square(2, 2, 3, 3, true)}});
  faces.push_back({8, {square(2, 2, 3, 3, false)}});
  faces.push_back({9, {square(6, 6, 9, 9, false)}});
  for (const auto& f : faces) {
    double area = 0;
    for (const auto& r : f.rings) area += ring_area(r);
    EXPECT_GT(area, 0);
  }
  const ImageGMap gmap(faces);
  std::vector<std::string> problems;
  EXPECT_TRUE(gmap.is_valid(&problems)) << (problems.empty() ? "" : problems[0]);
  const ImageGMapStats st = gmap.stats();
  EXPECT_EQ(st.faces, 4u);
  EXPECT_EQ(st.fictive_edges, 3u);  // one per hole
  EXPECT_EQ(st.euler(), 1);        // V - E + F for a disc
  EXPECT_EQ(st.vertices, 16u);
  EXPECT_EQ(st.edges, 16u + 3u);
  EXPECT_EQ(st.darts, 4 * st.edges - 2 * 4);  // the 4 border edges have one side

  // Read back: the same labels with the same rings, fictive edges gone.
  std::vector<PlanarFace> back = gmap.faces();
  ASSERT_EQ(back.size(), faces.size());
  for (const auto& f : faces) {
    const auto it = std::find_if(back.begin(), back.end(), [&](const PlanarFace& b) { return b.label == f.label; });
    ASSERT_NE(it, back.end());
    EXPECT_EQ(edges(it->rings), edges(f.rings)) << "label " << f.label;
    EXPECT_GT(ring_area(it->rings[0]), 0);  // the outer ring first
  }
}

TEST(ImageGMap, HoleTouchingTheOuterRingNeedsNoBridge) {
  // A triangle region whose corner touches the background's border: the
  // background's boundary passes that vertex twice, no fictive edge.
  // Its boundary, split where it passes (2, 0) twice as the map writer
  // does: an outer ring and a hole touching it.
  std::vector<PlanarFace> faces;
  faces.push_back({-1, {{{0, 0}, {2, 0}, {4, 0}, {4, 4}, {0, 4}}, {{2, 0}, {1, 2}, {3, 2}}}});
  faces.push_back({5, {{{2, 0}, {3, 2}, {1, 2}}}});
  const ImageGMap gmap(faces);
  std::vector<std::string> problems;
  EXPECT_TRUE(gmap.is_valid(&problems)) << (problems.empty() ? "" : problems[0]);
  EXPECT_EQ(gmap.stats().fictive_edges, 0u);
  EXPECT_EQ(gmap.stats().euler(), 1);
  for (const auto& f : gmap.faces()) {
    double area = 0;
    for (const auto& r : f.rings) area += ring_area(r);
    EXPECT_DOUBLE_EQ(area, f.label == 5 ? 2.0 : 14.0);
  }
}

}  // namespace
}  // namespace faisceau
