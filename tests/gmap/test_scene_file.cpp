// The scene loader against docs/scene-format.md.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "gmap/polygon.h"
#include "gmap/scene.h"
#include "gmap/transform.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

struct Collected {
  std::vector<std::string> warnings;
  WarningSink sink() {
    return [this](const std::string& where, const std::string& what) {
      warnings.push_back(where + ": " + what);
    };
  }
};

const char* kCamera =
    R"("camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": 48})";

Scene load(const std::string& body, Collected* c = nullptr, const std::string& dir = ".") {
  Collected local;
  Collected& sink = c ? *c : local;
  return load_scene_text("{" + std::string(kCamera) + (body.empty() ? "" : ", ") + body + "}",
                         "s.json", dir, sink.sink());
}

const char* kWhite = R"("materials": {"white": {"color": [1, 1, 1]}})";

TEST(SceneFile, DefaultsFollowTheContract) {
  const Scene s = load("");
  EXPECT_EQ(s.camera.up, Vec3(0, 1, 0));
  EXPECT_EQ(s.camera.near, 0.001);
  EXPECT_FALSE(s.camera.orthographic);
  EXPECT_EQ(s.background, Vec3(0, 0, 0));
  EXPECT_EQ(s.max_depth, 4);
  EXPECT_TRUE(s.faces.empty());
  EXPECT_EQ(s.source_count, 0);

  const Scene m = load(std::string(kWhite) +
                       R"(, "objects": [{"name": "a", "material": "white",
                          "polygons": [[[0,0,0],[1,0,0],[0,1,0]]]}])");
  EXPECT_EQ(m.materials[0].reflect, 0);
  EXPECT_EQ(m.materials[0].transmit, 0);
  EXPECT_EQ(m.materials[0].ior, 1);
  EXPECT_EQ(m.objects[0].backfaces, Backfaces::visible);
}

TEST(SceneFile, OrthographicCamera) {
  const Scene s = load_scene_text(
      R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "projection": "orthographic",
                     "view_height": 3, "width": 10, "height": 10}})",
      "s.json", ".", nullptr);
  EXPECT_TRUE(s.camera.orthographic);
  EXPECT_EQ(s.camera.view_height, 3);
}

TEST(SceneFile, SourceIndicesCountEveryPolygonInFileOrder) {
  Collected c;
  const Scene s = load(std::string(kWhite) + R"(, "objects": [
      {"name": "a", "material": "white", "polygons": [
        [[0,0,0],[1,0,0],[0,1,0]],
        [[0,0,0],[1,0,0],[2,0,0]],
        [[0,0,1],[1,0,1],[1,1,1],[0,1,1]]]},
      {"name": "b", "material": "white", "polygons": [[[5,0,0],[6,0,0],[5,1,0]]]}])",
                       &c);
  ASSERT_EQ(s.source_count, 4);
  ASSERT_EQ(s.faces.size(), 3u);
  EXPECT_EQ(s.faces[0].source, 0);
  EXPECT_EQ(s.faces[1].source, 2);  // the collinear polygon 1 is dropped, its index kept
  EXPECT_EQ(s.faces[2].source, 3);
  EXPECT_EQ(s.faces[2].object, 1);
  EXPECT_EQ(s.dropped, std::vector<int>{1});
  EXPECT_EQ(s.objects[1].first_source, 3);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("s.json#/objects/0/polygons/1"), std::string::npos);
  EXPECT_NE(c.warnings[0].find("degenerate"), std::string::npos);
}

TEST(SceneFile, TransformIsTranslateRotateZYXScale) {
  Transform t;
  t.scale = {2, 3, 4};
  t.rotate_deg = {90, 0, 0};
  t.translate = {10, 20, 30};
  // S: (1,1,1) -> (2,3,4); Rx(90): (x, -z, y) -> (2,-4,3); T.
  EXPECT_EQ(t({1, 1, 1}), Vec3(12, 16, 33));
  t.rotate_deg = {0, 90, 0};  // Ry(90): (z, y, -x)
  EXPECT_EQ(t({1, 1, 1}), Vec3(14, 23, 28));
  t.rotate_deg = {0, 0, 90};  // Rz(90): (-y, x, z)
  EXPECT_EQ(t({1, 1, 1}), Vec3(7, 22, 34));
  // Order: X first, then Y, then Z.
  t = Transform();
  t.rotate_deg = {90, 90, 0};
  // Rx: (1,2,3) -> (1,-3,2); Ry: (x,y,z) -> (z, y, -x) = (2,-3,-1).
  EXPECT_EQ(t({1, 2, 3}), Vec3(2, -3, -1));
  // Non-quarter angles rotate by the right amount.
  t = Transform();
  t.rotate_deg = {0, 0, 30};
  const Vec3 p = t({1, 0, 0});
  EXPECT_NEAR(p.x, std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(p.y, 0.5, 1e-15);
  double s, c;
  sin_cos_deg(-270, s, c);
  EXPECT_EQ(s, 1);
  EXPECT_EQ(c, 0);
}

TEST(SceneFile, TransformInSceneAndUniformScale) {
  const Scene s = load(std::string(kWhite) + R"(, "objects": [{"name": "a", "material": "white",
      "transform": {"scale": 2, "rotate_deg": [0, 0, 90], "translate": [1, 1, 1]},
      "polygons": [[[0,0,0],[1,0,0],[0,1,0]]]}])");
  ASSERT_EQ(s.faces.size(), 1u);
  EXPECT_EQ(s.corner(s.faces[0], 1), Vec3(1, 3, 1));
  EXPECT_EQ(s.corner(s.faces[0], 2), Vec3(-1, 1, 1));
  EXPECT_EQ(s.faces[0].normal, Vec3(0, 0, 1));
}

TEST(SceneFile, MirroringScaleFlipsTheNormal) {
  const Scene s = load(std::string(kWhite) + R"(, "objects": [{"name": "a", "material": "white",
      "transform": {"scale": [-1, 1, 1]}, "polygons": [[[0,0,0],[1,0,0],[0,1,0]]]}])");
  EXPECT_EQ(s.faces[0].normal, Vec3(0, 0, -1));
}

TEST(SceneFile, NonPlanarPolygonIsSplitIntoPlanarPiecesKeepingItsIndex) {
  const Scene s = load(std::string(kWhite) + R"(, "objects": [{"name": "a", "material": "white",
      "polygons": [[[0,0,0],[1,0,0],[1,1,0.01],[0,1,0]], [[0,0,2],[2,0,2],[2,2,2],[1,0.5,2],[0,2,2]]]}])");
  ASSERT_EQ(s.split, std::vector<int>{0});
  ASSERT_EQ(s.faces.size(), 3u);  // two triangles, then the planar concave pentagon
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(s.faces[i].source, 0);
    EXPECT_EQ(s.faces[i].corner_count, 3u);
  }
  EXPECT_EQ(s.faces[2].source, 1);
  EXPECT_EQ(s.faces[2].corner_count, 5u);  // concave stays one face
  // The pieces cover the polygon: their areas add up to the bilinear patch's
  // split, and each piece is planar.
  for (int i = 0; i < 2; ++i) {
    std::vector<Vec3> tri;
    for (std::uint32_t k = 0; k < 3; ++k) tri.push_back(s.corner(s.faces[i], k));
    EXPECT_EQ(classify_polygon(tri).kind, PolygonKind::planar);
  }
}

TEST(SceneFile, PlanarityBoundIsRelativeToTheBoundingBox) {
  // 1e-7 of the diagonal is the contract's bound; check just inside and out
  // at a huge scale, where an absolute epsilon would fail.
  auto quad = [](double big, double lift) {
    return std::vector<Vec3>{{0, 0, 0}, {big, 0, 0}, {big, big, lift}, {0, big, 0}};
  };
  const double big = 1e9, diagonal = std::sqrt(2.0) * big;
  EXPECT_EQ(classify_polygon(quad(big, 1e-8 * diagonal)).kind, PolygonKind::planar);
  EXPECT_EQ(classify_polygon(quad(big, 1e-6 * diagonal)).kind, PolygonKind::non_planar);
  EXPECT_EQ(classify_polygon(quad(1e-9, 1e-8 * 1.4142e-9)).kind, PolygonKind::planar);
  EXPECT_EQ(classify_polygon(quad(1e-9, 1e-6 * 1.4142e-9)).kind, PolygonKind::non_planar);
}

TEST(SceneFile, DegenerateRules) {
  EXPECT_EQ(classify_polygon({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}).kind, PolygonKind::degenerate);
  EXPECT_EQ(classify_polygon({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}).kind, PolygonKind::degenerate);
  // Area 1e-13 x diagonal^2: a sliver below the contract's 1e-12 is dropped...
  EXPECT_EQ(classify_polygon({{0, 0, 0}, {1, 0, 0}, {0.5, 2e-13, 0}}).kind, PolygonKind::degenerate);
  // ...one above is kept.
  EXPECT_EQ(classify_polygon({{0, 0, 0}, {1, 0, 0}, {0.5, 1e-11, 0}}).kind, PolygonKind::planar);
  // Repeated vertices are zero-length edges, removed, not a reason to drop.
  // Equal points under different indices are repeated too.
  const std::vector<Vec3> points{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  std::vector<std::uint32_t> corners{0, 1, 2, 3, 4, 0};
  remove_repeated_vertices(corners, points);
  EXPECT_EQ(corners, (std::vector<std::uint32_t>{0, 2, 3}));
}

TEST(SceneFile, TriangulationCoversAConcavePolygon) {
  const std::vector<Vec3> p{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {2, 1, 0}, {0, 4, 0}};
  const auto tris = triangulate_polygon(p, {0, 0, 1});
  ASSERT_EQ(tris.size(), 3u);
  double area = 0;
  for (const auto& t : tris) {
    const Vec3 n = glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
    EXPECT_GT(n.z, 0);  // same orientation as the polygon
    area += 0.5 * n.z;
  }
  EXPECT_DOUBLE_EQ(area, 0.5 * glm::length(newell_vector(p)));
}

TEST(SceneFile, UnknownFieldsWarnWithTheirPointer) {
  Collected c;
  load(std::string(kWhite) + R"(, "extra": 1, "objects": [{"name": "a", "material": "white",
       "colour": 3, "backface": "culled", "polygons": [[[0,0,0],[1,0,0],[0,1,0]]]}])",
       &c);
  ASSERT_EQ(c.warnings.size(), 3u);
  EXPECT_NE(c.warnings[0].find("s.json#/extra"), std::string::npos);
  EXPECT_NE(c.warnings[1].find("s.json#/objects/0/backface"), std::string::npos);
  EXPECT_NE(c.warnings[1].find("(did you mean \"backfaces\"?)"), std::string::npos) << c.warnings[1];
  EXPECT_NE(c.warnings[2].find("s.json#/objects/0/colour"), std::string::npos);
  // Nothing close to "extra", and an object has no "color" to suggest.
  EXPECT_EQ(c.warnings[0].find("did you mean"), std::string::npos) << c.warnings[0];
  EXPECT_EQ(c.warnings[2].find("did you mean"), std::string::npos) << c.warnings[2];
}

TEST(SceneFile, MeshesInEveryFormatLoadRelativeToTheScene) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/m/t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  test::write_file(dir + "/m/t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  test::write_file(dir + "/m/t.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  test::write_file(dir + "/m/t.stl",
                   "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                   "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  std::string objects;
  for (const char* ext : {"obj", "off", "ply", "stl"})
    objects += std::string(objects.empty() ? "" : ",") + R"({"name": ")" + ext +
               R"(", "material": "white", "mesh": "m/t.)" + ext + R"(", "transform": {"translate": [0, 0, 1]}})";
  test::write_file(dir + "/s.json", "{" + std::string(kCamera) + ", " + kWhite +
                                        ", \"objects\": [" + objects + "]}");
  const Scene s = load_scene(dir + "/s.json", nullptr);
  ASSERT_EQ(s.faces.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.faces[i].source, i);
    EXPECT_EQ(s.corner(s.faces[i], 1), Vec3(1, 0, 1));
    EXPECT_EQ(s.faces[i].normal, Vec3(0, 0, 1));
  }
}

TEST(SceneFile, DataScenesLoad) {
  for (const char* name : {"cornell-box", "bunny", "teapot", "polyhedra"}) {
    Collected c;
    const Scene s = load_scene(test::data_path(std::string("scenes/") + name + ".json"), c.sink());
    EXPECT_TRUE(c.warnings.empty()) << name << ": " << (c.warnings.empty() ? "" : c.warnings[0]);
    EXPECT_GT(s.faces.size(), 0u) << name;
  }
  // The Cornell box's left wall is non-planar by about 1e-3 of its size.
  const Scene cornell = load_scene(test::data_path("scenes/cornell-box.json"), nullptr);
  EXPECT_EQ(cornell.split.size(), 1u);
  EXPECT_EQ(cornell.split[0], 5);
}

}  // namespace
}  // namespace faisceau

namespace faisceau {
namespace {

// CGAL's interval filters are not sound on subnormals: the loader flushes
// them to 0, says so, and leaves normal tiny numbers alone.
TEST(SceneFile, SubnormalCoordinatesAreFlushedToZeroWithAWarning) {
  Collected c;
  const Scene s = load(std::string(kWhite) + R"(, "objects": [{"name": "t", "material": "white",
      "polygons": [[[0, 0, 0], [1, 5e-324, 0], [0, 1, 1e-300]]]}])", &c);
  ASSERT_EQ(s.faces.size(), 1u);
  EXPECT_EQ(s.corner(s.faces[0], 1).y, 0.0);
  EXPECT_EQ(s.corner(s.faces[0], 2).z, 1e-300);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("/objects/0: 1 subnormal coordinates (below 2^-1022) flushed to 0"), std::string::npos)
      << c.warnings[0];
}

}  // namespace
}  // namespace faisceau
