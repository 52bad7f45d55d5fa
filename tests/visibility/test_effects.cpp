// Shadows and mirrors in the map (Algorithm 4-1), against the exact tracer
// (support/exact_tracer.h): at interior points of every region, the sight
// line is followed in exact rationals from the eye through each `reflect`
// element, and at each face met a shadow segment toward every light is
// tested against every face. Zero mismatches, on every data scene with
// lights or mirrors and on hand-made cases. `refract` elements follow the
// program's approximation and are not followed (docs/map-format.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "support/exact_tracer.h"
#include "support/reference_map_checks.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using reference::Agreement;
using reference::check_effects;

void check_data_scene(const std::string& name, int per_region = 12) {
  const Scene scene = load_scene(test::data_path("scenes/" + name + ".json"), nullptr);
  const MapData map = reference::direct_map(scene, scene.camera.width, scene.camera.height);
  std::string problems;
  const Agreement a = check_effects(scene, map, per_region);
  std::printf("%s: %zu regions, %zu points, %zu reflected elements, %zu shadowed lights, %zu mismatches\n",
              name.c_str(), map.regions.size(), a.points, a.reflected, a.shadowed, a.mismatches);
  EXPECT_EQ(a.mismatches, 0u) << name << ": " << a.first;
  EXPECT_GT(a.points, map.regions.size());
}

// The tracer has teeth: a light turned on in a shadowed region, or a
// reflected face changed, are caught.
TEST(Effects, TracerCatchesAWrongLitAndAWrongReflection) {
  const Scene scene = load_scene(test::data_path("scenes/cornell-mirror.json"), nullptr);
  const MapData good = reference::direct_map(scene, scene.camera.width, scene.camera.height);
  MapData bad_lit = good, bad_reflection = good;
  bool lit_changed = false, reflection_changed = false;
  for (Region& r : bad_lit.regions)
    if (!lit_changed && !r.path.empty() && (*r.path[0].lit)[0] == 0) (*r.path[0].lit)[0] = 1, lit_changed = true;
  for (Region& r : bad_reflection.regions)
    if (!reflection_changed && r.path.size() == 2) r.path[1].face = r.path[0].face, reflection_changed = true;
  ASSERT_TRUE(lit_changed && reflection_changed);
  EXPECT_GT(check_effects(scene, bad_lit).mismatches, 0u);
  EXPECT_GT(check_effects(scene, bad_reflection).mismatches, 0u);
}

TEST(Effects, CornellBoxShadows) { check_data_scene("cornell-box"); }
TEST(Effects, CornellBoxWithAMirror) { check_data_scene("cornell-mirror"); }
TEST(Effects, FacingMirrorsStopAtTheDepthLimit) {
  check_data_scene("facing-mirrors");
  const Scene scene = load_scene(test::data_path("scenes/facing-mirrors.json"), nullptr);
  const MapData map = reference::direct_map(scene, scene.camera.width, scene.camera.height);
  std::size_t deepest = 0, truncated = 0;
  for (const Region& r : map.regions) {
    deepest = std::max(deepest, r.path.size());
    if (!r.path.empty() && r.path.back().truncated) {
      ++truncated;
      EXPECT_EQ(r.path.size(), std::size_t(scene.max_depth) + 1);
    }
  }
  EXPECT_EQ(deepest, std::size_t(scene.max_depth) + 1);  // a mirror seen in a mirror at depth 3
  EXPECT_GT(truncated, 0u);
}
TEST(Effects, DepthZeroFollowsNoMirror) {
  Scene scene = load_scene(test::data_path("scenes/cornell-mirror.json"), nullptr);
  scene.max_depth = 0;
  const MapData map = reference::direct_map(scene, scene.camera.width, scene.camera.height);
  std::size_t mirror_regions = 0;
  for (const Region& r : map.regions) {
    EXPECT_LE(r.path.size(), 1u);
    if (!r.path.empty() && r.path[0].object == "mirror") {
      ++mirror_regions;
      EXPECT_TRUE(r.path[0].truncated);
    }
  }
  EXPECT_GT(mirror_regions, 0u);
  EXPECT_EQ(check_effects(scene, map).mismatches, 0u);
}

// A region's colour is its first face's material (docs/map-format.md),
// the mirror's own where a mirror shows another face.
TEST(Effects, RegionColourIsTheFirstFacesMaterial) {
  for (const char* name : {"cornell-mirror", "facing-mirrors", "glass-slab"}) {
    const Scene scene = load_scene(test::data_path(std::string("scenes/") + name + ".json"), nullptr);
    const MapData map = reference::direct_map(scene, scene.camera.width, scene.camera.height);
    std::size_t deeper = 0;
    for (const Region& r : map.regions) {
      if (r.path.empty()) continue;
      const auto object = std::find_if(scene.objects.begin(), scene.objects.end(),
                                       [&](const Object& o) { return o.name == r.path[0].object; });
      ASSERT_NE(object, scene.objects.end());
      EXPECT_EQ(r.color, scene.materials[std::size_t(object->material)].color) << name << " region " << r.id;
      deeper += r.path.back().object != r.path[0].object;
    }
    EXPECT_GT(deeper, 0u) << name;  // regions where the first face shows another
  }
}

TEST(Effects, GlassSlabShadowsOnTheEyesFaces) { check_data_scene("glass-slab", 6); }
TEST(Effects, PolyhedraShadows) { check_data_scene("polyhedra", 4); }
TEST(Effects, TeapotShadows) { check_data_scene("teapot", 4); }
TEST(Effects, BunnyShadows) { check_data_scene("bunny", 3); }

// A face's shadow polygons are joined into disjoint regions before they
// are painted (the data-scene checks above run on such maps), and the
// faces of a closed solid turned away from a light are not taken as
// occluders: on the polyhedra (closed solids), both happen.
TEST(Effects, ShadowPolygonsAreJoinedAndSolidsBackFacesSkipped) {
  const Scene scene = load_scene(test::data_path("scenes/polyhedra.json"), nullptr);
  const MapData map = reference::direct_map(scene, scene.camera.width, scene.camera.height);
  std::map<std::string, double> stats(map.stats.begin(), map.stats.end());
  EXPECT_GT(stats.at("shadow_unions"), 0);
  EXPECT_LT(stats.at("shadow_unions"), stats.at("shadow_polygons"));
  EXPECT_GT(stats.at("shadow_occluders_redundant"), 0);
}

// A hand-made scene: a floor, a box and lights, seen from above at an angle.
std::string scene_json(const std::string& lights, const std::string& objects) {
  return R"({"camera": {"eye": [3, 5, 6], "look_at": [0, 0, 0], "fov_y_deg": 45, "width": 200, "height": 150},
    "lights": [)" + lights + R"(],
    "materials": {"white": {"color": [0.8, 0.8, 0.8]}, "mirror": {"color": [0.1, 0.1, 0.1], "reflect": 0.9}},
    "objects": [)" + objects + "]}";
}

const char* kFloor = R"({"name": "floor", "material": "white",
   "polygons": [[[-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4]]]})";
const char* kBox = R"({"name": "box", "material": "white", "polygons": [
   [[-0.5, 1, -0.5], [-0.5, 1, 0.5], [0.5, 1, 0.5], [0.5, 1, -0.5]],
   [[-0.5, 0, 0.5], [0.5, 0, 0.5], [0.5, 1, 0.5], [-0.5, 1, 0.5]],
   [[0.5, 0, 0.5], [0.5, 0, -0.5], [0.5, 1, -0.5], [0.5, 1, 0.5]],
   [[0.5, 0, -0.5], [-0.5, 0, -0.5], [-0.5, 1, -0.5], [0.5, 1, -0.5]],
   [[-0.5, 0, -0.5], [-0.5, 0, 0.5], [-0.5, 1, 0.5], [-0.5, 1, -0.5]]]})";

TEST(Effects, BoxUnderTwoLightsHasAllFourShadowClasses) {
  const Scene scene = reference::scene_from_json(scene_json(
      R"({"position": [-3, 3, -0.5]}, {"position": [-3, 3, 1]})", std::string(kFloor) + "," + kBox));
  const MapData map = reference::direct_map(scene, 200, 150);
  std::set<std::vector<double>> classes;
  for (const Region& r : map.regions)
    if (!r.path.empty() && r.path[0].object == "floor") classes.insert(*r.path[0].lit);
  EXPECT_EQ(classes.size(), 4u);  // lit by both, by either, by none
  const Agreement a = check_effects(scene, map);
  EXPECT_EQ(a.mismatches, 0u) << a.first;
}

TEST(Effects, TinyOccludersShadowUnderAPixelHasItsRegion) {
  // A 1e-3-wide square at height 1 under a light at height 2: its shadow on
  // the floor is 2e-3 wide, far under a pixel.
  const Scene scene = reference::scene_from_json(scene_json(
      R"({"position": [0, 2, 0]})", std::string(kFloor) + R"(, {"name": "speck", "material": "white",
        "polygons": [[[0, 1, 0], [0, 1, 0.001], [0.001, 1, 0.001], [0.001, 1, 0]]]})"));
  const MapData map = reference::direct_map(scene, 200, 150);
  double shadow_area = 0;
  for (const Region& r : map.regions)
    if (!r.path.empty() && r.path[0].object == "floor" && (*r.path[0].lit)[0] == 0)
      for (const Ring& ring : r.rings) shadow_area += ring_area(ring);
  // The shadow is the square [0, 0.002]^2 of the floor: its exact projection.
  const reference::ReferenceRayCast ray(scene, 200, 150);
  const double expected =
      reference::to_double(ray.projected_area(std::vector<Vec3>{{0, 0, 0}, {0, 0, 0.002}, {0.002, 0, 0.002}, {0.002, 0, 0}}));
  EXPECT_GT(expected, 0);
  EXPECT_LT(expected, 0.01);  // under a pixel
  EXPECT_NEAR(shadow_area, expected, 1e-9);
  EXPECT_EQ(check_effects(scene, map).mismatches, 0u);
}

// `backfaces: culled` hides a face from the eye, not from the light: a card
// turned away from the eye is not seen, yet casts its whole shadow. With
// the light at the eye, that shadow is exactly what the card would hide,
// so a tracer that saw the card would find it at every shadowed point.
TEST(Effects, CulledCardTurnedAwayIsUnseenButCastsItsShadow) {
  // The card at height 1, its normal (right-hand rule) pointing down, away
  // from the eye at (3, 5, 6).
  const Scene scene = reference::scene_from_json(scene_json(
      R"({"position": [3, 5, 6]})", std::string(kFloor) + R"(, {"name": "card", "material": "white",
        "backfaces": "culled", "polygons": [[[-0.5, 1, -0.5], [0.5, 1, -0.5], [0.5, 1, 0.5], [-0.5, 1, 0.5]]]})"));
  const MapData map = reference::direct_map(scene, 200, 150);
  double shadow_area = 0;
  for (const Region& r : map.regions) {
    EXPECT_TRUE(r.path.empty() || r.path[0].object == "floor") << r.path[0].object;
    if (!r.path.empty() && (*r.path[0].lit)[0] == 0)
      for (const Ring& ring : r.rings) shadow_area += ring_area(ring);
  }
  const reference::ReferenceRayCast ray(scene, 200, 150);
  const double card = reference::to_double(
      ray.projected_area(std::vector<Vec3>{{-0.5, 1, -0.5}, {0.5, 1, -0.5}, {0.5, 1, 0.5}, {-0.5, 1, 0.5}}));
  EXPECT_GT(card, 100);  // well over a pixel
  EXPECT_NEAR(shadow_area, card, 1e-6);
  const Agreement a = check_effects(scene, map);
  EXPECT_EQ(a.mismatches, 0u) << a.first;
  EXPECT_GT(a.shadowed, 0u);
}

// 2^30 from the origin doubles are 2^-23 apart: a triangle one ulp under
// its neighbour's plane there (stability seed 55, minimized) has a shadow
// sliver about 4e-6 px wide along their shared edge, the hit points in it
// less than an ulp from that neighbour. The tracer's candidates allow for
// that rounding: it finds the sliver where the map has it.
TEST(Effects, ShadowSliverAnUlpUnderANeighbourFarFromTheOrigin) {
  const Scene scene = reference::scene_from_json(
      R"({"camera": {"eye": [1073741824, -1073741824, -1073741816], "look_at": [1073741824, -1073741824, -1073741824],
            "width": 128, "height": 96, "near": 0.5, "projection": "orthographic", "view_height": 8},
          "lights": [{"position": [1073741821.25, -1073741824.75, -1073741823.5]}],
          "materials": {"m0": {"color": [0.8, 0.8, 0.8]}},
          "objects": [{"name": "pair", "material": "m0", "polygons": [
            [[1073741823.5, -1073741824.75, -1073741823.75], [1073741824.25, -1073741824, -1073741823.75],
             [1073741823.5, -1073741824, -1073741823.75]],
            [[1073741823.125, -1073741824, -1073741823.75], [1073741823.6875, -1073741824, -1073741823.7500001],
             [1073741823.6875, -1073741823.25, -1073741823.75]]]}]})");
  const MapData map = reference::direct_map(scene, 128, 96);
  double shadow_area = 0;
  for (const Region& r : map.regions)
    if (!r.path.empty() && (*r.path[0].lit)[0] == 0) {
      EXPECT_EQ(r.path[0].face, 1);
      for (const Ring& ring : r.rings) shadow_area += ring_area(ring);
    }
  EXPECT_GT(shadow_area, 0);
  EXPECT_LT(shadow_area, 1e-5);  // about 2.25 px long, 3e-6 to 4e-6 px wide
  const Agreement a = check_effects(scene, map);
  EXPECT_EQ(a.mismatches, 0u) << a.first;
  EXPECT_GT(a.shadowed, 0u);  // points inside the sliver were checked
}

TEST(Effects, TwoSidedFaceLitFromBehindIsInShadow) {
  // The eye sees the face's front (+z side); the light is behind it.
  const Scene scene = reference::scene_from_json(
      R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 45, "width": 64, "height": 64},
          "lights": [{"position": [0, 0, -3]}],
          "materials": {"white": {"color": [0.8, 0.8, 0.8]}},
          "objects": [{"name": "card", "material": "white", "polygons": [[[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]]}]})");
  const MapData map = reference::direct_map(scene, 64, 64);
  for (const Region& r : map.regions)
    if (!r.path.empty()) {
      ASSERT_TRUE(r.path[0].lit);
      EXPECT_EQ((*r.path[0].lit)[0], 0.0);
    }
  EXPECT_EQ(check_effects(scene, map).mismatches, 0u);
}

TEST(Effects, MirrorShowsTheBoxAndItsShadow) {
  const std::string mirror = R"({"name": "mirror", "material": "mirror",
      "polygons": [[[-3, 0, -2], [3, 0, -2], [3, 3, -2], [-3, 3, -2]]]})";
  const Scene scene = reference::scene_from_json(
      scene_json(R"({"position": [1, 4, 2]})", std::string(kFloor) + "," + kBox + "," + mirror));
  const MapData map = reference::direct_map(scene, 200, 150);
  bool box_in_mirror = false, shadow_in_mirror = false;
  for (const Region& r : map.regions)
    if (r.path.size() == 2 && r.path[0].object == "mirror") {
      EXPECT_EQ(r.path[1].event, PathEvent::reflect);
      box_in_mirror |= r.path[1].object == "box";
      shadow_in_mirror |= r.path[1].object == "floor" && (*r.path[1].lit)[0] == 0;
    }
  EXPECT_TRUE(box_in_mirror);
  EXPECT_TRUE(shadow_in_mirror);
  const Agreement a = check_effects(scene, map);
  EXPECT_EQ(a.mismatches, 0u) << a.first;
  EXPECT_GT(a.reflected, 0u);
}

TEST(Effects, OrthographicViewWithAMirrorAndShadows) {
  std::string json = scene_json(R"({"position": [1, 4, 2]})", std::string(kFloor) + "," + kBox + "," +
      R"({"name": "mirror", "material": "mirror", "polygons": [[[-3, 0, -2], [3, 0, -2], [3, 3, -2], [-3, 3, -2]]]})");
  const std::string fov = "\"fov_y_deg\": 45";
  json.replace(json.find(fov), fov.size(), "\"projection\": \"orthographic\", \"view_height\": 7");
  const Scene scene = reference::scene_from_json(json);
  ASSERT_TRUE(scene.camera.orthographic);
  const MapData map = reference::direct_map(scene, 200, 150);
  const Agreement a = check_effects(scene, map);
  EXPECT_EQ(a.mismatches, 0u) << a.first;
  EXPECT_GT(a.reflected, 0u);
  EXPECT_GT(a.shadowed, 0u);
}

// Concave faces casting and receiving shadows (issue 12's crash: a
// concave quad above a triangle, with a light, broke the shadow pass; the
// pass now takes a concave occluder by its convex pieces).
TEST(Effects, ConcaveOccluderCastsItsShadow) {
  const Scene scene = reference::scene_from_json(
      R"({"camera": {"eye": [0.3, 0.4, 3], "look_at": [0, 0, 0], "fov_y_deg": 50, "width": 97, "height": 61},
          "materials": {"r": {"color": [1, 0, 0]}, "g": {"color": [0, 1, 0]}},
          "lights": [{"type": "point", "position": [0, 2, 2], "color": [1, 1, 1], "intensity": 1}],
          "objects": [{"name": "co1", "material": "r", "polygons": [[[-1, -1, 0], [1, -1, 0], [0, 1.5, 0]]]},
                      {"name": "concave", "material": "g",
                       "polygons": [[[-1, 0, 0.3], [0, 0.2, 0.3], [1, 0, 0.3], [0, 1, 0.3]]]}]})");
  const MapData map = reference::direct_map(scene, 97, 61);
  bool shadowed = false;
  for (const Region& r : map.regions)
    if (!r.path.empty() && r.path[0].object == "co1") shadowed |= (*r.path[0].lit)[0] == 0;
  EXPECT_TRUE(shadowed);
  const Agreement a = check_effects(scene, map, 16);
  EXPECT_EQ(a.mismatches, 0u) << a.first;
}

// Its kind: random arrowheads (concave quads) over random triangles and
// over each other, lit from random points above, every region's path and
// lights checked by the exact tracer.
TEST(Effects, RandomConcaveFacesCastAndReceiveShadows) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  auto num = [](double v) { return std::to_string(std::round(v * 1024) / 1024); };
  auto point = [&](double x, double y, double z) { return "[" + num(x) + ", " + num(y) + ", " + num(z) + "]"; };
  std::size_t points = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::string objects;
    for (int k = 0; k < 4; ++k) {
      const double cx = 0.6 * u(rng), cy = 0.6 * u(rng), z = 0.25 * k, r = 0.5 + 0.3 * u(rng);
      const double a = 3.14159 * u(rng), tip = 0.1 + 0.3 * (u(rng) + 1) / 2;  // the notch's depth
      auto at = [&](double t, double rr) { return point(cx + rr * std::cos(a + t), cy + rr * std::sin(a + t), z); };
      const std::string arrow = "[" + at(0, r) + ", " + at(2.0, r) + ", " + at(3.14159, tip * r) + ", " + at(4.28, r) + "]";
      const std::string tri = "[" + at(0.5, r) + ", " + at(2.6, r) + ", " + at(4.7, r) + "]";
      if (!objects.empty()) objects += ",";
      objects += R"({"name": "o)" + std::to_string(k) + R"(", "material": "w", "polygons": [)" + (k % 2 ? tri : arrow) + "]}";
    }
    const std::string json = R"({"camera": {"eye": )" + point(0.4 * u(rng), 0.4 * u(rng), 3.5) +
                             R"(, "look_at": [0, 0, 0.3], "fov_y_deg": 50, "width": 80, "height": 60},
        "materials": {"w": {"color": [0.8, 0.8, 0.8]}},
        "lights": [{"position": )" + point(u(rng), u(rng), 2.5) + R"(}, {"position": )" + point(u(rng), u(rng), 1.6) +
                             R"(}], "objects": [)" + objects + "]}";
    const Scene scene = reference::scene_from_json(json);
    const MapData map = reference::direct_map(scene, 80, 60);
    const Agreement a = check_effects(scene, map, 6);
    EXPECT_EQ(a.mismatches, 0u) << "trial " << trial << ": " << a.first << "\n" << json;
    points += a.shadowed;
  }
  EXPECT_GT(points, 0u);  // some shadows were there to check
}

}  // namespace
}  // namespace faisceau
