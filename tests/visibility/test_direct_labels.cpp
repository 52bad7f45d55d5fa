// The labels of the direct-visibility map, against an independent exact ray
// cast (support/reference_ray_cast.h): on every data scene and on the
// generated sub-pixel scene.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <set>

#include <glm/geometric.hpp>

#include "beams/camera_frame.h"
#include "gmap/scene_generator.h"
#include "support/test_support.h"
#include "support/reference_map_checks.h"
#include "support/reference_ray_cast.h"

namespace faisceau {
namespace {

using namespace reference;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --- The oracle itself ------------------------------------------------------

TEST(ReferenceRayCast, FrameIsTheContractsAndMatchesCameraFrame) {
  for (const char* name : {"bunny", "cornell-box", "polyhedra", "teapot"}) {
    const Scene scene = load_scene(test::data_path(std::string("scenes/") + name + ".json"), nullptr);
    const ContractFrame ours = contract_frame(scene.camera, scene.camera.width, scene.camera.height);
    const CameraFrame theirs(scene.camera, scene.camera.width, scene.camera.height);
    EXPECT_EQ(ours.f, theirs.f()) << name;
    EXPECT_EQ(ours.r, theirs.r()) << name;
    EXPECT_EQ(ours.u, theirs.u()) << name;
    // Orthonormal to rounding.
    EXPECT_NEAR(glm::dot(ours.f, ours.r), 0, 1e-15);
    EXPECT_NEAR(glm::dot(ours.u, ours.u), 1, 1e-15);
  }
}

Scene one_quad(const std::string& extra_object = "", const std::string& camera_extra = "",
               const std::string& corners = "[[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]") {
  return scene_from_json(
      R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_y_deg": 60, "width": 64, "height": 48)" +
      camera_extra + R"(}, "materials": {"m": {"color": [1, 1, 1]}},
          "objects": [{"name": "q", "material": "m", "backfaces": "culled", "polygons": [)" + corners + "]}" +
      extra_object + "]}");
}

TEST(ReferenceRayCast, BasicHitsCullingNearAndTies) {
  {
    const Scene s = one_quad();
    const ReferenceRayCast ray(s, 64, 48);
    EXPECT_EQ(ray.cast(EPoint2(32, 24)), 0);
    EXPECT_EQ(ray.cast(EPoint2(1, 1)), -1);
    // The projection of a corner is on the closed boundary: hit.
    const ExactPoint c = ray.project(exact3({1, 1, 0}));
    EXPECT_EQ(ray.cast(c), 0);
    EXPECT_EQ(ray.cast(ExactPoint{c.x + ET(1) / ET(1 << 30), c.y}), -1);
    EXPECT_EQ(ray.cast(ExactPoint{c.x - ET(1) / ET(1 << 30), c.y + ET(1) / ET(1 << 30)}), 0);
  }
  {  // Reversed: culled.
    const Scene s = one_quad("", "", "[[-1,-1,0],[-1,1,0],[1,1,0],[1,-1,0]]");
    EXPECT_EQ(ReferenceRayCast(s, 64, 48).cast(EPoint2(32, 24)), -1);
  }
  {  // Near plane: the quad at depth 4 with near 4 is seen, with near 4.5 not.
    EXPECT_EQ(ReferenceRayCast(one_quad("", R"(, "near": 4)"), 64, 48).cast(EPoint2(32, 24)), 0);
    EXPECT_EQ(ReferenceRayCast(one_quad("", R"(, "near": 4.5)"), 64, 48).cast(EPoint2(32, 24)), -1);
  }
  {  // A coplanar copy listed later loses; an earlier-listed copy wins.
    const std::string copy =
        R"(, {"name": "c", "material": "m", "polygons": [[[-1,-1,0],[1,-1,0],[1,1,0],[-1,1,0]]]})";
    const ReferenceRayCast tie(one_quad(copy), 64, 48);
    EXPECT_EQ(tie.cast(EPoint2(32, 24)), 0);
    EXPECT_EQ(tie.cast(EPoint2(28.5, 20.25)), 0);
    const std::string front =
        R"(, {"name": "c", "material": "m", "polygons": [[[-1,-1,0.5],[1,-1,0.5],[1,1,0.5],[-1,1,0.5]]]})";
    const ReferenceRayCast ray(one_quad(front), 64, 48);
    EXPECT_EQ(ray.cast(EPoint2(32, 24)), 1);
  }
}

TEST(ReferenceRayCast, ProjectedPointsOfAFaceHitIt) {
  // Random interior points of each face of a tilted quad pair: the cast
  // through their exact projection finds the face (nothing in front).
  const Scene s = scene_from_json(R"({"camera": {"eye": [0.5, 0.25, 4], "look_at": [0, 0, 0],
      "fov_y_deg": 50, "width": 200, "height": 100}, "materials": {"m": {"color": [1, 1, 1]}},
      "objects": [{"name": "a", "material": "m", "polygons": [[[-1,-1,0],[0,-1,0.5],[0,1,0.5],[-1,1,0]],
                                                            [[0,-1,0.5],[1,-1,0],[1,1,0],[0,1,0.5]]]}]})");
  const ReferenceRayCast ray(s, 200, 100);
  for (int k = 0; k < 50; ++k) {
    const double a = (k % 7 + 0.5) / 7, b = (k % 11 + 0.5) / 11;
    const EV3 p0 = exact3({-1 + a, -1 + 2 * b, 0.5 * a});  // on face 0
    const EV3 p1 = exact3({a, -1 + 2 * b, 0.5 - 0.5 * a});  // on face 1
    EXPECT_EQ(ray.cast(ray.project(p0)), 0) << k;
    EXPECT_EQ(ray.cast(ray.project(p1)), 1) << k;
  }
}

// The checks catch a wrong label and a moved vertex (they have teeth).
TEST(ReferenceRayCast, ChecksCatchAWrongLabelAndAMovedVertex) {
  const Scene scene = load_scene(test::data_path("scenes/cornell-box.json"), nullptr);
  const MapData map = direct_map(scene, 128, 128);
  const ReferenceRayCast ray(scene, 128, 128);
  ASSERT_TRUE(check_labels(map, ray).far.empty());
  // Two regions of different faces swap labels.
  MapData swapped = map;
  std::size_t a = swapped.regions.size(), b = a;
  for (std::size_t k = 0; k < swapped.regions.size(); ++k) {
    const auto& path = swapped.regions[k].path;
    if (path.empty()) continue;
    if (a == swapped.regions.size())
      a = k;
    else if (path[0].face != swapped.regions[a].path[0].face)
      b = k;
  }
  ASSERT_LT(b, swapped.regions.size());
  std::swap(swapped.regions[a].path, swapped.regions[b].path);
  EXPECT_FALSE(check_labels(swapped, ray).far.empty());
  // A vertex moved by half a pixel: the partition breaks.
  MapData moved = map;
  moved.regions[a].rings[0][0] += glm::dvec2(0.5, 0.25);
  const LabelReport rep = check_labels(moved, ray);
  EXPECT_FALSE(rep.valid);
}

// --- Data scenes --------------------------------------------------------------

void check_data_scene(const std::string& name, int width, int height, int sample_cell) {
  std::vector<std::string> warnings;
  const Scene scene = load_scene(test::data_path("scenes/" + name + ".json"),
                                 [&](const std::string& w, const std::string& m) { warnings.push_back(w + ": " + m); });
  double map_seconds = 0;
  const MapData map = direct_map(scene, width, height, &map_seconds);
  const auto start = std::chrono::steady_clock::now();
  const ReferenceRayCast ray(scene, width, height);
  const LabelReport rep = check_labels(map, ray);
  const double label_seconds = seconds_since(start);
  std::printf("[%s %dx%d] map %.2f s, labels %.2f s: %s; %zu faces, %zu not exactly planar (max %.3g off "
              "plane), %zu split polygons, %zu always-tested faces\n",
              name.c_str(), width, height, map_seconds, label_seconds, rep.summary().c_str(), scene.faces.size(),
              ray.non_planar_faces(), ray.off_plane(), scene.split.size(), ray.always_tested_faces());
  EXPECT_TRUE(rep.valid) << name << ": check_map: " << rep.problem_count << " problems\n" << rep.mismatch_text();
  EXPECT_NEAR(rep.covered_area, rep.screen_area, 1e-9 * rep.screen_area) << name;
  EXPECT_NEAR(rep.own_covered_area, rep.screen_area, 1e-9 * rep.screen_area) << name;
  EXPECT_TRUE(rep.far.empty()) << name << ": label mismatches inside regions\n" << rep.mismatch_text();
  if (!rep.near.empty())
    std::printf("[%s] %zu mismatches within %.0e px of a boundary (rounding band):\n%s", name.c_str(),
                rep.near.size(), 1e-9, rep.mismatch_text(5).c_str());
  EXPECT_EQ(rep.regions_without_triangles, 0u) << name;
  std::string paths;
  EXPECT_EQ(check_paths(map, scene, &paths), 0u) << name << ":\n" << paths;

  // Visible area per face against the ray cast on a grid of cells.
  const auto t2 = std::chrono::steady_clock::now();
  const std::map<int, double> sampled = sampled_areas(ray, width, height, sample_cell);
  std::set<int> faces;
  for (const auto& [f, a] : sampled) faces.insert(f);
  for (const auto& [f, a] : rep.face_area) faces.insert(f);
  std::size_t over = 0;
  double worst = 0;
  for (const int f : faces) {
    const double est = sampled.count(f) ? sampled.at(f) : 0.0;
    const double area = f < 0 ? rep.background_area : (rep.face_area.count(f) ? rep.face_area.at(f) : 0.0);
    const double perimeter = f < 0 ? 0 : (rep.face_perimeter.count(f) ? rep.face_perimeter.at(f) : 0.0);
    const std::size_t edges = f < 0 ? 0 : (rep.face_edges.count(f) ? rep.face_edges.at(f) : 0);
    if (f < 0) continue;  // the background's boundary is the union of the others'
    const double bound = sampled_area_bound(perimeter, edges, sample_cell);
    worst = std::max(worst, std::abs(est - area) / std::max(bound, 1e-300));
    if (std::abs(est - area) > bound) {
      ++over;
      ADD_FAILURE() << name << ": face " << f << " area " << area << " px^2 in the map, " << est
                    << " sampled (bound " << bound << ")";
    }
  }
  std::printf("[%s] per-face areas vs %d px grid of casts (%.2f s): %zu faces, worst |error|/bound %.3f\n",
              name.c_str(), sample_cell, seconds_since(t2), faces.size(), worst);
  EXPECT_EQ(over, 0u);
}

TEST(DirectLabels, CornellBox) { check_data_scene("cornell-box", 512, 512, 4); }
TEST(DirectLabels, Polyhedra) { check_data_scene("polyhedra", 1024, 640, 8); }
TEST(DirectLabels, Teapot) { check_data_scene("teapot", 800, 600, 8); }
TEST(DirectLabels, Bunny) { check_data_scene("bunny", 1024, 768, 8); }

// --- The sub-pixel scene -------------------------------------------------------

TEST(DirectLabels, SubpixelTrianglesEachHaveTheirRegionWithTheirExactArea) {
  const GeneratedScene generated = make_subpixel(kSubpixelTriangles, 1);
  const Scene scene = scene_from_json(scene_json(generated, {}));
  const int W = scene.camera.width, H = scene.camera.height;
  double map_seconds = 0;
  const MapData map = direct_map(scene, W, H, &map_seconds);
  const auto start = std::chrono::steady_clock::now();
  const ReferenceRayCast ray(scene, W, H);
  const LabelReport rep = check_labels(map, ray);
  std::printf("[subpixel %dx%d] map %.2f s, labels %.2f s: %s\n", W, H, map_seconds, seconds_since(start),
              rep.summary().c_str());
  EXPECT_TRUE(rep.valid) << rep.problem_count << " problems\n" << rep.mismatch_text();
  EXPECT_NEAR(rep.covered_area, rep.screen_area, 1e-9 * rep.screen_area);
  EXPECT_TRUE(rep.far.empty()) << rep.mismatch_text();
  if (!rep.near.empty()) std::printf("[subpixel] band mismatches:\n%s", rep.mismatch_text(5).c_str());
  std::string paths;
  EXPECT_EQ(check_paths(map, scene, &paths), 0u) << paths;

  // Every speck whose own projected centroid sees it has its region, of its
  // exact projected area.
  std::size_t specks = 0, visible = 0, area_errors = 0, beyond_relative = 0, vertex_errors = 0;
  double worst = 0;
  ET total(0);
  for (const Face& face : scene.faces) {
    if (scene.objects[face.object].name != "specks") continue;
    ++specks;
    std::vector<Vec3> corners;
    ExactPoint c{ET(0), ET(0)};
    for (std::uint32_t k = 0; k < face.corner_count; ++k) {
      corners.push_back(scene.corner(face, k));
      const ExactPoint p = ray.project(exact3(corners.back()));
      c.x += p.x / ET(face.corner_count);
      c.y += p.y / ET(face.corner_count);
    }
    if (ray.cast(c) != face.source) continue;
    ++visible;
    const ET exact_area = ray.projected_area(corners);
    total += exact_area;
    const double expected = to_double(exact_area);
    const double got = rep.face_area.count(face.source) ? rep.face_area.at(face.source) : 0.0;
    const double rel = std::abs(got - expected) / expected;
    worst = std::max(worst, rel);
    if (rel > 1e-9) ++beyond_relative;
    if (rep.face_regions.count(face.source) == 0 || rep.face_regions.at(face.source) != 1) {
      if (area_errors++ < 10)
        ADD_FAILURE() << "speck " << face.source << ": "
                      << (rep.face_regions.count(face.source) ? rep.face_regions.at(face.source) : 0)
                      << " regions, expected 1";
      continue;
    }
    // Its ring: the three projected corners, each within a snap-grid pixel.
    for (const Region& g : map.regions) {
      if (g.path.empty() || g.path[0].face != face.source) continue;
      bool ok = g.rings.size() == 1 && g.rings[0].size() == corners.size();
      for (std::size_t k = 0; ok && k < corners.size(); ++k) {
        const ExactPoint p = ray.project(exact3(corners[k]));
        double best = 1e300;
        for (const glm::dvec2& v : g.rings[0])
          best = std::min(best, std::hypot(v.x - to_double(p.x), v.y - to_double(p.y)));
        ok = best <= kSnapGrid;
      }
      if (!ok && vertex_errors++ < 10)
        ADD_FAILURE() << "speck " << face.source << ": its ring is not its projected corners within 2^-32 px";
    }
    double perimeter = 0;
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const ExactPoint a = ray.project(exact3(corners[k])), b = ray.project(exact3(corners[(k + 1) % corners.size()]));
      perimeter += std::hypot(to_double(a.x - b.x), to_double(a.y - b.y));
    }
    if (std::abs(got - expected) > area_tolerance(expected, perimeter) && area_errors++ < 10)
      ADD_FAILURE() << "speck " << face.source << ": area " << got << " px^2 in the map, exactly " << expected
                    << " (tolerance " << area_tolerance(expected, perimeter) << ")";
  }
  std::printf("[subpixel] %zu specks, %zu visible at their centroid, worst relative area error %.3g (%zu beyond "
              "1e-9 relative, within the snap bound perimeter x 2^-32 px unless reported)\n",
              specks, visible, worst, beyond_relative);
  EXPECT_EQ(specks, std::size_t(kSubpixelTriangles));
  EXPECT_EQ(visible, specks);  // one per cell, in front of the wall: all visible
  EXPECT_EQ(area_errors, 0u);
  EXPECT_EQ(vertex_errors, 0u);
  // The wall is the rest of the screen.
  const double wall = rep.face_area.count(0) ? rep.face_area.at(0) : 0.0;
  EXPECT_NEAR(wall, double(W) * H - to_double(total), 1e-9 * W * H);
  EXPECT_EQ(rep.background_regions, 0);
}

}  // namespace
}  // namespace faisceau
