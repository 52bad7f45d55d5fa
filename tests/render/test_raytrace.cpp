// The reference ray tracer (render/raytracer.h) against results computed
// here by hand: pixel coverage, the tie rule (also 2^20 from the origin and
// for faces closer than float can tell apart), the near plane, culled
// backfaces, shadows, a mirror, Snell refraction through a slab, total
// internal reflection, the depth limit, determinism across thread counts,
// and which rays a scene pays for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "gmap/diagnostics.h"
#include "render/raytracer.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using P3 = glm::dvec3;

std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}
std::string vec(const P3& p) { return "[" + num(p.x) + ", " + num(p.y) + ", " + num(p.z) + "]"; }
std::string polygon(const std::vector<P3>& points) {
  std::string s = "[";
  for (std::size_t i = 0; i < points.size(); ++i) s += (i ? ", " : "") + vec(points[i]);
  return s + "]";
}
// An object of one polygon; `extra` adds fields ("\"backfaces\": \"culled\"").
std::string object(const std::string& name, const std::string& material, const std::vector<P3>& points,
                   const std::string& extra = "") {
  return "{\"name\": \"" + name + "\", \"material\": \"" + material + "\", \"polygons\": [" + polygon(points) + "]" +
         (extra.empty() ? "" : ", " + extra) + "}";
}
// Orthographic camera at `eye` looking along -z, `view` scene units high.
std::string ortho_camera(const P3& eye, double view, int w, int h) {
  return "{\"eye\": " + vec(eye) + ", \"look_at\": " + vec(eye - P3(0, 0, 1)) +
         ", \"projection\": \"orthographic\", \"view_height\": " + num(view) + ", \"width\": " + std::to_string(w) +
         ", \"height\": " + std::to_string(h) + "}";
}
std::string scene_json(const std::string& camera, const std::string& materials, const std::vector<std::string>& objects,
                       const std::string& lights = "[]", int max_depth = 4) {
  std::string s = "{\"camera\": " + camera + ", \"lights\": " + lights + ", \"materials\": {" + materials +
                  "}, \"objects\": [";
  for (std::size_t i = 0; i < objects.size(); ++i) s += (i ? ", " : "") + objects[i];
  return s + "], \"render\": {\"max_depth\": " + std::to_string(max_depth) + "}}";
}
Scene scene_of(const std::string& json) { return load_scene_text(json, "test.json", ".", nullptr); }

RaytraceResult trace(const Scene& scene, int spp, ShadingMode mode, int threads = 0, std::uint64_t seed = 0) {
  RaytraceSettings s;
  s.spp = spp;
  s.threads = threads;
  s.seed = seed;
  return RayTracer(scene, mode).render(s);
}

const char* const kColours =
    "\"white\": {\"color\": [1, 1, 1]}, \"red\": {\"color\": [1, 0, 0]}, "
    "\"green\": {\"color\": [0, 1, 0]}, \"blue\": {\"color\": [0, 0, 1]}";

// Area of a polygon inside the unit pixel (x, y): Sutherland-Hodgman
// against the (convex) pixel, then the shoelace formula.
double coverage(std::vector<glm::dvec2> poly, int x, int y) {
  auto clip = [&](int axis, double bound, bool keep_above) {
    std::vector<glm::dvec2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      const bool ina = keep_above ? a[axis] >= bound : a[axis] <= bound;
      const bool inb = keep_above ? b[axis] >= bound : b[axis] <= bound;
      if (ina) out.push_back(a);
      if (ina != inb) out.push_back(a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis])));
    }
    poly = out;
  };
  clip(0, x, true), clip(0, x + 1, false), clip(1, y, true), clip(1, y + 1, false);
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    area += a.x * b.y - a.y * b.x;
  }
  return std::fabs(area) / 2;
}

TEST(Raytrace, FlatConvergesToPixelCoverage) {
  // 8x8 pixels, one scene unit each: screen (x, y) is the point (x - 4, 4 - y).
  // A concave L-shaped polygon with slanted and fractional edges.
  const std::vector<glm::dvec2> screen = {{0.7, 0.3}, {6.2, 1.1}, {5.6, 3.4}, {3.3, 3.9}, {2.9, 7.6}, {0.4, 6.8}};
  std::vector<P3> world;
  for (const auto& s : screen) world.push_back({s.x - 4, 4 - s.y, 0});
  const Scene scene = scene_of(scene_json(ortho_camera({0, 0, 10}, 8, 8, 8), kColours, {object("l", "white", world)}));
  const RaytraceResult r = trace(scene, 4096, ShadingMode::flat);
  double worst = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const double expected = coverage(screen, x, y);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(r.image.at(x, y)[c] - expected));
    }
  // 64 x 64 strata: an edge crosses ~64 of them, each off by at most 1/4096
  // with a random sign.
  EXPECT_LT(worst, 0.01);
  EXPECT_TRUE(r.seen[0]);
  EXPECT_EQ(r.rays.primary, 64u * 4096u);
  EXPECT_EQ(r.rays.shadow + r.rays.secondary, 0u);
}

// Two coplanar, overlapping quads on a tilted plane (their vertices differ,
// so their double planes differ by rounding), seen in perspective from
// `offset` + (0, 0, 6): every pixel of the overlap shows the first object.
void expect_first_wins(const P3& offset, const std::string& first, const std::string& second) {
  const P3 n = glm::normalize(P3(1, 2, 7));
  const P3 e1 = glm::normalize(glm::cross(n, P3(0, 1, 0))), e2 = glm::cross(n, e1);
  auto quad = [&](double a0, double b0, double a1, double b1) {
    return std::vector<P3>{offset + a0 * e1 + b0 * e2, offset + a1 * e1 + b0 * e2, offset + a1 * e1 + b1 * e2,
                           offset + a0 * e1 + b1 * e2};
  };
  const std::string camera = "{\"eye\": " + vec(offset + P3(0, 0, 6)) + ", \"look_at\": " + vec(offset) +
                             ", \"fov_y_deg\": 30, \"width\": 32, \"height\": 32, \"near\": 0.01}";
  const Scene scene = scene_of(scene_json(
      camera, kColours, {object("a", first, quad(-1.3, -1.1, 0.9, 1.7)), object("b", second, quad(-1.7, -1.6, 1.4, 1.2))}));
  const RaytraceResult r = trace(scene, 1, ShadingMode::flat);
  const glm::dvec3 want = first == "red" ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  int overlap = 0;
  for (int y = 12; y < 20; ++y)
    for (int x = 12; x < 20; ++x) {  // the centre of the screen is inside both quads
      EXPECT_EQ(r.image.at(x, y), want) << "pixel " << x << "," << y;
      ++overlap;
    }
  EXPECT_EQ(overlap, 64);
}

TEST(Raytrace, CoplanarTiesGoToTheLowestSourceIndex) {
  expect_first_wins({0, 0, 0}, "red", "green");
  expect_first_wins({0, 0, 0}, "green", "red");
}

TEST(Raytrace, CoplanarTiesHoldFarFromTheOrigin) {
  // 2^20 from the origin a float has 1/16 resolution: Embree alone cannot
  // order these hits.
  const P3 far(1048576, -1048576, 1048576);
  expect_first_wins(far, "red", "green");
  expect_first_wins(far, "green", "red");
}

TEST(Raytrace, FacesCloserThanFloatResolutionAreOrderedInDouble) {
  // Two parallel quads 1e-9 apart, 4 units from the centre of the scene's
  // box (the backdrop makes it so), where float resolves 5e-7: the nearer
  // one is seen, listed first or second; 1e-9 is far above the 1e-12 tie
  // tolerance.
  const std::vector<P3> back = {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}};
  std::vector<P3> front = back;
  for (auto& p : front) p.z = 1e-9;
  const std::string backdrop = object("backdrop", "blue", {{-4, -4, -8}, {4, -4, -8}, {4, 4, -8}, {-4, 4, -8}});
  for (const bool front_first : {false, true}) {
    const std::string b = object("back", "red", back), f = object("front", "green", front);
    const Scene scene = scene_of(scene_json(ortho_camera({0.1, 0.2, 10}, 4, 16, 16), kColours,
                                            {front_first ? f : b, front_first ? b : f, backdrop}));
    const RaytraceResult r = trace(scene, 1, ShadingMode::flat);
    for (const auto& p : r.image.pixels) EXPECT_EQ(p, glm::dvec3(0, 1, 0)) << "front first: " << front_first;
    EXPECT_EQ(r.seen[0], front_first);
    EXPECT_EQ(r.seen[1], !front_first);
  }
}

// A black, perfect mirror at z = 0 facing +z, seen by an orthographic camera
// from z = 10; more objects in `others`.
std::string mirror_scene(const std::vector<std::string>& others, int max_depth = 4, const std::string& lights = "[]") {
  std::vector<std::string> objects = {object("mirror", "mirror", {{-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0}})};
  objects.insert(objects.end(), others.begin(), others.end());
  return scene_json(ortho_camera({0, 0, 10}, 2, 8, 8),
                    std::string(kColours) + ", \"mirror\": {\"color\": [0.1, 0.1, 0.1], \"reflect\": 0.9}", objects,
                    lights, max_depth);
}
const std::vector<P3> kBehindCamera = {{-4, -4, 20}, {-4, 4, 20}, {4, 4, 20}, {4, -4, 20}};  // normal -z

TEST(Raytrace, MirrorShowsWhatIsBehindTheCamera) {
  // The green quad is behind the orthographic camera's eye plane: only its
  // reflection is seen. No lights: local colours are ambient only.
  const Scene scene = scene_of(mirror_scene({object("green", "green", kBehindCamera)}));
  const RaytraceResult lit = trace(scene, 1, ShadingMode::lit);
  const glm::dvec3 want = 0.1 * kAmbient * glm::dvec3(1) + 0.9 * kAmbient * glm::dvec3(0, 1, 0);
  for (const auto& p : lit.image.pixels)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], want[c], 1e-12);
  EXPECT_EQ(lit.rays.secondary, 64u);
  EXPECT_EQ(lit.rays.shadow, 0u);
  EXPECT_TRUE(lit.seen[0]);
  EXPECT_FALSE(lit.seen[1]);  // seen only through the mirror
  // Flat: the mirror's own colour. Depth 0: the reflection is black.
  for (const auto& p : trace(scene, 1, ShadingMode::flat).image.pixels) EXPECT_EQ(p, glm::dvec3(0.1));
  const RaytraceResult shallow = trace(scene_of(mirror_scene({object("green", "green", kBehindCamera)}, 0)), 1,
                                       ShadingMode::lit);
  for (const auto& p : shallow.image.pixels)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], 0.1 * kAmbient, 1e-12);
  EXPECT_EQ(shallow.rays.secondary, 0u);
}

TEST(Raytrace, NearPlaneClipsOnlySightLinesFromTheEye) {
  // Perspective eye at z = 10 (near 1) looking at the mirror; a red quad at
  // z = 9.5 fills the view but lies before the near plane: the eye sees
  // through it, its reflection is seen.
  const std::string camera = "{\"eye\": [0, 0, 10], \"look_at\": [0, 0, 0], \"fov_y_deg\": 20, \"width\": 8, "
                             "\"height\": 8, \"near\": 1}";
  const Scene scene = scene_of(scene_json(
      camera, std::string(kColours) + ", \"mirror\": {\"color\": [0, 0, 0], \"reflect\": 1}",
      {object("mirror", "mirror", {{-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0}}),
       object("red", "red", {{-6, -6, 9.5}, {6, -6, 9.5}, {6, 6, 9.5}, {-6, 6, 9.5}})}));
  const RaytraceResult r = trace(scene, 1, ShadingMode::lit);
  for (const auto& p : r.image.pixels) {
    EXPECT_NEAR(p.x, kAmbient, 1e-12);
    EXPECT_EQ(p.y, 0);
  }
  EXPECT_FALSE(r.seen[1]);
}

TEST(Raytrace, CulledBackfacesAreSeenOnlyFromTheirNormalSide) {
  const std::vector<P3> toward = {{-3, -3, 1}, {3, -3, 1}, {3, 3, 1}, {-3, 3, 1}};  // normal +z: faces the eye
  const std::vector<P3> away(toward.rbegin(), toward.rend());
  const std::vector<P3> wall = {{-5, -5, -1}, {5, -5, -1}, {5, 5, -1}, {-5, 5, -1}};
  auto seen_colour = [&](const std::vector<P3>& quad, const std::string& backfaces) {
    const Scene s = scene_of(scene_json(ortho_camera({0, 0, 10}, 2, 4, 4), kColours,
                                        {object("q", "red", quad, "\"backfaces\": \"" + backfaces + "\""),
                                         object("wall", "blue", wall)}));
    return trace(s, 1, ShadingMode::flat).image.at(2, 2);
  };
  EXPECT_EQ(seen_colour(toward, "culled"), glm::dvec3(1, 0, 0));
  EXPECT_EQ(seen_colour(away, "culled"), glm::dvec3(0, 0, 1));
  EXPECT_EQ(seen_colour(away, "visible"), glm::dvec3(1, 0, 0));
  // Culled from behind in a mirror too: the green quad behind the camera
  // faces away from the mirror.
  const std::vector<P3> facing_away(kBehindCamera.rbegin(), kBehindCamera.rend());
  const Scene mirrored = scene_of(mirror_scene({object("green", "green", facing_away, "\"backfaces\": \"culled\"")}));
  EXPECT_NEAR(trace(mirrored, 1, ShadingMode::lit).image.at(3, 3).y, 0.1 * kAmbient, 1e-12);
}

TEST(Raytrace, ShadowsFollowTheContract) {
  // A white floor (y = 0, normal +y) seen from above, a point light at
  // (0, 4, 0) and between them an occluder at y = 2 over [-1, 1]^2 facing
  // down with culled backfaces: invisible from above, but every face
  // blocks light, so the floor over [-2, 2]^2 is in shadow.
  const std::string camera = "{\"eye\": [0, 10, 0], \"look_at\": [0, 0, 0], \"up\": [0, 0, -1], "
                             "\"projection\": \"orthographic\", \"view_height\": 10, \"width\": 100, \"height\": 100}";
  const Scene scene = scene_of(scene_json(
      camera, kColours,
      {object("floor", "white", {{-5, 0, -5}, {-5, 0, 5}, {5, 0, 5}, {5, 0, -5}}),
       object("occluder", "white", {{-1, 2, -1}, {1, 2, -1}, {1, 2, 1}, {-1, 2, 1}}, "\"backfaces\": \"culled\"")},
      "[{\"type\": \"point\", \"position\": [0, 4, 0]}]"));
  ASSERT_LT(scene.faces[1].normal.y, 0);
  const RaytraceResult r = trace(scene, 1, ShadingMode::lit);
  // Screen (x, y) is the floor point (x/10 - 5, 0, y/10 - 5).
  auto floor_at = [&](double X, double Z) { return r.image.at(int((X + 5) * 10), int((Z + 5) * 10)).x; };
  EXPECT_NEAR(floor_at(0.05, 0.05), kAmbient, 1e-12);
  EXPECT_NEAR(floor_at(-1.85, 1.55), kAmbient, 1e-12);
  // Lit: ambient + Lambert, 4 / |(x, 4, z)|, which moves by < 0.01 over a pixel.
  EXPECT_NEAR(floor_at(3.05, 0.05), kAmbient + 4 / std::hypot(3.05, 4.0), 0.01);
  EXPECT_NEAR(floor_at(-2.35, -2.45), kAmbient + 4 / std::sqrt(2.35 * 2.35 + 16 + 2.45 * 2.45), 0.01);
  EXPECT_GT(r.rays.shadow, 0u);
  EXPECT_FALSE(r.seen[1]);

  // A two-sided quad lit from behind is in shadow (the light must be on the
  // side being looked at); lit from the front it is not.
  for (const double light_z : {-5.0, 5.0}) {
    const Scene one = scene_of(scene_json(ortho_camera({0, 0, 10}, 0.1, 2, 2), kColours,
                                          {object("q", "white", {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}})},
                                          "[{\"type\": \"point\", \"position\": [0, 0, " + num(light_z) + "]}]"));
    const RaytraceResult q = trace(one, 1, ShadingMode::lit);
    EXPECT_NEAR(q.image.at(0, 0).x, light_z < 0 ? kAmbient : kAmbient + 1, 1e-3);
    EXPECT_EQ(q.rays.shadow, light_z < 0 ? 0u : 4u);  // no shadow ray toward a light behind the face
  }
}

TEST(Raytrace, GlassSlabDisplacesSightLinesAsSnellSays) {
  // A slab of thickness h = 1, ior 1.5, tilted 45 degrees about y, in front
  // of a wall red for x < 0, green for x > 0. Orthographic sight lines
  // (along -z) come out parallel, shifted toward -x by
  // h sin(i - r) / cos r: the edge is seen at x = +shift.
  const double i = M_PI / 4, r = std::asin(std::sin(i) / 1.5), shift = std::sin(i - r) / std::cos(r);
  const P3 n(std::sin(i), 0, std::cos(i)), along(std::cos(i), 0, -std::sin(i)), up(0, 1, 0);
  auto face = [&](double offset, bool outward_is_n) {
    std::vector<P3> q = {offset * n - 8.0 * along - 3.0 * up, offset * n + 8.0 * along - 3.0 * up,
                         offset * n + 8.0 * along + 3.0 * up, offset * n - 8.0 * along + 3.0 * up};
    if (!outward_is_n) std::reverse(q.begin(), q.end());
    return q;
  };
  ASSERT_GT(glm::dot(glm::cross(face(0.5, true)[1] - face(0.5, true)[0], face(0.5, true)[2] - face(0.5, true)[1]), n), 0);
  const std::string materials = std::string(kColours) + ", \"glass\": {\"color\": [0, 0, 0], \"transmit\": 1, \"ior\": 1.5}";
  // 200 x 20 pixels over 10 x 1 scene units: 0.05 units per pixel.
  const Scene scene = scene_of(scene_json(
      ortho_camera({0, 0, 10}, 1, 200, 20), materials,
      {object("front", "glass", face(0.5, true)), object("back", "glass", face(-0.5, false)),
       object("left", "red", {{-6, -3, -8}, {0, -3, -8}, {0, 3, -8}, {-6, 3, -8}}),
       object("right", "green", {{0, -3, -8}, {6, -3, -8}, {6, 3, -8}, {0, 3, -8}})}));
  const RaytraceResult image = trace(scene, 1, ShadingMode::lit);
  const double edge = 100 + shift / 0.05;  // ~106.6 px
  ASSERT_GT(edge, 106);
  ASSERT_LT(edge, 107);
  for (int y = 0; y < 20; ++y) {
    for (int x = 90; x < 106; ++x) {
      EXPECT_NEAR(image.image.at(x, y).x, kAmbient, 1e-12) << x << "," << y;
      EXPECT_EQ(image.image.at(x, y).y, 0) << x << "," << y;
    }
    for (int x = 107; x < 120; ++x) EXPECT_NEAR(image.image.at(x, y).y, kAmbient, 1e-12) << x << "," << y;
  }
  EXPECT_EQ(image.rays.secondary, 2u * 200u * 20u);  // in and out, no total internal reflection
}

TEST(Raytrace, TotalInternalReflectionFollowsTheMirrorDirection) {
  // A glass face whose normal m makes 60 degrees with the sight lines
  // (0, 0, -1) and points along them: they leave the glass (1.5 -> 1)
  // beyond the critical angle of 41.8 degrees, so they are reflected, to
  // the red quad; straight on (or refracted) they would meet the green wall.
  const double a = M_PI / 3;
  const P3 m(std::sin(a), 0, -std::cos(a)), d(0, 0, -1), y(0, 1, 0);
  ASSERT_NEAR(glm::dot(d, m), 0.5, 1e-15);
  const P3 in_plane = glm::cross(m, y);
  std::vector<P3> glass = {-4.0 * in_plane - 4.0 * y, 4.0 * in_plane - 4.0 * y, 4.0 * in_plane + 4.0 * y,
                           -4.0 * in_plane + 4.0 * y};
  if (glm::dot(glm::cross(glass[1] - glass[0], glass[2] - glass[1]), m) < 0) std::reverse(glass.begin(), glass.end());
  const P3 reflected = d - 2 * glm::dot(d, m) * m, at = 3.0 * reflected;
  const P3 side = glm::normalize(glm::cross(reflected, y));
  const std::vector<P3> red = {at - 2.0 * side - 2.0 * y, at + 2.0 * side - 2.0 * y, at + 2.0 * side + 2.0 * y,
                               at - 2.0 * side + 2.0 * y};
  const std::vector<P3> green = {{-8, -8, -6}, {8, -8, -6}, {8, 8, -6}, {-8, 8, -6}};
  const std::string materials =
      std::string(kColours) + ", \"glass\": {\"color\": [0, 0, 0], \"transmit\": 1, \"ior\": 1.5}";
  const Scene scene = scene_of(scene_json(ortho_camera({0, 0, 5}, 0.2, 2, 2), materials,
                                          {object("glass", "glass", glass), object("red", "red", red),
                                           object("green", "green", green)}));
  ASSERT_GT(glm::dot(scene.faces[0].normal, m), 0.999);
  const RaytraceResult r = trace(scene, 1, ShadingMode::lit);
  for (const auto& p : r.image.pixels) {
    EXPECT_NEAR(p.x, kAmbient, 1e-12);
    EXPECT_EQ(p.y, 0);
  }
  EXPECT_FALSE(r.seen[1]);
}

TEST(Raytrace, SameImageOnAnyThreadCount) {
  Scene scene = load_scene(test::data_path("scenes/cornell-box.json"), nullptr);
  RaytraceSettings s;
  s.width = 48, s.height = 40, s.spp = 3;
  const RayTracer tracer(scene, ShadingMode::lit);
  s.threads = 1;
  const RaytraceResult one = tracer.render(s);
  s.threads = 3;
  const RaytraceResult three = tracer.render(s);
  EXPECT_EQ(one.image.pixels, three.image.pixels);
  EXPECT_EQ(one.seen, three.seen);
  EXPECT_EQ(one.rays.primary, 48u * 40u * 4u);  // 3 samples asked: 2 x 2 strata
  EXPECT_GT(one.rays.shadow, 0u);
  EXPECT_EQ(one.rays.secondary, 0u);  // no mirror or glass in the box
  s.seed = 7;
  EXPECT_NE(tracer.render(s).image.pixels, one.image.pixels);
  // Flat shading casts no shadow rays.
  EXPECT_EQ(RayTracer(scene, ShadingMode::flat).render(s).rays.shadow, 0u);
}

TEST(Raytrace, BadSamplesPerPixelIsAnInputError) {
  const Scene scene = load_scene(test::data_path("scenes/cornell-box.json"), nullptr);
  RaytraceSettings s;
  s.spp = 0;
  EXPECT_THROW(RayTracer(scene, ShadingMode::flat).render(s), InputError);
}

}  // namespace
}  // namespace faisceau
