// The scene's 3-G-map, checked against what is known independently of it.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "gmap/mesh_io.h"
#include "gmap/scene.h"
#include "gmap/scene_map.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

Scene scene_with_objects(const std::string& objects) {
  return load_scene_text(
      R"({"camera": {"eye": [0, 0, 9], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 8, "height": 8},
          "materials": {"m": {"color": [1, 1, 1]}}, "objects": [)" +
          objects + "]}",
      "t.json", test::data_path("scenes"), nullptr);
}

std::string mesh_object(const std::string& name, const std::string& mesh,
                        const std::string& extra = "") {
  return R"({"name": ")" + name + R"(", "material": "m", "mesh": "../meshes/)" + mesh + "\"" +
         extra + "}";
}

TEST(SceneMap, CubeHasEightVerticesTwelveEdgesSixFacesAllSewn) {
  const SceneMap map(scene_with_objects(mesh_object("cube", "ch-C-cube.obj")));
  std::vector<std::string> problems;
  EXPECT_TRUE(map.is_valid(&problems)) << (problems.empty() ? "" : problems[0]);
  const SceneMapStats st = map.stats();
  EXPECT_EQ(st.cells[0], 8u);
  EXPECT_EQ(st.cells[1], 12u);
  EXPECT_EQ(st.cells[2], 6u);
  EXPECT_EQ(st.cells[3], 1u);
  EXPECT_EQ(st.darts, 48u);  // 6 quads x 8 darts
  EXPECT_EQ(st.edges, 12u);
  EXPECT_EQ(st.boundary_edges, 0u);
  EXPECT_EQ(st.non_manifold_edges, 0u);
  EXPECT_EQ(st.boundary_loops, 0u);
  // Every edge of every face has a neighbour, and adjacency is symmetric:
  // face g across edge k of f has f across one of its edges.
  for (int f = 0; f < 6; ++f)
    for (std::uint32_t k = 0; k < 4; ++k) {
      const int g = map.neighbour(f, k);
      ASSERT_GE(g, 0);
      ASSERT_NE(g, f);
      bool back = false;
      for (std::uint32_t j = 0; j < 4; ++j) back |= map.neighbour(g, j) == f;
      EXPECT_TRUE(back);
    }
}

TEST(SceneMap, OpenQuadHasFourBoundaryEdgesInOneLoop) {
  const SceneMap map(scene_with_objects(
      R"({"name": "q", "material": "m", "polygons": [[[0,0,0],[1,0,0],[1,1,0],[0,1,0]]]})"));
  EXPECT_TRUE(map.is_valid());
  const SceneMapStats st = map.stats();
  EXPECT_EQ(st.boundary_edges, 4u);
  EXPECT_EQ(st.boundary_loops, 1u);
  EXPECT_EQ(st.cells[1], 4u);
  EXPECT_EQ(map.neighbour(0, 2), -1);
}

TEST(SceneMap, TeapotBoundaryAfterWelding) {
  const SceneMap map(scene_with_objects(mesh_object("teapot", "teapot.obj")));
  EXPECT_TRUE(map.is_valid());
  const SceneMapStats st = map.stats();
  EXPECT_EQ(st.boundary_edges, 64u);
  EXPECT_EQ(st.boundary_loops, 6u);
  EXPECT_EQ(st.non_manifold_edges, 0u);
}

TEST(SceneMap, TeapotRawIndicesHave528BoundaryEdges) {
  // Independent of the map: count undirected index pairs used once.
  const MeshData mesh = read_mesh(test::data_path("meshes/teapot.obj"));
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t b = mesh.face_offsets[f], n = std::uint32_t(mesh.face_size(f));
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t u = mesh.corners[b + k], v = mesh.corners[b + (k + 1) % n];
      ++uses[{std::min(u, v), std::max(u, v)}];
    }
  }
  int once = 0;
  for (const auto& [edge, count] : uses) once += count == 1;
  EXPECT_EQ(once, 528);
}

TEST(SceneMap, ClosedDataMeshesHaveEulerCharacteristicTwo) {
  for (const char* mesh : {"bunny.obj", "ch-C-cube.obj", "ch-D-dodecahedron.obj",
                           "ch-D-dodecahedron-canonical.obj", "ch-P5-prism.obj",
                           "ch-A7-antiprism.obj", "ch-tI-truncated-icosahedron.obj",
                           "ch-tI-truncated-icosahedron-canonical.obj", "ch-djmeD.obj",
                           "ch-djmeD-canonical.obj"}) {
    const SceneMap map(scene_with_objects(mesh_object("m", mesh)));
    std::vector<std::string> problems;
    EXPECT_TRUE(map.is_valid(&problems)) << mesh << ": " << (problems.empty() ? "" : problems[0]);
    const auto volumes = map.volumes();
    ASSERT_EQ(volumes.size(), 1u) << mesh;
    EXPECT_EQ(volumes[0].euler(), 2) << mesh;
    EXPECT_EQ(volumes[0].boundary_edges, 0u) << mesh;
    EXPECT_EQ(map.stats().boundary_edges, 0u) << mesh;
  }
}

TEST(SceneMap, NonPlanarFacesSplitKeepTheSurfaceClosed) {
  // ch-djmeD is non-planar by up to 1.5e-3: many faces become triangles.
  const SceneMap map(scene_with_objects(mesh_object("m", "ch-djmeD.obj")));
  EXPECT_GT(map.scene().split.size(), 100u);
  EXPECT_GT(map.scene().faces.size(), 722u);
  EXPECT_EQ(map.volumes()[0].euler(), 2);
}

TEST(SceneMap, TouchingCubesKeepBothFacesAndTwoVolumes) {
  const SceneMap map(scene_with_objects(
      mesh_object("a", "ch-C-cube.obj") + "," +
      mesh_object("b", "ch-C-cube.obj", R"(, "transform": {"translate": [1.414, 0, 0]})")));
  EXPECT_TRUE(map.is_valid());
  const SceneMapStats st = map.stats();
  EXPECT_EQ(st.cells[2], 12u);
  EXPECT_EQ(st.cells[3], 2u);
  const auto volumes = map.volumes();
  ASSERT_EQ(volumes.size(), 2u);
  std::set<int> objects{volumes[0].object, volumes[1].object};
  EXPECT_EQ(objects, (std::set<int>{0, 1}));
}

TEST(SceneMap, OneVolumePerConnectedComponentOfAnObject) {
  const SceneMap map(scene_with_objects(
      R"({"name": "two", "material": "m", "polygons": [
          [[0,0,0],[1,0,0],[0,1,0]], [[1,0,0],[1,1,0],[0,1,0]], [[5,0,0],[6,0,0],[5,1,0]]]})"));
  const auto volumes = map.volumes();
  ASSERT_EQ(volumes.size(), 2u);
  EXPECT_EQ(volumes[0].object, 0);
  EXPECT_EQ(volumes[1].object, 0);
  EXPECT_EQ(map.stats().boundary_edges, 7u);  // 4 + 3
  EXPECT_EQ(map.stats().boundary_loops, 2u);
}

// The darts of a volume are made when a query needs them: a neighbour
// query makes its face's volume only, and gives what the whole map gives.
TEST(SceneMap, VolumesAreBuiltWhenFirstNeeded) {
  const std::string objects = mesh_object("cube", "ch-C-cube.obj") + "," +
                              mesh_object("far", "ch-C-cube.obj", R"(, "transform": {"translate": [5, 0, 0]})") +
                              R"(, {"name": "q", "material": "m", "polygons": [[[0,0,9],[1,0,9],[1,1,9],[0,1,9]]]})";
  const SceneMap lazy(scene_with_objects(objects));
  const SceneMap whole(scene_with_objects(objects));
  EXPECT_EQ(whole.stats().cells[3], 3u);  // makes every volume
  ASSERT_EQ(lazy.volume_count(), 3u);
  EXPECT_EQ(lazy.volumes_built(), 0u);
  EXPECT_EQ(whole.volumes_built(), 3u);
  const int across = lazy.neighbour(7, 0);  // a face of the second cube: its neighbour is one too
  EXPECT_GE(across, 6);
  EXPECT_LE(across, 11);
  EXPECT_EQ(lazy.volumes_built(), 1u);
  for (int f = 0; f < int(lazy.scene().faces.size()); ++f)
    for (std::uint32_t k = 0; k < lazy.scene().faces[f].corner_count; ++k)
      EXPECT_EQ(lazy.neighbour(f, k), whole.neighbour(f, k)) << "face " << f << " edge " << k;
  EXPECT_EQ(lazy.volumes_built(), 3u);
  EXPECT_TRUE(lazy.is_valid());
}

// The topology is found on a worker thread: the scene is readable at once,
// and a map moved (or moved over) while it works answers as any other.
TEST(SceneMap, MovedWhileItsTopologyIsFound) {
  SceneMap first(scene_with_objects(mesh_object("bunny", "bunny.obj")));
  EXPECT_EQ(first.scene().faces.size(), 3674u);  // no wait for the worker
  SceneMap second(std::move(first));
  SceneMap third(scene_with_objects(mesh_object("cube", "ch-C-cube.obj")));
  third = std::move(second);  // the cube's map, perhaps still working, goes
  EXPECT_GT(third.topology_seconds(), 0);
  EXPECT_EQ(third.stats().cells[2], 3674u);
  EXPECT_TRUE(third.is_valid());
}

TEST(SceneMap, NonManifoldEdgeIsCountedAndLeftUnsewn) {
  // Three triangles on the edge (0,0,0)-(1,0,0), like pages of a book.
  const SceneMap map(scene_with_objects(
      R"({"name": "book", "material": "m", "polygons": [
          [[0,0,0],[1,0,0],[0.5,1,0]], [[0,0,0],[1,0,0],[0.5,0,1]], [[0,0,0],[1,0,0],[0.5,-1,-1]]]})"));
  std::vector<std::string> problems;
  EXPECT_TRUE(map.is_valid(&problems)) << (problems.empty() ? "" : problems[0]);
  const SceneMapStats st = map.stats();
  EXPECT_EQ(st.non_manifold_edges, 1u);
  EXPECT_EQ(st.edges, 7u);
  EXPECT_EQ(map.neighbour(0, 0), -1);
  EXPECT_EQ(st.cells[3], 3u);  // nothing joins the pages
}

TEST(SceneMap, EmptySceneIsValid) {
  const SceneMap map(scene_with_objects(""));
  EXPECT_TRUE(map.is_valid());
  EXPECT_EQ(map.stats().darts, 0u);
}

TEST(SceneMap, DataScenesAreValid) {
  for (const char* name : {"cornell-box", "bunny", "teapot", "polyhedra"}) {
    const SceneMap map(load_scene(test::data_path(std::string("scenes/") + name + ".json"), nullptr));
    std::vector<std::string> problems;
    EXPECT_TRUE(map.is_valid(&problems)) << name << ": " << (problems.empty() ? "" : problems[0]);
  }
}

}  // namespace
}  // namespace faisceau
