// Coverage culling: a piece hidden by several faces together, none of
// whose beams holds it, is culled by the covered cells, and the map stays
// the exact ray cast's.
#include <gtest/gtest.h>

#include "gmap/scene_map.h"
#include "support/reference_map_checks.h"
#include "visibility/direct_visibility.h"

namespace faisceau {
namespace {

using namespace reference;

// A wall of two quads meeting at x = 0 fills the 64x48 view from z = 4;
// a triangle across the seam at depth z.
Scene wall_and_triangle(double z) {
  const std::string t = std::to_string(z);
  return scene_from_json(
      R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_y_deg": 60, "width": 64, "height": 48},
          "materials": {"m": {"color": [1, 1, 1]}},
          "objects": [{"name": "wall", "material": "m", "polygons": [
                         [[-10,-10,0],[0,-10,0],[0,10,0],[-10,10,0]], [[0,-10,0],[10,-10,0],[10,10,0],[0,10,0]]]},
                      {"name": "triangle", "material": "m", "polygons": [
                         [[-1,-1,)" + t + "],[1,-1," + t + "],[0,1," + t + "]]]}]}");
}

struct Result {
  VisibilityStats stats;
  LabelReport labels;
  std::size_t triangle_regions = 0;
};

Result run(const Scene& scene) {
  const SceneMap scene_map{Scene(scene)};
  DirectVisibility visibility = compute_direct_visibility(scene_map, 64, 48);
  Result out;
  out.stats = visibility.stats;
  const MapData map = direct_map_data(scene_map, visibility, 64, 48);
  out.labels = check_labels(map, ReferenceRayCast(scene, 64, 48));
  for (const Region& r : map.regions) out.triangle_regions += !r.path.empty() && r.path[0].face == 2;
  return out;
}

// (The eye's view runs in tiles: the counts are per piece and tile, and the
// triangle across the middle of the screen meets several tiles.)
TEST(Coverage, CullsWhatTwoFacesHideTogether) {
  const Result behind = run(wall_and_triangle(-1));
  EXPECT_GT(behind.stats.culled_by_coverage, 0u);
  EXPECT_EQ(behind.stats.culled_by_beams, 0u);  // neither quad's beam holds the triangle
  EXPECT_EQ(behind.triangle_regions, 0u);
  EXPECT_TRUE(behind.labels.valid);
  EXPECT_TRUE(behind.labels.far.empty()) << behind.labels.mismatch_text();

  // In front of the wall it is painted, not culled: painted in every tile
  // the behind case culled it from (where it holds a cell, the wall's piece
  // there may be culled instead).
  const Result front = run(wall_and_triangle(1));
  EXPECT_GE(front.stats.painted + front.stats.culled_by_coverage,
            behind.stats.painted + behind.stats.culled_by_coverage);
  EXPECT_GT(front.stats.painted, behind.stats.painted);
  EXPECT_EQ(front.triangle_regions, 1u);
  EXPECT_TRUE(front.labels.far.empty()) << front.labels.mismatch_text();
}

TEST(Coverage, NeverCullsWhereTheWallLeavesBackground) {
  // The wall's right quad moved back behind the triangle: the cells at the
  // right of the screen still show background until the quad is painted,
  // and the triangle, nearer than it, must show over it.
  Scene scene = scene_from_json(
      R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_y_deg": 60, "width": 64, "height": 48},
          "materials": {"m": {"color": [1, 1, 1]}},
          "objects": [{"name": "wall", "material": "m", "polygons": [
                         [[-10,-10,0],[0,-10,0],[0,10,0],[-10,10,0]], [[0,-10,-2],[10,-10,-2],[10,10,-2],[0,10,-2]]]},
                      {"name": "triangle", "material": "m", "polygons": [[[-1,-1,-1],[1,-1,-1],[0,1,-1]]]}]})");
  // Tiles that see only the left quad there may cull it; the others must not.
  const Result r = run(scene);
  EXPECT_EQ(r.triangle_regions, 1u);
  EXPECT_TRUE(r.labels.far.empty()) << r.labels.mismatch_text();
}

}  // namespace
}  // namespace faisceau
