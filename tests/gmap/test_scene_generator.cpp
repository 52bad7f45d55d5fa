// The scene generators: determinism, loadable scenes, counts, the sub-pixel
// bound, a closed sphere, atomic writing, and the `generate` command.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "gmap/mesh_io.h"
#include "gmap/scene.h"
#include "gmap/scene_generator.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;

GeneratorOptions options(SceneKind kind, int count, std::uint64_t seed = 1) {
  GeneratorOptions o;
  o.kind = kind;
  (kind == SceneKind::city ? o.boxes : o.triangles) = count;
  o.seed = seed;
  return o;
}

// Generates into a fresh folder; returns the contents of the files written.
std::vector<std::string> generated_files(const GeneratorOptions& o, const std::string& name = "scene") {
  const std::string dir = test::scratch_dir();
  std::vector<std::string> contents;
  for (const auto& path : generate_scene(o, dir + "/" + name + ".json"))
    contents.push_back(test::read_file(path));
  return contents;
}

std::set<std::string> files_in(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// Loads, failing the test on any warning.
Scene load_quietly(const std::string& path) {
  std::vector<std::string> warnings;
  Scene scene = load_scene(path, [&](const std::string& where, const std::string& what) {
    warnings.push_back(where + ": " + what);
  });
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_TRUE(scene.dropped.empty());
  EXPECT_TRUE(scene.split.empty());
  return scene;
}

const Object& object_named(const Scene& scene, const std::string& name) {
  for (const auto& o : scene.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

// docs/scene-format.md, perspective, written out again here.
glm::dvec2 project(const Camera& c, const Vec3& p) {
  const Vec3 f = glm::normalize(c.look_at - c.eye), r = glm::normalize(glm::cross(f, c.up));
  const Vec3 u = glm::cross(r, f), q = p - c.eye;
  const double t = std::tan(c.fov_y_deg / 2 * M_PI / 180), a = double(c.width) / c.height;
  const double z = glm::dot(q, f);
  return {c.width / 2.0 * (1 + glm::dot(q, r) / (z * t * a)),
          c.height / 2.0 * (1 - glm::dot(q, u) / (z * t))};
}

// Every directed edge once and its reverse once: closed, consistently oriented.
void expect_closed_oriented(const MeshData& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (std::uint32_t k = 0; k < mesh.face_size(f); ++k) {
      const std::uint32_t a = mesh.corners[mesh.face_offsets[f] + k];
      const std::uint32_t b = mesh.corners[mesh.face_offsets[f] + (k + 1) % mesh.face_size(f)];
      ++directed[{a, b}];
    }
  std::size_t bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    bad += count != 1 || reverse == directed.end() || reverse->second != 1;
  }
  EXPECT_EQ(bad, 0u);
}

double signed_volume(const MeshData& mesh) {
  double v = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Vec3& a = mesh.vertices[mesh.corners[mesh.face_offsets[f]]];
    for (std::uint32_t k = 1; k + 1 < mesh.face_size(f); ++k)
      v += glm::dot(a, glm::cross(mesh.vertices[mesh.corners[mesh.face_offsets[f] + k]],
                                  mesh.vertices[mesh.corners[mesh.face_offsets[f] + k + 1]])) / 6;
  }
  return v;
}

TEST(SceneGenerator, SameSeedSameBytesOtherSeedOtherBytes) {
  for (const auto& o : {options(SceneKind::city, 100), options(SceneKind::subpixel, 300),
                        options(SceneKind::sphere, 2000), options(SceneKind::terrain, 2000)}) {
    const auto first = generated_files(o), again = generated_files(o);
    ASSERT_EQ(first.size(), o.kind == SceneKind::subpixel ? 1u : 2u);
    EXPECT_EQ(first, again);
    GeneratorOptions other = o;
    other.seed = 2;
    const auto different = generated_files(other);
    ASSERT_EQ(different.size(), first.size());
    EXPECT_NE(different.back(), first.back());  // the mesh, or the subpixel JSON
  }
}

TEST(SceneGenerator, CityHasTheBoxesOutwardOnTheGround) {
  for (const CityView view : {CityView::street, CityView::above}) {
    const std::string dir = test::scratch_dir();
    GeneratorOptions o = options(SceneKind::city, 100);
    o.view = view;
    const auto written = generate_scene(o, dir + "/city.json");
    ASSERT_EQ(written.size(), 2u);
    EXPECT_EQ(fs::path(written[1]).filename(), "city.off");
    EXPECT_EQ(files_in(dir), (std::set<std::string>{"city.json", "city.off"}));
    const Scene scene = load_quietly(written[0]);
    EXPECT_EQ(scene.camera.width, 1024);
    EXPECT_EQ(scene.camera.height, 768);
    const Object& boxes = object_named(scene, "buildings");
    EXPECT_EQ(boxes.source_count, 600);
    EXPECT_EQ(boxes.backfaces, Backfaces::culled);
    EXPECT_EQ(object_named(scene, "ground").source_count, 1);
    EXPECT_EQ(scene.lights.size(), 1u);

    const MeshData mesh = read_mesh(written[1]);
    ASSERT_EQ(mesh.face_count(), 600u);
    ASSERT_EQ(mesh.vertices.size(), 800u);
    for (std::size_t box = 0; box < 100; ++box) {
      Vec3 centre(0.0);
      for (std::size_t v = 0; v < 8; ++v) centre += mesh.vertices[8 * box + v] / 8.0;
      EXPECT_GE(centre.y, 2.5);
      for (std::size_t f = 6 * box; f < 6 * box + 6; ++f) {
        ASSERT_EQ(mesh.face_size(f), 4u);
        const auto corner = [&](int k) { return mesh.vertices[mesh.corners[mesh.face_offsets[f] + k]]; };
        const Vec3 normal = glm::cross(corner(1) - corner(0), corner(2) - corner(0));
        EXPECT_GT(glm::dot(normal, corner(0) - centre), 0) << "box " << box << " face " << f;
      }
    }
    if (view == CityView::street) {
      EXPECT_DOUBLE_EQ(scene.camera.eye.y, 1.7);
      EXPECT_DOUBLE_EQ(scene.camera.look_at.y, 1.7);
    } else {
      EXPECT_GT(scene.camera.eye.y, 100);
    }
  }
}

TEST(SceneGenerator, SubpixelTrianglesAreTinySeparateAndAtDistinctDepths) {
  const std::string dir = test::scratch_dir();
  generate_scene(options(SceneKind::subpixel, 2000, 7), dir + "/sub.json");
  EXPECT_EQ(files_in(dir), std::set<std::string>{"sub.json"});
  const Scene scene = load_quietly(dir + "/sub.json");
  const Camera& c = scene.camera;
  const Object& specks = object_named(scene, "specks");
  ASSERT_EQ(specks.source_count, 2000);
  const Vec3 f = glm::normalize(c.look_at - c.eye);
  std::vector<std::pair<glm::dvec2, glm::dvec2>> boxes;
  std::set<double> depths;
  for (const Face& face : scene.faces) {
    if (face.object != 1) continue;
    ASSERT_EQ(face.corner_count, 3u);
    glm::dvec2 lo(1e300), hi(-1e300);
    Vec3 centroid(0.0);
    for (std::uint32_t k = 0; k < 3; ++k) {
      const glm::dvec2 q = project(c, scene.corner(face, k));
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
      centroid += scene.corner(face, k) / 3.0;
    }
    EXPECT_LT(hi.x - lo.x, 0.2);
    EXPECT_LT(hi.y - lo.y, 0.2);
    EXPECT_GE(lo.x, 0);
    EXPECT_GE(lo.y, 0);
    EXPECT_LE(hi.x, c.width);
    EXPECT_LE(hi.y, c.height);
    EXPECT_GT(glm::dot(face.normal, c.eye - centroid), 0);  // facing the eye
    boxes.emplace_back(lo, hi);
    const double depth = glm::dot(centroid - c.eye, f);
    EXPECT_GT(depth, c.near);
    EXPECT_LT(depth, glm::dot(scene.corner(scene.faces[0], 0) - c.eye, f));  // before the wall
    depths.insert(depth);
  }
  ASSERT_EQ(boxes.size(), 2000u);
  EXPECT_EQ(depths.size(), 2000u);
  // At least 1 px apart on screen (sweep over x).
  std::sort(boxes.begin(), boxes.end(), [](const auto& a, const auto& b) { return a.first.x < b.first.x; });
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size() && boxes[j].first.x < boxes[i].second.x + 0.5; ++j)
      EXPECT_TRUE(boxes[j].first.y >= boxes[i].second.y + 0.5 || boxes[i].first.y >= boxes[j].second.y + 0.5)
          << "triangles overlap or touch on screen";
  // Spread over the image.
  EXPECT_LT(boxes.front().first.x, 50);
  EXPECT_GT(boxes.back().second.x, c.width - 50);
}

TEST(SceneGenerator, SphereIsClosedOutwardAndNotConvex) {
  const std::string dir = test::scratch_dir();
  const auto written = generate_scene(options(SceneKind::sphere, 2000), dir + "/ball.json");
  ASSERT_EQ(written.size(), 2u);
  EXPECT_EQ(fs::path(written[1]).filename(), "ball.ply");
  const Scene scene = load_quietly(written[0]);
  EXPECT_EQ(object_named(scene, "sphere").backfaces, Backfaces::culled);
  EXPECT_EQ(object_named(scene, "sphere").source_count, 2048);  // 8 * 16^2

  const MeshData mesh = read_mesh(written[1]);
  ASSERT_EQ(test::read_file(written[1]).find("format binary_little_endian"), 4u);
  ASSERT_EQ(mesh.face_count(), 2048u);
  expect_closed_oriented(mesh);
  const std::size_t v = mesh.vertices.size(), e = 3 * mesh.face_count() / 2, f = mesh.face_count();
  EXPECT_EQ(long(v) - long(e) + long(f), 2);
  EXPECT_GT(signed_volume(mesh), 0);  // outward
  // Displaced: radii over about +-10 %; above the floor; seen whole.
  Vec3 centre(0.0);
  for (const Vec3& p : mesh.vertices) centre += p / double(v);
  double lo = 1e300, hi = 0, bottom = 1e300;
  for (const Vec3& p : mesh.vertices) {
    lo = std::min(lo, glm::length(p - centre));
    hi = std::max(hi, glm::length(p - centre));
    bottom = std::min(bottom, p.y);
    const glm::dvec2 q = project(scene.camera, p);
    EXPECT_TRUE(q.x > 0 && q.y > 0 && q.x < 1024 && q.y < 768);
  }
  EXPECT_GT(hi / lo, 1.1);
  EXPECT_LT(hi / lo, 1.3);
  EXPECT_GT(bottom, 0);
}

TEST(SceneGenerator, Sphere75kIsClosedWithTheDocumentedCount) {
  const std::string dir = test::scratch_dir();
  const auto start = std::chrono::steady_clock::now();
  const auto written = generate_scene(options(SceneKind::sphere, 75000), dir + "/ball.json");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 2.0);
  const MeshData mesh = read_mesh(written[1]);
  EXPECT_EQ(mesh.face_count(), 75272u);  // 8 * 97^2
  EXPECT_EQ(mesh.vertices.size(), 4u * 97 * 97 + 2);
  expect_closed_oriented(mesh);
  fs::remove_all(dir);  // 3.6 MB
}

TEST(SceneGenerator, TerrainIsAHeightFieldOfTheRequestedSize) {
  const std::string dir = test::scratch_dir();
  const auto written = generate_scene(options(SceneKind::terrain, 5000), dir + "/hills.json");
  const Scene scene = load_quietly(written[0]);
  const MeshData mesh = read_mesh(written[1]);
  EXPECT_GE(mesh.face_count(), 5000u);
  EXPECT_LT(mesh.face_count(), 5000u + 2 * 51);  // 50 x 50 cells
  for (const Face& face : scene.faces) EXPECT_GT(face.normal.y, 0);
  // Grazing: the eye is less than 20 degrees above its look-at point.
  const Vec3 d = scene.camera.look_at - scene.camera.eye;
  EXPECT_LT(-d.y / glm::length(d), std::sin(20 * M_PI / 180));
}

TEST(SceneGenerator, FailedWriteLeavesNothing) {
  const std::string dir = test::scratch_dir();
  fs::create_directory(dir + "/city.off");  // the mesh cannot be renamed onto a folder
  EXPECT_ANY_THROW(generate_scene(options(SceneKind::city, 10), dir + "/city.json"));
  EXPECT_EQ(files_in(dir), std::set<std::string>{"city.off"});
  EXPECT_THROW(generate_scene(options(SceneKind::city, 10), dir + "/city.txt"), InputError);
  EXPECT_THROW(generate_scene(options(SceneKind::city, 10), dir + "/none/city.json"), InputError);
  EXPECT_THROW(make_city(0, CityView::street, 1), InputError);
  EXPECT_THROW(make_sphere(-5, 1), InputError);
  EXPECT_THROW(make_subpixel(1024 * 768 + 1, 1), InputError);
}

// ---------------------------------------------------------------------------
// The command

TEST(SceneGeneratorCli, WritesTheSceneAndItsMesh) {
  const std::string dir = test::scratch_dir();
  const auto r = test::run_faisceau("generate city --boxes 50 --view above --seed 3 -o '" + dir + "/c.json'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(files_in(dir), (std::set<std::string>{"c.json", "c.off"}));
  GeneratorOptions o = options(SceneKind::city, 50, 3);
  o.view = CityView::above;
  const auto expected = generated_files(o, "c");
  EXPECT_EQ(test::read_file(dir + "/c.off"), expected[1]);
  EXPECT_EQ(test::read_file(dir + "/c.json"), expected[0]);
  EXPECT_EQ(test::run_faisceau("info '" + dir + "/c.json'").exit_code, 0);

  const auto help = test::run_faisceau("generate --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"city", "subpixel", "sphere", "terrain", "--boxes", "--triangles", "--seed", "--view"})
    EXPECT_NE(help.out.find(word), std::string::npos) << word;
}

TEST(SceneGeneratorCli, BadOptionsAreOneLineErrors) {
  const std::string dir = test::scratch_dir();
  const std::string out = " -o '" + dir + "/s.json'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"city --boxes 0" + out, "--boxes"},
      {"city --boxes many" + out, "--boxes"},
      {"city --view side" + out, "--view"},
      {"city --triangles 10" + out, "--triangles"},
      {"sphere --boxes 10" + out, "--boxes"},
      {"sphere --triangles 0" + out, "--triangles"},
      {"terrain --seed -1" + out, "--seed"},
      {"subpixel --triangles 1000000" + out, "--triangles"},
      {"castle" + out, "castle"},
      {"city --boxes 10", "-o"},
      {"city --colour red" + out, "--colour"},
      {"" + out, "KIND"},
      {"city -o '" + dir + "/s.txt'", dir + "/s.txt"},
      {"city -o '" + dir + "/no/s.json'", dir + "/no/s.json"},
  };
  for (const auto& [args, where] : cases) {
    const auto r = test::run_faisceau("generate " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("faisceau: error: " + where + ": ", 0), 0u) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  EXPECT_TRUE(files_in(dir).empty());
}

}  // namespace
}  // namespace faisceau
