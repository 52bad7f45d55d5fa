// Rule 1 on four-sided beams (beams/quad_beam.h): each plane family on a
// case only it decides, exact sides a tolerance would get wrong (a corner
// on a side plane 2^50 from the origin, and one ulp inside it), and
// soundness on random beams and triangles: a triangle shown apart has no
// sampled point strictly inside the beam.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "beams/quad_beam.h"

namespace faisceau {
namespace {

std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// A scene of one polygon (its plane is the cap tests close beams at).
Scene polygon_scene(const std::vector<Vec3>& corners) {
  std::string poly = "[";
  for (std::size_t i = 0; i < corners.size(); ++i)
    poly += std::string(i ? ", " : "") + "[" + num(corners[i].x) + ", " + num(corners[i].y) + ", " + num(corners[i].z) + "]";
  poly += "]";
  return load_scene_text("{\"camera\": {\"eye\": [0, 0, -10], \"look_at\": [0, 0, 0], \"fov_y_deg\": 40, \"width\": 8, \"height\": 8}, \"materials\": {\"m\": {\"color\": [1, 1, 1]}}, "
                         "\"objects\": [{\"name\": \"p\", \"material\": \"m\", \"polygons\": [" + poly + "]}]}",
                         "test.json", ".", nullptr);
}

// The beam |x| <= z, |y| <= z from the origin, closed at z = 5.
struct Pyramid {
  Scene cap_scene = polygon_scene({{-9, -9, 5}, {9, -9, 5}, {9, 9, 5}, {-9, 9, 5}});
  FacePlane cap{cap_scene, cap_scene.faces[0]};
  QuadBeam beam = QuadBeam::from_apex({0, 0, 0}, {Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(1, 1, 1), Vec3(-1, 1, 1)});
  Pyramid() { EXPECT_TRUE(beam.close_at(cap)); }
  Separation of(const std::vector<Vec3>& t, bool touching = false) const {
    const Scene s = polygon_scene(t);
    const FacePlane own(s, s.faces[0]);
    if (beam.outside_sides(t.data(), std::uint32_t(t.size()))) return Separation::side;
    return beam.separate(t.data(), std::uint32_t(t.size()), &own, touching);
  }
};

TEST(QuadBeam, EachFamilyDecidesItsCase) {
  const Pyramid p;
  EXPECT_FALSE(p.beam.degenerate());
  // Beside the x = z side plane.
  EXPECT_EQ(p.of({{3, 0, 2}, {4, 1, 2}, {3, 1, 2.5}}), Separation::side);
  // Inside the cone, beyond the cap.
  EXPECT_EQ(p.of({{0, 0, 6}, {1, 0, 6}, {0, 1, 7}}), Separation::cap);
  // In the cap's plane, across the beam: apart only for a shadow beam.
  EXPECT_EQ(p.of({{-1, -1, 5}, {1, -1, 5}, {0, 1, 5}}, true), Separation::cap);
  EXPECT_EQ(p.of({{-1, -1, 5}, {1, -1, 5}, {0, 1, 5}}, false), Separation::none);
  // Off the corner (1, 1, 1): each corner is inside one side plane, but
  // the line x + y = 2.4 of its first edge passes beyond the corner.
  EXPECT_EQ(p.of({{1.5, 0.9, 1}, {0.9, 1.5, 1}, {1.6, 1.6, 1}}), Separation::edge);
  // Straddling the cap and over the whole beam, but behind it: its plane
  // z = 6 + 0.1 x leaves every vertex of the beam on one side.
  EXPECT_EQ(p.of({{-20, 0, 4}, {10, -20, 7}, {10, 20, 7}}), Separation::face);
  // Truly inside, in front of the cap.
  EXPECT_EQ(p.of({{0, 0, 2}, {0.5, 0, 2}, {0, 0.5, 3}}), Separation::none);
  // A face crossing the cap inside the beam.
  EXPECT_EQ(p.of({{-0.5, 0, 4}, {0.5, 0, 6}, {0, 0.5, 6}}), Separation::none);
}

TEST(QuadBeam, OpenedAtANearPlane) {
  // The pyramid of EachFamilyDecidesItsCase cut to z in [2, 5], as a
  // reflection beam starts at its mirror.
  Pyramid p;
  const Scene near_scene = polygon_scene({{-9, -9, 2}, {9, -9, 2}, {9, 9, 2}, {-9, 9, 2}});
  const FacePlane near(near_scene, near_scene.faces[0]);
  ASSERT_TRUE(p.beam.open_at(near));
  // Before the near plane, and in it (the lines leave it): apart.
  EXPECT_EQ(p.of({{0, 0, 1}, {0.5, 0, 1}, {0, 0.5, 1.5}}), Separation::cap);
  EXPECT_EQ(p.of({{-1, -1, 2}, {1, -1, 2}, {0, 1, 2}}), Separation::cap);
  // Across the whole pyramid at z = 1.5 + x/4, before the near plane on
  // the axis: its plane leaves the cut beam on one side (one near corner
  // on it), not the whole pyramid.
  EXPECT_EQ(p.of({{-20, 0, -3.5}, {10, -20, 4}, {10, 20, 4}}), Separation::face);
  // Between the planes: inside.
  EXPECT_EQ(p.of({{0, 0, 3}, {0.5, 0, 3}, {0, 0.5, 3.5}}), Separation::none);
  // The same beam without the near plane does not show the tilted one apart.
  const Pyramid whole;
  EXPECT_EQ(whole.of({{-20, 0, -3.5}, {10, -20, 4}, {10, 20, 4}}), Separation::none);
  // A plane the lines do not all cross the same way cannot open it.
  const Scene tilted = polygon_scene({{0, -9, -9}, {0, 9, -9}, {0, 9, 9}, {0, -9, 9}});
  EXPECT_FALSE(p.beam.open_at(FacePlane(tilted, tilted.faces[0])));
}

TEST(QuadBeam, SidesAreExactFarFromTheOrigin) {
  // Apex 2^50 along x: coordinates there are multiples of 1/4. A triangle
  // touching the side plane x - 2^50 = z from outside is outside; moved one
  // ulp (1/4) in, it is not.
  const double o = std::ldexp(1.0, 50);
  const QuadBeam beam =
      QuadBeam::from_apex({o, 0, 0}, {Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(1, 1, 1), Vec3(-1, 1, 1)});
  const std::vector<Vec3> touching = {{o + 3, 0, 3}, {o + 10, 0, 3}, {o + 10, 1, 3}};
  EXPECT_TRUE(beam.outside_sides(touching.data(), 3));
  const std::vector<Vec3> in = {{o + 2.75, 0, 3}, {o + 10, 0, 3}, {o + 10, 1, 3}};
  EXPECT_FALSE(beam.outside_sides(in.data(), 3));
  EXPECT_EQ(beam.separate(in.data(), 3, nullptr, false), Separation::none);
}

TEST(QuadBeam, NothingShownApartMeetsTheBeam) {
  // Random closed pyramids and triangles; when Rule 1 says apart, points
  // sampled on the triangle must not lie inside the beam by more than a
  // rounding margin.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int apart = 0, checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3 apex(u(rng), u(rng), u(rng) - 4);
    const double cx = 0.3 * u(rng), cy = 0.3 * u(rng), h = 0.05 + 0.3 * (u(rng) + 1);
    const std::array<Vec3, 4> d = {Vec3(cx - h, cy - h, 1), Vec3(cx + h, cy - h, 1), Vec3(cx + h, cy + h, 1),
                                   Vec3(cx - h, cy + h, 1)};
    const double zc = 1 + (u(rng) + 1);
    const Scene cap_scene = polygon_scene({{-50, -50, zc}, {50, -50, zc + 0.3 * u(rng)}, {50, 50, zc}, {-50, 50, zc}});
    const FacePlane cap(cap_scene, cap_scene.faces[0]);
    QuadBeam beam = QuadBeam::from_apex(apex, d);
    ASSERT_TRUE(beam.close_at(cap));
    for (int t = 0; t < 20; ++t) {
      const Vec3 c(apex.x + 2 * u(rng), apex.y + 2 * u(rng), apex.z + 3 + 2 * u(rng));
      const std::vector<Vec3> tri = {c + 0.8 * Vec3(u(rng), u(rng), u(rng)), c + 0.8 * Vec3(u(rng), u(rng), u(rng)),
                                     c + 0.8 * Vec3(u(rng), u(rng), u(rng))};
      const Scene s = polygon_scene(tri);
      if (s.faces.empty()) continue;
      const FacePlane own(s, s.faces[0]);
      const bool out = beam.outside_sides(tri.data(), 3) || beam.separate(tri.data(), 3, &own, false) != Separation::none;
      if (!out) continue;
      ++apart;
      // Inside: strictly within every side plane and before the cap, in doubles with a margin.
      const auto inside = [&](const Vec3& q) {
        for (int k = 0; k < 4; ++k) {
          const Vec3 n = glm::cross(d[k], d[(k + 1) % 4]);
          const double inner = glm::dot(n, d[(k + 2) % 4]) > 0 ? 1 : -1;
          if (inner * glm::dot(n, q - apex) < 1e-9) return false;
        }
        const Vec3 nc = glm::cross(cap.b() - cap.a(), cap.c() - cap.a());
        const double apex_side = glm::dot(nc, apex - cap.a()) > 0 ? 1 : -1;
        return apex_side * glm::dot(nc, q - cap.a()) > 1e-9;
      };
      for (int i = 0; i <= 20; ++i)
        for (int j = 0; i + j <= 20; ++j) {
          const Vec3 q = tri[0] + (i / 20.0) * (tri[1] - tri[0]) + (j / 20.0) * (tri[2] - tri[0]);
          ++checked;
          EXPECT_FALSE(inside(q)) << "trial " << trial << " triangle " << t;
        }
    }
  }
  EXPECT_GT(apart, 1000);
  EXPECT_GT(checked, 100000);
}

TEST(QuadBeam, ConvexityAndSegmentCrossings) {
  const Vec3 z(0, 0, 1);
  const std::vector<Vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<Vec3> dart = {{0, 0, 0}, {2, 0, 0}, {0.5, 0.5, 0}, {0, 2, 0}};
  EXPECT_TRUE(convex_polygon(square.data(), 4, z));
  EXPECT_FALSE(convex_polygon(dart.data(), 4, z));
  const Scene s = polygon_scene(square);
  const FacePlane plane(s, s.faces[0]);
  EXPECT_TRUE(segment_crosses({0.5, 0.5, -1}, {0.5, 0.5, 1}, square.data(), 4, plane));
  EXPECT_FALSE(segment_crosses({0.5, 0.5, 0.5}, {0.5, 0.5, 1}, square.data(), 4, plane));  // one side only
  EXPECT_FALSE(segment_crosses({1, 0.5, -1}, {1, 0.5, 1}, square.data(), 4, plane));      // through an edge
  EXPECT_FALSE(segment_crosses({0.5, 0.5, 0}, {0.5, 0.5, 1}, square.data(), 4, plane));   // from the plane
}

}  // namespace
}  // namespace faisceau
