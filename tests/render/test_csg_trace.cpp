// Lines against CSG solids (render/csg_trace.h) and the ray tracer on
// them: spans against brute-force membership on random trees and lines,
// span ends on the surface with outward normals, a polyhedron crossed
// exactly through its edges and corners, a placed (scaled, rotated)
// sphere hit where the ellipsoid is, culled backfaces, and raytrace's
// flat colours, Lambert shading with the true normal and shadows cast by
// a CSG solid.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "render/csg_trace.h"
#include "render/raytracer.h"
#include "support/random_csg.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using P3 = glm::dvec3;

TEST(CsgTrace, SpansAgreeWithBruteForceMembership) {
  test::RandomCsg random(11);
  int inside = 0, outside = 0;
  for (int t = 0; t < 300; ++t) {
    const CsgTree tree = random.tree(3);
    const CsgLineTracer tracer(tree);
    for (int i = 0; i < 100; ++i) {
      // Half the lines through a point near a primitive's first point, where the solid often is.
      const CsgNode& near = tree.nodes[std::size_t(random.uniform(0, double(tree.nodes.size())))];
      const P3 p = i % 2 ? random.point(1.3) : near.a + random.point(0.3);
      const P3 d = random.direction() * random.uniform(0.5, 2);
      const auto spans = tracer.spans(p, d);
      for (std::size_t k = 0; k < spans.size(); ++k) {
        const CsgSpan& s = spans[k];
        ASSERT_LT(s.in.t, s.out.t);
        if (k > 0) {
          ASSERT_LT(spans[k - 1].out.t, s.in.t);  // disjoint, touching ones merged
        }
        // Both ends on the surface, the normals outward.
        EXPECT_LE(std::fabs(signed_distance_bound(tree, p + s.in.t * d)), 1e-9) << t;
        EXPECT_LE(std::fabs(signed_distance_bound(tree, p + s.out.t * d)), 1e-9) << t;
        EXPECT_LE(glm::dot(s.in.normal, d), 1e-9 * glm::length(s.in.normal)) << t;
        EXPECT_GE(glm::dot(s.out.normal, d), -1e-9 * glm::length(s.out.normal)) << t;
      }
      if (std::fabs(signed_distance_bound(tree, p)) < 1e-7) continue;
      bool in = false;
      for (const CsgSpan& s : spans) in = in || (s.in.t < 0 && s.out.t > 0);
      ASSERT_EQ(in, test::brute_inside(tree, 0, p)) << "tree " << t << " line " << i;
      ++(in ? inside : outside);
    }
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 10000);
}

// A cube [-1, 1]^3 as a polyhedron of 12 triangles (each side split along a diagonal).
CsgTree cube_polyhedron() {
  CsgTree tree;
  tree.nodes.resize(1);
  tree.nodes[0].shape = CsgShape::polyhedron;
  tree.nodes[0].leaf = 0;
  tree.nodes[0].polyhedron = 0;
  tree.leaf_count = 1;
  CsgTree box;
  box.nodes.resize(1);
  box.nodes[0].shape = CsgShape::box;
  box.nodes[0].a = P3(-1), box.nodes[0].b = P3(1);
  tree.polyhedra.push_back(tessellate_leaf(box, box.nodes[0], 3));
  return tree;
}

TEST(CsgTrace, PolyhedronCrossedThroughEdgesAndCornersExactlyOnce) {
  const CsgTree tree = cube_polyhedron();
  const CsgLineTracer tracer(tree);
  // Lines along each axis through a grid that holds the sides' diagonals,
  // edges and corners; and along the cube's diagonals through its corners.
  int lines = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int i = -8; i <= 8; ++i)
      for (int j = -8; j <= 8; ++j) {
        P3 o(0), d(0);
        o[(axis + 1) % 3] = i / 4.0, o[(axis + 2) % 3] = j / 4.0, o[axis] = -3;
        d[axis] = 1;
        const auto spans = tracer.spans(o, d);
        if (std::abs(i) < 4 && std::abs(j) < 4) {
          ASSERT_EQ(spans.size(), 1u) << axis << " " << i << " " << j;
          EXPECT_EQ(spans[0].in.t, 2);
          EXPECT_EQ(spans[0].out.t, 4);
        } else {
          EXPECT_LE(spans.size(), 1u);  // along a side or outside: at most the side's own span
          if (std::abs(i) > 4 || std::abs(j) > 4) {
            EXPECT_TRUE(spans.empty());
          }
        }
        ++lines;
      }
  for (const P3 d : {P3(1, 1, 1), P3(-1, 1, 1), P3(1, -1, 1), P3(1, 1, -1)}) {
    const auto spans = tracer.spans(-2.0 * d, d);
    ASSERT_EQ(spans.size(), 1u);
    EXPECT_DOUBLE_EQ(spans[0].in.t, 1);
    EXPECT_DOUBLE_EQ(spans[0].out.t, 3);
  }
  EXPECT_EQ(lines, 3 * 17 * 17);
}

const char* kCamera =
    R"("camera": {"eye": [0, 0, 10], "look_at": [0, 0, 0], "projection": "orthographic", "view_height": 8,
                  "width": 64, "height": 64})";

Scene scene_of(const std::string& objects, const std::string& lights = "[]") {
  return load_scene_text(std::string("{") + kCamera + R"(, "lights": )" + lights +
                             R"(, "materials": {"red": {"color": [0.8, 0.2, 0.1]}, "grey": {"color": [0.5, 0.5, 0.5]}},
                             "objects": [)" + objects + "]}",
                         "t.json", ".", nullptr);
}

TEST(CsgTrace, PlacedSphereIsHitWhereTheEllipsoidIs) {
  // A unit sphere scaled by (2, 1, 0.5), turned 30 degrees about z, moved.
  const Scene scene = scene_of(R"({"name": "e", "material": "red", "backfaces": "culled",
      "transform": {"scale": [2, 1, 0.5], "rotate_deg": [0, 0, 30], "translate": [0.5, -0.25, 1]},
      "csg": {"sphere": {"center": [0, 0, 0], "radius": 1}}})");
  const CsgSceneTracer tracer(scene);
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const auto to_local = [&](const P3& p) {  // the inverse placement
    const P3 q = p - P3(0.5, -0.25, 1);
    return P3((c * q.x + s * q.y) / 2, -s * q.x + c * q.y, q.z / 0.5);
  };
  test::RandomCsg random(3);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const P3 o = random.point(2.5) + P3(0.5, -0.25, 6), d = glm::normalize(P3(0, 0, -1) + 0.3 * random.point());
    const CsgSceneTracer::Hit h = tracer.nearest(o, d, 0, INFINITY, true);
    // Brute force: march the line in local coordinates.
    double first = INFINITY;
    for (double t = 0; t < 20; t += 1e-3)
      if (glm::length(to_local(o + t * d)) < 1) {
        first = t;
        break;
      }
    if (std::isinf(first)) {
      EXPECT_LT(h.object, 0);
      continue;
    }
    ASSERT_EQ(h.object, 0);
    EXPECT_NEAR(h.t, first, 1.1e-3);
    EXPECT_NEAR(glm::length(to_local(o + h.t * d)), 1, 1e-12);
    // The normal: the gradient of |local(p)|^2, i.e. M^-T of the local normal.
    const P3 at = o + h.t * d, e = 1e-6 * P3(1, 0, 0), f = 1e-6 * P3(0, 1, 0), g = 1e-6 * P3(0, 0, 1);
    const auto level = [&](const P3& p) { return glm::dot(to_local(p), to_local(p)); };
    const P3 gradient = glm::normalize(P3(level(at + e) - level(at - e), level(at + f) - level(at - f),
                                          level(at + g) - level(at - g)));
    EXPECT_GT(glm::dot(gradient, h.normal), 1 - 1e-8);
    EXPECT_LT(glm::dot(h.normal, d), 0);
    ++hits;
  }
  EXPECT_GT(hits, 80);
  // From inside, a culled solid shows nothing; its surface still blocks.
  const P3 centre(0.5, -0.25, 1);
  EXPECT_LT(tracer.nearest(centre, P3(0, 0, 1), 0, INFINITY, true).object, 0);
  EXPECT_EQ(tracer.nearest(centre, P3(0, 0, 1), 0, INFINITY, false).object, 0);
  EXPECT_TRUE(tracer.blocks(centre, P3(0, 0, 1), 0, 1));
  EXPECT_FALSE(tracer.blocks(centre, P3(0, 0, 1), 0, 0.4));  // the surface is at z = 1.5
}

TEST(CsgTrace, RaytraceShadesTheTrueSurfaceAndItsShadow) {
  // A sphere of radius 2 less its part above y = 1, over a floor, lit
  // obliquely; its 8-segment tessellation (the map's) would differ a lot.
  const P3 light(60, 0, 100);
  const Scene scene = scene_of(
      R"({"name": "floor", "material": "grey", "polygons": [[[-4, -4, -3], [4, -4, -3], [4, 4, -3], [-4, 4, -3]]]},
         {"name": "ball", "material": "red", "segments": 8,
          "csg": {"op": "difference", "of": [{"sphere": {"center": [0, 0, 0], "radius": 2}},
                                              {"box": {"min": [-3, 1, -3], "max": [3, 3, 3]}}]}})",
      R"([{"type": "point", "position": [60, 0, 100], "color": [1, 1, 1], "intensity": 1}])");
  const CsgTree& tree = scene.csg_solids[0].tree;
  RaytraceSettings settings;
  settings.threads = 1;
  settings.width = settings.height = 256;  // one jittered sample per pixel of 1/32 unit
  const Image f = RayTracer(scene, ShadingMode::flat).render(settings).image;
  const Image l = RayTracer(scene, ShadingMode::lit).render(settings).image;
  // The lit colours over a pixel's square: the sample is somewhere in it.
  const auto expect_within = [&](double value, const auto& colour, int i, int j) {
    double lo = INFINITY, hi = -INFINITY;
    for (int a = 0; a <= 4; ++a)
      for (int b = 0; b <= 4; ++b) {
        const double c = colour(-4 + (i + a / 4.0) / 32, 4 - (j + b / 4.0) / 32);
        lo = std::min(lo, c), hi = std::max(hi, c);
      }
    EXPECT_GE(value, lo - 1e-3 * (hi - lo) - 1e-12) << i << " " << j;
    EXPECT_LE(value, hi + 1e-3 * (hi - lo) + 1e-12) << i << " " << j;
  };
  const auto ball_colour = [&](double x, double y) {
    const P3 at(x, y, std::sqrt(std::max(0.0, 4 - x * x - y * y)));
    return 0.8 * (kAmbient + std::max(0.0, glm::dot(at / 2.0, glm::normalize(light - at))));
  };
  const auto floor_colour = [&](double x, double y) {
    return 0.5 * (kAmbient + glm::normalize(light - P3(x, y, -3)).z);
  };
  int ball = 0, lit_floor = 0, shadow = 0;
  for (int j = 0; j < 256; j += 3)
    for (int i = 0; i < 256; i += 3) {
      const double x = -4 + (i + 0.5) / 32, y = 4 - (j + 0.5) / 32, rho2 = x * x + y * y;
      const glm::dvec3 pf = f.at(i, j), pl = l.at(i, j);
      if (std::fabs(std::sqrt(rho2) - 2) < 0.05 || (rho2 < 4 && std::fabs(y - 1) < 0.05)) continue;  // outlines
      if (rho2 < 4 && y < 1) {
        ++ball;
        EXPECT_EQ(pf, glm::dvec3(0.8, 0.2, 0.1)) << i << " " << j;
        expect_within(pl.x, ball_colour, i, j);
        continue;
      }
      EXPECT_EQ(pf, glm::dvec3(0.5)) << i << " " << j;
      // The floor point's way to the light, against the true solid.
      const P3 at(x, y, -3);
      double deepest = INFINITY;
      for (double t = 0; t <= 1; t += 1e-3) deepest = std::min(deepest, signed_distance_bound(tree, at + t * (light - at)));
      if (deepest < -0.05) {
        ++shadow;
        EXPECT_NEAR(pl.x, 0.5 * kAmbient, 1e-12) << i << " " << j;
      } else if (deepest > 0.05) {
        ++lit_floor;
        expect_within(pl.x, floor_colour, i, j);
      }
    }
  EXPECT_GT(ball, 400);
  EXPECT_GT(lit_floor, 3000);
  EXPECT_GT(shadow, 100);
}

}  // namespace
}  // namespace faisceau
