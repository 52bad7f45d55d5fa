// Shadows and mirrors in the map (Algorithm 4-1), against an exact tracer
// written here: at interior points of every region, the sight line is
// followed in exact rationals (Epeck) from the eye through each `reflect`
// element, and at each face met a shadow segment toward every light is
// tested against every face. Zero mismatches, on every data scene with
// lights or mirrors and on hand-made cases. `refract` elements follow the
// program's approximation and are not followed (CONTRACT.md section 5).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "beams/scene_grid.h"
#include "support/test_support.h"
#include "support/reference_map_checks.h"

namespace faisceau {
namespace {

using K = CGAL::Epeck;
using P3 = K::Point_3;
using V3 = K::Vector_3;
using FT = K::FT;

P3 ex(const Vec3& p) { return P3(p.x, p.y, p.z); }
V3 exv(const Vec3& v) { return V3(v.x, v.y, v.z); }

// A scene face as the tracer sees it: its corners and the plane through
// corner 0 and the two corners spanning the largest triangle with it (the
// reference ray cast's choice for faces planar only within the contract's
// tolerance); a point of that plane is on the face when it is inside the
// polygon of the corners seen along the plane's dominant axis (exact:
// crossing number, edges included), so concave faces are what they are.
struct TracedFace {
  int source;
  std::vector<P3> corners;
  P3 at;
  V3 normal;
  int drop;  // the dominant axis of the normal

  // Is p (on the plane) inside or on the polygon?
  bool holds(const P3& p) const {
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    auto c = [](const P3& q, int k) { return k == 0 ? q.x() : k == 1 ? q.y() : q.z(); };
    const FT pu = c(p, u), pv = c(p, v);
    bool inside = false;
    for (std::size_t i = 0, j = corners.size() - 1; i < corners.size(); j = i++) {
      const FT au = c(corners[j], u), av = c(corners[j], v), bu = c(corners[i], u), bv = c(corners[i], v);
      const FT cross = (bu - au) * (pv - av) - (bv - av) * (pu - au);
      // On the edge: collinear and between its ends.
      if (CGAL::is_zero(cross) && CGAL::min(au, bu) <= pu && pu <= CGAL::max(au, bu) && CGAL::min(av, bv) <= pv &&
          pv <= CGAL::max(av, bv))
        return true;
      if ((av > pv) != (bv > pv)) {
        // The edge crosses the line v = pv to the right of p?
        const bool up = bv > av;
        if (up ? cross > 0 : cross < 0) inside = !inside;
      }
    }
    return inside;
  }
};

class ExactTracer {
 public:
  ExactTracer(const Scene& scene, int width, int height)
      : scene_(scene), frame_(reference::contract_frame(scene.camera, width, height)), grid_(scene) {
    for (const Face& f : scene.faces) {
      TracedFace t;
      t.source = f.source;
      for (std::uint32_t k = 0; k < f.corner_count; ++k) t.corners.push_back(ex(scene.corner(f, k)));
      std::size_t b = 1, d = 2;
      FT best = -1;
      for (std::size_t i = 1; i + 1 < t.corners.size(); ++i)
        for (std::size_t j = i + 1; j < t.corners.size(); ++j) {
          const V3 n = CGAL::cross_product(t.corners[i] - t.corners[0], t.corners[j] - t.corners[0]);
          if (n * n > best) best = n * n, b = i, d = j;
        }
      t.at = t.corners[0];
      t.normal = CGAL::cross_product(t.corners[b] - t.corners[0], t.corners[d] - t.corners[0]);
      const FT ax = CGAL::abs(t.normal.x()), ay = CGAL::abs(t.normal.y()), az = CGAL::abs(t.normal.z());
      t.drop = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
      faces_.push_back(std::move(t));
    }
    const GridBox box = grid_.bounds();
    far_ = 4 * (glm::length(box.hi - box.lo) + glm::length(frame_.eye - box.lo)) + 1;
  }

  struct Element {
    int face;
    std::vector<double> lit;
  };

  // The path through screen point (x, y), as far as `reflect` goes (at most
  // `elements` faces).
  std::vector<Element> trace(double x, double y, std::size_t elements) const {
    const FT a = FT(frame_.width) / FT(frame_.height);
    const FT sx = (FT(2) * FT(x) / FT(frame_.width) - 1) * FT(frame_.t) * a;
    const FT sy = (1 - FT(2) * FT(y) / FT(frame_.height)) * FT(frame_.t);
    P3 origin = ex(frame_.eye);
    V3 dir = exv(frame_.f) + exv(frame_.r) * sx + exv(frame_.u) * sy;
    if (frame_.orthographic) {
      origin = origin + exv(frame_.r) * sx + exv(frame_.u) * sy;
      dir = exv(frame_.f);
    }
    std::vector<Element> out;
    bool primary = true;
    while (out.size() < elements) {
      const std::optional<Hit> hit = nearest(origin, dir, primary);
      if (!hit) break;
      Element e{hit->source, {}};
      for (const PointLight& light : scene_.lights) e.lit.push_back(lit(*hit, dir, light.position) ? 1.0 : 0.0);
      out.push_back(e);
      const Material& m = material(hit->source);
      if (m.reflect <= 0) break;
      const V3 n = hit->normal;
      dir = dir - n * (FT(2) * (dir * n) / (n * n));
      origin = hit->point;
      primary = false;
    }
    return out;
  }

 private:
  struct Hit {
    int source;
    P3 point;
    V3 normal;
    FT t;
  };

  const Material& material(int source) const {
    for (const Face& f : scene_.faces)
      if (f.source == source) return scene_.materials[scene_.objects[f.object].material];
    return scene_.materials.front();
  }

  // Nearest face along origin + t dir, t > 0 (and z >= near for the eye's
  // sight lines); ties to the lowest source index.
  // Candidates from the scene grid (beams/scene_grid.h, itself tested
  // against brute force): the faces along a segment well past the scene,
  // or toward the light. The grid takes doubles: a face it missed because
  // of that rounding would show here as a mismatch, never hide one.
  std::vector<const TracedFace*> along(const P3& from, const Vec3& to) const {
    std::vector<const TracedFace*> out;
    const Vec3 p(CGAL::to_double(from.x()), CGAL::to_double(from.y()), CGAL::to_double(from.z()));
    for (const std::uint32_t f : grid_.faces_in_segment(p, to)) out.push_back(&faces_[f]);
    return out;
  }

  std::optional<Hit> nearest(const P3& origin, const V3& dir, bool primary) const {
    std::optional<Hit> best;
    const Vec3 d(CGAL::to_double(dir.x()), CGAL::to_double(dir.y()), CGAL::to_double(dir.z()));
    const Vec3 o(CGAL::to_double(origin.x()), CGAL::to_double(origin.y()), CGAL::to_double(origin.z()));
    for (const TracedFace* candidate : along(origin, o + glm::normalize(d) * far_)) {
      const TracedFace& face = *candidate;
      const FT along = face.normal * dir;
      if (CGAL::is_zero(along)) continue;
      const FT t = (face.normal * (face.at - origin)) / along;
      if (t <= 0) continue;
      const P3 p = origin + dir * t;
      if (primary && (p - ex(frame_.eye)) * exv(frame_.f) < FT(frame_.near)) continue;
      if (!face.holds(p)) continue;
      if (!best || t < best->t || (t == best->t && face.source < best->source)) best = Hit{face.source, p, face.normal, t};
    }
    return best;
  }

  // The contract's rule: the open segment to the light meets no face, and
  // the light is on the side of the face's plane being looked at.
  bool lit(const Hit& hit, const V3& dir, const Vec3& light) const {
    const P3 l = ex(light);
    if (CGAL::sign(hit.normal * (l - hit.point)) != -CGAL::sign(hit.normal * dir)) return false;
    for (const TracedFace* candidate : along(hit.point, light)) {
      const TracedFace& face = *candidate;
      const FT a = face.normal * (hit.point - face.at), b = face.normal * (l - face.at);
      // The open segment meets the plane strictly between its ends, at one
      // point (a face containing the segment, or the point, blocks nothing).
      if (CGAL::is_zero(a) || CGAL::is_zero(b) || CGAL::sign(a) == CGAL::sign(b)) continue;
      const P3 x = hit.point + (l - hit.point) * (a / (a - b));
      if (face.holds(x)) return false;
    }
    return true;
  }

  const Scene& scene_;
  reference::ContractFrame frame_;
  SceneGrid grid_;
  std::vector<TracedFace> faces_;  // per scene face
  double far_ = 1;
};

bool inside_ring(const Ring& ring, const glm::dvec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    if ((ring[i].y > p.y) != (ring[j].y > p.y) &&
        p.x < (ring[j].x - ring[i].x) * (p.y - ring[i].y) / (ring[j].y - ring[i].y) + ring[i].x)
      in = !in;
  return in;
}

double distance_to_rings(const Region& r, const glm::dvec2& p) {
  double best = INFINITY;
  for (const Ring& ring : r.rings)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const glm::dvec2 a = ring[k], b = ring[(k + 1) % ring.size()], ab = b - a;
      const double len2 = ab.x * ab.x + ab.y * ab.y;
      const double t = len2 > 0 ? std::clamp(((p - a).x * ab.x + (p - a).y * ab.y) / len2, 0.0, 1.0) : 0;
      const glm::dvec2 q = a + t * ab;
      best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
    }
  return best;
}

// Up to `per_region` points well inside each region (1e-6 px from its
// rings), by rejection in its bounding box.
std::vector<std::pair<int, glm::dvec2>> interior_points(const MapData& map, int per_region) {
  std::mt19937_64 rng(7);
  std::vector<std::pair<int, glm::dvec2>> out;
  for (const Region& r : map.regions) {
    glm::dvec2 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : r.rings[0]) lo = glm::min(lo, p), hi = glm::max(hi, p);
    int found = 0;
    for (int attempt = 0; attempt < 4000 && found < per_region; ++attempt) {
      const glm::dvec2 p(std::uniform_real_distribution<double>(lo.x, hi.x)(rng),
                         std::uniform_real_distribution<double>(lo.y, hi.y)(rng));
      if (!inside_ring(r.rings[0], p)) continue;
      bool in_hole = false;
      for (std::size_t h = 1; h < r.rings.size(); ++h) in_hole |= inside_ring(r.rings[h], p);
      if (in_hole || distance_to_rings(r, p) < 1e-6) continue;
      out.push_back({r.id, p});
      ++found;
    }
  }
  return out;
}

struct Agreement {
  std::size_t points = 0, mismatches = 0, reflected = 0, shadowed = 0;
  std::string first;
};

// Every region's path against the exact tracer at its interior points.
Agreement check_effects(const Scene& scene, const MapData& map, int per_region = 12) {
  const ExactTracer tracer(scene, map.width, map.height);
  Agreement out;
  for (const auto& [id, p] : interior_points(map, per_region)) {
    const Region& region = map.regions[std::size_t(id)];
    std::size_t followed = 0;
    while (followed < region.path.size() && region.path[followed].event != PathEvent::refract) ++followed;
    const auto traced = tracer.trace(p.x, p.y, followed);
    ++out.points;
    bool same = traced.size() == followed || (followed < region.path.size() && traced.size() >= followed);
    for (std::size_t k = 0; same && k < followed; ++k) {
      const PathElement& e = region.path[k];
      same = k < traced.size() && traced[k].face == e.face && e.lit && *e.lit == traced[k].lit;
      if (k > 0) ++out.reflected;
      if (e.lit)
        for (double v : *e.lit) out.shadowed += v == 0;
    }
    // Where the map's path ends (the background, or a mirror not truncated)
    // the sight line must meet nothing further.
    if (same && followed == region.path.size() && (region.path.empty() || !region.path.back().truncated))
      same = tracer.trace(p.x, p.y, followed + 1).size() == followed;
    if (!same) {
      if (out.mismatches == 0) {
        std::ostringstream s;
        s << "region " << id << " at (" << p.x << ", " << p.y << "): map";
        for (const auto& e : region.path) {
          s << " " << e.face << "/";
          if (e.lit)
            for (double v : *e.lit) s << v;
        }
        s << ", traced";
        for (const auto& e : traced) {
          s << " " << e.face << "/";
          for (double v : e.lit) s << v;
        }
        out.first = s.str();
      }
      ++out.mismatches;
    }
  }
  return out;
}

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
