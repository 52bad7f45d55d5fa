// Spherical lights (render/light_fraction.h): the lit fraction against
// exact solid angles, and the ray tracer's penumbra of a half-plane against
// the analytic fraction; a sphere of tiny radius is its point light.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "gmap/scene.h"
#include "render/light_fraction.h"
#include "render/raytracer.h"

namespace faisceau {
namespace {

using P3 = glm::dvec3;

// The share of a spherical cap of angular radius alpha (about axis a) on
// the side n·x > 0 of a plane through its apex, where a·n = sin(beta): the
// cap's circles at polar angle θ lie on that side along an arc of
// 2 acos(-tan β / tan θ), integrated against sin θ (midpoint rule, 2e5 steps).
double cap_share_beyond_plane(double alpha, double beta) {
  const int n = 200000;
  double inside = 0;
  for (int i = 0; i < n; ++i) {
    const double theta = alpha * (i + 0.5) / n;
    const double ratio = -std::tan(beta) / std::tan(theta);
    const double arc = ratio <= -1 ? 2 * M_PI : ratio >= 1 ? 0 : 2 * std::acos(ratio);
    inside += arc * std::sin(theta);
  }
  inside *= alpha / n;
  return inside / (2 * M_PI * (1 - std::cos(alpha)));
}

// A fixed sequence standing in for the ray tracer's per-pixel jitter.
struct Sequence {
  std::uint64_t state = 12345;
  double operator()() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state >> 11) * 0x1p-53;
  }
};

TEST(SphereLight, UnoccludedAndInsideAreWhollyLit) {
  Sequence u;
  const auto none = [](const P3&, double) { return false; };
  EXPECT_EQ(sphere_lit_fraction(P3(0), P3(0, 3, 0), 1, 8, u, none), 1);
  EXPECT_EQ(sphere_lit_fraction(P3(0), P3(0, 0.5, 0), 1, 8, u, [](const P3&, double) { return true; }), 1);
  EXPECT_EQ(sphere_lit_fraction(P3(0), P3(0, 3, 0), 1, 8, u, [](const P3&, double) { return true; }), 0);
}

TEST(SphereLight, SamplesMeetTheSphereInsideItsCone) {
  Sequence u;
  const P3 p(0.5, -1, 2), c(3, 4, -1);
  const double r = 1.5, d = glm::length(c - p);
  int count = 0;
  sphere_lit_fraction(p, c, r, 16, u, [&](const P3& dir, double t) {
    ++count;
    EXPECT_NEAR(glm::length(dir), 1, 1e-12);
    EXPECT_NEAR(glm::length(p + t * dir - c), r, 1e-12 * d);  // on the sphere...
    EXPECT_GE(glm::dot(dir, (c - p) / d), std::sqrt(1 - r * r / (d * d)) - 1e-12);  // ...within its cone
    EXPECT_LT(t, d);  // the near side
    return false;
  });
  EXPECT_EQ(count, 256);
}

TEST(SphereLight, HalfOccludedDiscGivesOneHalf) {
  // A plane through the axis blocks one half of the disc: with k × k strata
  // only the two strata of each ring that the plane crosses can be wrong,
  // so the error is at most 1/k.
  for (const P3& centre : {P3(0, 5, 0), P3(1, -2, 7), P3(-3, 0.5, -0.25)}) {
    const P3 axis = glm::normalize(centre);
    const P3 across = glm::normalize(glm::cross(axis, P3(0.3, 0.2, 0.9)));
    Sequence u;
    const double f = sphere_lit_fraction(P3(0), centre, 0.4 * glm::length(centre), 32, u,
                                         [&](const P3& dir, double) { return glm::dot(dir, across) > 0; });
    EXPECT_NEAR(f, 0.5, 1.0 / 32) << centre.x;
  }
}

TEST(SphereLight, PlaneOffTheAxisGivesTheExactSolidAngleShare) {
  // A plane through p at angle beta from the axis: the share is a cap
  // segment's solid angle over the cap's.
  const P3 centre(0, 4, 0);
  const double r = 1, alpha = std::asin(r / 4);
  for (const double beta : {-0.6 * alpha, -0.2 * alpha, 0.1 * alpha, 0.5 * alpha, 0.9 * alpha}) {
    const P3 n(std::cos(beta), std::sin(beta), 0);  // a·n = sin β with a = +y
    Sequence u;
    const double f = sphere_lit_fraction(P3(0), centre, r, 64, u,
                                         [&](const P3& dir, double) { return glm::dot(dir, n) <= 0; });
    EXPECT_NEAR(f, cap_share_beyond_plane(alpha, beta), 1.0 / 64) << beta;
  }
}

std::string num(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.17g", x);
  return s;
}

// A white floor (y = 0) under a light at (0, 2, 0), with a large half-plane
// occluder at y = 1 over x < 0, culled from the camera above it (it still
// blocks light); the orthographic camera sees x in [-0.5, 0.5] across
// `width` pixels, 2 rows.
Scene penumbra_scene(const std::string& light, int width) {
  const std::string json = R"({"camera": {"eye": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1],
        "projection": "orthographic", "view_height": )" +
                           num(2.0 / width) + R"(, "width": )" + std::to_string(width) + R"(, "height": 2},
      "lights": [)" + light + R"(],
      "materials": {"white": {"color": [1, 1, 1]}},
      "objects": [
        {"name": "floor", "material": "white", "polygons": [[[-10, 0, -10], [-10, 0, 10], [10, 0, 10], [10, 0, -10]]]},
        {"name": "occluder", "material": "white", "backfaces": "culled",
         "polygons": [[[-10, 1, -10], [0, 1, -10], [0, 1, 10], [-10, 1, 10]]]}]})";
  return load_scene_text(json, "penumbra.json", ".", nullptr);
}

RaytraceResult trace(const Scene& scene, int spp, int light_samples, int threads = 0) {
  RaytraceSettings s;
  s.spp = spp;
  s.light_samples = light_samples;
  s.threads = threads;
  return RayTracer(scene, ShadingMode::lit).render(s);
}

TEST(SphereLight, RaytracedPenumbraIsMonotoneAndMatchesTheAnalyticFraction) {
  const int width = 100;
  const double h = 2, r = 0.25, occluder = 1;
  const Scene scene = penumbra_scene(
      R"({"type": "sphere", "position": [0, 2, 0], "radius": 0.25, "color": [1, 1, 1], "intensity": 1})", width);
  const RaytraceResult result = trace(scene, 16, 256);
  double worst = 0, previous = -1, worst_drop = 0;
  int umbra = 0, lit = 0;
  for (int i = 0; i < width; ++i) {
    const double x = -0.5 + (i + 0.5) / width;  // the pixel centre's floor point
    const P3 p(x, 0, 0), c(0, h, 0);
    // Blocked directions cross y = 1 at x < 0: they are beyond the plane
    // through p and the occluder's edge (the z axis at y = 1).
    P3 n = glm::normalize(glm::cross(P3(0, occluder, 0) - p, P3(0, 0, 1)));
    if (glm::dot(n, P3(1, occluder, 0) - p) < 0) n = -n;  // toward the open side
    const P3 a = glm::normalize(c - p);
    const double expected =
        cap_share_beyond_plane(std::asin(r / glm::length(c - p)), std::asin(std::clamp(glm::dot(a, n), -1.0, 1.0)));
    const double lambert = a.y;  // toward the centre, floor normal +y
    const double fraction = (result.image.at(i, 0).x - kAmbient) / lambert;
    worst = std::max(worst, std::fabs(fraction - expected));
    worst_drop = std::max(worst_drop, previous - fraction);
    previous = fraction;
    umbra += std::fabs(fraction) < 1e-12;
    lit += std::fabs(fraction - 1) < 1e-3;  // the Lambert term varies across the pixel
  }
  // 16 jittered positions per pixel (the fraction is nearly linear across a
  // pixel, 0.02 a pixel at most) and 16 × 16 light strata at each: the
  // estimate is within 0.01 of the exact fraction at the pixel's centre
  // (0.006 seen), and never drops by more than 0.002 from one pixel to the
  // next (3e-5 seen).
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(worst_drop, 0.002);
  EXPECT_GT(umbra, 10);  // the umbra, wholly hidden: 0
  EXPECT_GT(lit, 10);    // wholly lit: 1
  // Coarser steps rise strictly through the penumbra.
  for (int i = 30; i + 8 <= 70; i += 8)
    EXPECT_LT(result.image.at(i, 0).x, result.image.at(i + 8, 0).x) << i;
}

TEST(SphereLight, TinySphereGivesThePointLightsImage) {
  const int width = 64;
  const Scene point = penumbra_scene(R"({"type": "point", "position": [0.1, 2, 0]})", width);
  const Scene sphere = penumbra_scene(R"({"type": "sphere", "position": [0.1, 2, 0], "radius": 1e-9})", width);
  const RaytraceResult a = trace(point, 4, 16), b = trace(sphere, 4, 16);
  double worst = 0, sum = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < width; ++x) {
      worst = std::max(worst, glm::length(a.image.at(x, y) - b.image.at(x, y)));
      sum += a.image.at(x, y).x;
    }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(sum, 2 * width * (kAmbient + 0.1));  // something is lit, and something is not:
  EXPECT_LT(sum, 2 * width * (kAmbient + 0.9));
}

TEST(SphereLight, TheFaceBlocksTheDirectionsBehindItsPlane) {
  // A sphere low over the floor's horizon (centre 0.2 above its plane, 3
  // away, radius 1): only the part of its disc above the plane lights the
  // floor point at the origin.
  const std::string json = R"({"camera": {"eye": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1],
        "projection": "orthographic", "view_height": 0.002, "width": 2, "height": 2},
      "lights": [{"type": "sphere", "position": [3, 0.2, 0], "radius": 1}],
      "materials": {"white": {"color": [1, 1, 1]}},
      "objects": [{"name": "floor", "material": "white",
                   "polygons": [[[-10, 0, -10], [-10, 0, 10], [10, 0, 10], [10, 0, -10]]]}]})";
  const RaytraceResult r = trace(load_scene_text(json, "low.json", ".", nullptr), 4, 4096);
  const P3 to(3, 0.2, 0);
  const double d = glm::length(to);
  const double share = cap_share_beyond_plane(std::asin(1 / d), std::asin(0.2 / d));
  EXPECT_GT(share, 0.55);
  EXPECT_LT(share, 0.7);
  EXPECT_NEAR(r.image.at(0, 0).x, kAmbient + share * 0.2 / d, 0.002);
}

TEST(SphereLight, PenumbraDoesNotDependOnTheThreadCount) {
  const Scene scene = penumbra_scene(R"({"type": "sphere", "position": [0, 2, 0], "radius": 0.25})", 40);
  const RaytraceResult one = trace(scene, 4, 16, 1), three = trace(scene, 4, 16, 3);
  for (int x = 0; x < 40; ++x) EXPECT_EQ(one.image.at(x, 0), three.image.at(x, 0)) << x;
}

TEST(SphereLight, LightSamplesAndShadowsSettings) {
  const Scene scene = penumbra_scene(R"({"type": "sphere", "position": [0, 2, 0], "radius": 0.25})", 20);
  RaytraceSettings s;
  s.light_samples = 0;
  EXPECT_THROW(RayTracer(scene, ShadingMode::lit).render(s), InputError);
  s.light_samples = 9;  // 3 x 3 strata
  const RaytraceResult nine = RayTracer(scene, ShadingMode::lit).render(s);
  EXPECT_EQ(nine.rays.shadow, 9u * 40u);
  s.shadows = false;  // every light unoccluded: the umbra is lit
  const RaytraceResult open = RayTracer(scene, ShadingMode::lit).render(s);
  EXPECT_EQ(open.rays.shadow, 0u);
  EXPECT_GT(open.image.at(0, 0).x, nine.image.at(0, 0).x + 0.5);
}

}  // namespace
}  // namespace faisceau
