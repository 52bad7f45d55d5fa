// Edge kinds (visibility/visible_edges.h): from the 3-G-map's sewing of the
// faces on the two sides, whichever piece of a split polygon a side's label
// names, and on whole maps.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "gmap/scene_map.h"
#include "support/reference_map_checks.h"
#include "support/test_support.h"
#include "visibility/direct_visibility.h"
#include "visibility/visible_edges.h"

namespace faisceau {
namespace {

using namespace reference;

// One object: a non-planar quad (split into two triangles, source 0) and a
// planar quad (source 1) sharing the edge (1,0,0)-(1,1,0.2).
Scene split_quad_and_neighbour() {
  return scene_from_json(
      R"({"camera": {"eye": [1, 0.5, 5], "look_at": [1, 0.5, 0], "fov_y_deg": 40, "width": 64, "height": 48},
          "materials": {"m": {"color": [1, 1, 1]}},
          "objects": [{"name": "o", "material": "m", "polygons": [
                         [[0,0,0],[1,0,0],[1,1,0.2],[0,1,0]], [[1,0,0],[2,0,0],[2,1,0.2],[1,1,0.2]]]}]})");
}

bool has_corner(const Scene& s, int face, const Vec3& p) {
  for (std::uint32_t k = 0; k < s.faces[face].corner_count; ++k)
    if (s.corner(s.faces[face], k) == p) return true;
  return false;
}

// A region shows a source polygon and keeps one of its pieces' labels,
// whichever painting and merging left: the shared edge is a crease from
// either piece, not only from the one it bounds.
TEST(VisibleEdges, CreaseFromEitherPieceOfASplitPolygon) {
  const SceneMap map(split_quad_and_neighbour());
  const Scene& s = map.scene();
  ASSERT_EQ(s.faces.size(), 3u);
  ASSERT_EQ(s.faces[0].source, 0);
  ASSERT_EQ(s.faces[1].source, 0);
  ASSERT_EQ(s.faces[2].source, 1);
  const Vec3 p(1, 0, 0), q(1, 1, 0.2);
  const int bounding = has_corner(s, 0, p) && has_corner(s, 0, q) ? 0 : 1;
  const int other_piece = 1 - bounding;
  ASSERT_FALSE(has_corner(s, other_piece, p) && has_corner(s, other_piece, q));
  const CameraFrame camera(s.camera, 64, 48);
  LabelledEdge e;
  ASSERT_TRUE(camera.project_approx(p, e.a.x, e.a.y));
  ASSERT_TRUE(camera.project_approx(q, e.b.x, e.b.y));
  e.right = 2;
  for (const int piece : {bounding, other_piece}) {
    e.left = piece;
    // Both faces' planes are one (normal (0, -0.2, 1)): a crease only at a crease angle of 0.
    EXPECT_EQ(edge_kinds(map, camera, {e}, 0).front(), EdgeKind::crease) << "left label: piece " << piece;
    EXPECT_EQ(edge_kinds(map, camera, {e}).front(), std::nullopt) << "left label: piece " << piece;
  }
  // Against the background the quad's outline is a boundary (no face of
  // the object shares it), from either piece too.
  const Vec3 r(0, 0, 0);
  LabelledEdge outline;
  ASSERT_TRUE(camera.project_approx(r, outline.a.x, outline.a.y));
  ASSERT_TRUE(camera.project_approx(p, outline.b.x, outline.b.y));
  outline.right = ImageMap::kBackground;
  for (const int piece : {0, 1}) {
    outline.left = piece;
    EXPECT_EQ(edge_kinds(map, camera, {outline}).front(), EdgeKind::boundary) << "left label: piece " << piece;
  }
}

// A closed convex polyhedron seen from outside: every edge between two of
// its faces is a crease, every edge against the background a silhouette.
TEST(VisibleEdges, ClosedPolyhedronHasCreasesInsideAndSilhouettesAround) {
  const Scene scene = scene_from_json(
      R"({"camera": {"eye": [3, 2.5, 4], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 96, "height": 72},
          "materials": {"m": {"color": [1, 1, 1]}},
          "objects": [{"name": "cube", "material": "m", "backfaces": "culled", "mesh": "../meshes/ch-C-cube.obj"}]})");
  const SceneMap scene_map{Scene(scene)};
  DirectVisibility visibility = compute_direct_visibility(scene_map, 96, 72);
  const MapData map = direct_map_data(scene_map, visibility, 96, 72);
  ASSERT_TRUE(map.edges.has_value());
  std::map<int, bool> background;  // region id -> shows the background
  for (const Region& r : map.regions) background[r.id] = r.path.empty();
  std::map<EdgeKind, int> count;
  for (const MapEdge& e : *map.edges) {
    ++count[e.kind];
    if (e.left < 0 || e.right < 0) {  // the screen border
      EXPECT_EQ(e.kind, EdgeKind::screen);
      continue;
    }
    EXPECT_EQ(e.kind, background[e.left] || background[e.right] ? EdgeKind::silhouette : EdgeKind::crease);
  }
  EXPECT_EQ(count[EdgeKind::crease], 3);  // three faces seen, meeting at a corner
  EXPECT_EQ(count[EdgeKind::silhouette], 6);
  EXPECT_EQ(count[EdgeKind::screen], 4);
}

std::map<EdgeKind, int> kind_counts(const MapData& map) {
  std::map<EdgeKind, int> count;
  for (const MapEdge& e : *map.edges) ++count[e.kind];
  return count;
}

double stat(const MapData& map, const std::string& name) {
  for (const auto& [key, value] : map.stats)
    if (key == name) return value;
  ADD_FAILURE() << "no stat " << name;
  return -1;
}

// The crease angle: the strip's five shared edges (10 degrees between the
// normals) are creases below 10 degrees, no edges at all from 10 on (the
// default 30 included), whichever way each quad is oriented; its outline
// stays 14 boundary edges.
TEST(VisibleEdges, SharedEdgesBelowTheCreaseAngleAreNoEdges) {
  for (const auto& flipped : {std::vector<bool>(6, false), std::vector<bool>{false, true, false, false, true, true}}) {
    const SceneMap scene_map(scene_from_json(test::folded_strip(flipped)));
    for (const double angle : {0.0, 9.9, 10.1, kDefaultCreaseAngle, 180.0}) {
      VisibilityOptions options;
      options.crease_angle = angle;
      DirectVisibility visibility = compute_direct_visibility(scene_map, 160, 120, options);
      const MapData map = direct_map_data(scene_map, visibility, 160, 120);
      ASSERT_TRUE(map.edges.has_value());
      ASSERT_EQ(map.regions.size(), 7u);  // six quads and the background
      const auto count = kind_counts(map);
      const int creases = angle < 10 ? 5 : 0;
      const std::string where = "crease angle " + std::to_string(angle) + (flipped[1] ? ", some quads flipped" : "");
      EXPECT_EQ(count.count(EdgeKind::crease) ? count.at(EdgeKind::crease) : 0, creases) << where;
      EXPECT_EQ(stat(map, "smooth_edges"), 5 - creases) << where;
      EXPECT_EQ(count.at(EdgeKind::boundary), 14) << where;
      EXPECT_EQ(count.at(EdgeKind::screen), 4) << where;
      EXPECT_EQ(map.edges->size(), std::size_t(creases + 18)) << where;
      EXPECT_EQ(map.crease_angle, angle) << where;
    }
  }
}

// Two quads crossing along x = 0: the square A in z = 0, the quad B in
// z = x / 2, in front of A for x > 0. Where they cross, one intersection
// edge; B's outline in front of A stays a boundary (a lone polygon's
// outline), not an intersection because the faces cross elsewhere.
TEST(VisibleEdges, IntersectionOnlyAlongTheLineWhereTheFacesCross) {
  const Scene scene = scene_from_json(
      R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 96, "height": 96},
          "materials": {"m": {"color": [1, 1, 1]}},
          "objects": [{"name": "a", "material": "m", "polygons": [[[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]]},
                      {"name": "b", "material": "m",
                       "polygons": [[[-0.8, -0.5, -0.4], [0.8, -0.5, 0.4], [0.8, 0.5, 0.4], [-0.8, 0.5, -0.4]]]}]})");
  const SceneMap scene_map{Scene(scene)};
  DirectVisibility visibility = compute_direct_visibility(scene_map, 96, 96);
  const MapData map = direct_map_data(scene_map, visibility, 96, 96);
  ASSERT_TRUE(map.edges.has_value());
  std::map<EdgeKind, int> between;  // edges between a region of A and one of B
  for (const MapEdge& e : *map.edges) {
    if (e.left < 0 || e.right < 0) continue;
    const auto& l = map.regions[std::size_t(e.left)].path, &r = map.regions[std::size_t(e.right)].path;
    if (!l.empty() && !r.empty() && l[0].object != r[0].object) ++between[e.kind];
  }
  EXPECT_EQ(between, (std::map<EdgeKind, int>{{EdgeKind::boundary, 3}, {EdgeKind::intersection, 1}}));
}

// A polygon of many corners (a 3000-gon: past the linear searches, which
// made its map quadratic in them): the fast paths give the exact area and
// a boundary edge all round its outline.
TEST(VisibleEdges, PolygonOfThousandsOfCornersIsOneRegionWithItsBoundary) {
  const int n = 3000;
  std::string corners;
  std::vector<Vec3> polygon;
  for (int i = 0; i < n; ++i) {
    const Vec3 p(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0);
    polygon.push_back(p);
    corners += (i ? ", [" : "[") + std::to_string(p.x) + ", " + std::to_string(p.y) + ", 0]";
  }
  // The corners as written (std::to_string keeps 6 decimals).
  const Scene scene = scene_from_json(
      R"({"camera": {"eye": [0.2, 0.3, 3], "look_at": [0, 0, 0], "fov_y_deg": 50, "width": 320, "height": 240},
          "materials": {"m": {"color": [1, 1, 1]}}, "objects": [{"name": "disc", "material": "m", "polygons": [[)" +
      corners + "]]}]}");
  ASSERT_EQ(scene.faces.size(), 1u);
  ASSERT_EQ(scene.faces[0].corner_count, std::uint32_t(n));
  for (std::size_t k = 0; k < polygon.size(); ++k) polygon[k] = scene.corner(scene.faces[0], std::uint32_t(k));
  const MapData map = direct_map(scene, 320, 240);
  double area = 0;
  for (const Region& r : map.regions)
    if (!r.path.empty())
      for (const Ring& ring : r.rings) area += ring_area(ring);
  const ReferenceRayCast ray(scene, 320, 240);
  EXPECT_NEAR(area, to_double(ray.projected_area(polygon)), 1e-6);
  ASSERT_TRUE(map.edges);
  std::size_t boundary = 0;
  for (const MapEdge& e : *map.edges) {
    EXPECT_NE(e.kind, EdgeKind::silhouette);
    boundary += e.kind == EdgeKind::boundary;
  }
  EXPECT_EQ(boundary, std::size_t(n));
}

}  // namespace
}  // namespace faisceau
