// CSG objects (gmap/csg.h, csg_file.h, csg_boolean.h): the distance bound
// against brute-force membership on random trees and points; each
// primitive's tessellation closed, outward, on the true surface, of the
// polygon-exact volume; the exact booleans closed, not self-intersecting
// (CGAL's own tests on the rounded faces), of the volume the tessellation
// gives and within the tessellation's bound of the analytic one; the
// documented face order; every bad input with its JSON pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <glm/geometric.hpp>

#include "gmap/csg.h"
#include "gmap/csg_boolean.h"
#include "gmap/mesh_io.h"
#include "gmap/scene.h"
#include "support/random_csg.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using P3 = glm::dvec3;

// The polygon inscribed in a circle of radius r with n sides: its area.
double ngon_area(int n, double r) { return 0.5 * n * r * r * std::sin(2 * M_PI / n); }

// Volume by the divergence theorem, relative to the first vertex.
double volume(const std::vector<P3>& points, const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  double v = 0;
  const P3 o = points.empty() ? P3(0) : points[0];
  for (const auto& t : triangles)
    v += glm::dot(points[t[0]] - o, glm::cross(points[t[1]] - o, points[t[2]] - o));
  return v / 6;
}

// The smallest distance from `centre` to a triangle's plane: the
// tessellation of a convex primitive holds the ball of that radius.
double inscribed_radius(const SolidMesh& m, const P3& centre) {
  double r = INFINITY;
  for (const auto& t : m.triangles) {
    const P3 n = glm::normalize(glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
    r = std::min(r, std::fabs(glm::dot(n, m.vertices[t[0]] - centre)));
  }
  return r;
}

// The tessellation of a sphere of `radius` at the origin in `segments`.
SolidMesh sphere_polytope(double radius, int segments) {
  CsgTree tree;
  tree.nodes.resize(1);
  tree.nodes[0].radius = radius;
  return tessellate_leaf(tree, tree.nodes[0], segments);
}

// Every undirected edge has exactly two triangles, using it in opposite
// directions: closed and consistently oriented.
bool closed_and_oriented(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, count] : directed) {
    const auto back = directed.find({e.second, e.first});
    if (count != 1 || back == directed.end() || back->second != 1) return false;
  }
  return true;
}

struct Collected {
  std::vector<std::string> warnings;
  WarningSink sink() {
    return [this](const std::string& where, const std::string& what) { warnings.push_back(where + ": " + what); };
  }
};

const char* kHead =
    R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": 48},
        "materials": {"m": {"color": [0.5, 0.5, 0.5]}}, "objects": [)";

// A scene of one object whose fields (after name and material) are `fields`.
Scene load_object(const std::string& fields, Collected* c = nullptr, const std::string& dir = ".") {
  Collected local;
  return load_scene_text(std::string(kHead) + R"({"name": "o", "material": "m", )" + fields + "}]}", "s.json", dir,
                         (c ? *c : local).sink());
}

// The object's faces as a triangle soup over its (welded) points.
struct Soup {
  std::vector<P3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};
Soup soup_of(const Scene& scene) {
  Soup s;
  std::map<std::tuple<double, double, double>, std::uint32_t> index;
  for (const Face& f : scene.faces) {
    EXPECT_EQ(f.corner_count, 3u);
    std::array<std::uint32_t, 3> t{};
    for (std::uint32_t k = 0; k < 3; ++k) {
      const P3& p = scene.corner(f, k);
      const auto [it, added] = index.emplace(std::make_tuple(p.x, p.y, p.z), std::uint32_t(s.points.size()));
      if (added) s.points.push_back(p);
      t[k] = it->second;
    }
    s.triangles.push_back(t);
  }
  return s;
}

// CGAL's verdicts on the rounded surface: closed, bounds a volume, does
// not intersect itself.
void expect_valid_solid(const Soup& s) {
  using K = CGAL::Epick;
  std::vector<K::Point_3> points;
  for (const auto& p : s.points) points.emplace_back(p.x, p.y, p.z);
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& t : s.triangles) polygons.push_back({t[0], t[1], t[2]});
  ASSERT_TRUE(PMP::is_polygon_soup_a_polygon_mesh(polygons));
  CGAL::Surface_mesh<K::Point_3> mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  EXPECT_TRUE(CGAL::is_closed(mesh));
  EXPECT_FALSE(PMP::does_self_intersect(mesh));
  EXPECT_TRUE(PMP::does_bound_a_volume(mesh));
}

std::string sphere(const P3& c, double r) {
  return R"({"sphere": {"center": [)" + std::to_string(c.x) + ", " + std::to_string(c.y) + ", " +
         std::to_string(c.z) + R"(], "radius": )" + std::to_string(r) + "}}";
}

TEST(Csg, DistanceBoundAgreesWithBruteForceMembership) {
  test::RandomCsg random(7);
  int inside = 0, outside = 0, probes = 0;
  for (int t = 0; t < 300; ++t) {
    const CsgTree tree = random.tree(3);
    for (int i = 0; i < 200; ++i) {
      const P3 p = random.point(1.3);
      const double d = signed_distance_bound(tree, p);
      if (std::fabs(d) < 1e-9) continue;  // on the surface, as far as doubles tell
      const bool in = test::brute_inside(tree, 0, p);
      ASSERT_EQ(d < 0, in) << "tree " << t << " point " << p.x << " " << p.y << " " << p.z << " bound " << d;
      ++(in ? inside : outside);
      // A lower bound of the distance: a ball of that radius is all on one side.
      const P3 q = p + 0.999 * std::fabs(d) * random.direction();
      ASSERT_EQ(test::brute_inside(tree, 0, q), in) << "tree " << t << " bound " << d;
      ++probes;
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 40000);
  EXPECT_GT(probes, 40000);
}

TEST(Csg, PrimitiveTessellationsAreClosedOutwardOnTheSurfaceWithPolygonVolumes) {
  for (const int n : {3, 5, 16, 64}) {
    CsgTree tree;
    tree.nodes.resize(1);
    CsgNode& leaf = tree.nodes[0];
    leaf.leaf = 0;
    const auto check = [&](double expected_volume, double tolerance) {
      const SolidMesh m = tessellate_leaf(tree, leaf, n);
      EXPECT_TRUE(closed_and_oriented(m.triangles)) << int(leaf.shape) << " n " << n;
      for (const P3& v : m.vertices) EXPECT_LE(std::fabs(signed_distance_bound(tree, v)), 1e-12) << int(leaf.shape);
      EXPECT_NEAR(volume(m.vertices, m.triangles), expected_volume, tolerance) << int(leaf.shape) << " n " << n;
      return m;
    };
    leaf.shape = CsgShape::cylinder, leaf.a = {0.3, -1, 0.2}, leaf.b = {1, 2, -0.5}, leaf.radius = 0.7;
    check(ngon_area(n, 0.7) * glm::length(leaf.b - leaf.a), 1e-12);
    leaf.shape = CsgShape::cone;
    check(ngon_area(n, 0.7) * glm::length(leaf.b - leaf.a) / 3, 1e-12);
    leaf.shape = CsgShape::box, leaf.a = {-1, -2, -3}, leaf.b = {2, 0.5, 1};
    check(3 * 2.5 * 4, 1e-12);
    // A sphere's polytope lies between its inscribed ball and the sphere.
    leaf.shape = CsgShape::sphere, leaf.a = {0.5, 0.25, -1}, leaf.radius = 2;
    const SolidMesh m = tessellate_leaf(tree, leaf, n);
    EXPECT_TRUE(closed_and_oriented(m.triangles));
    const double v = volume(m.vertices, m.triangles), r_in = inscribed_radius(m, leaf.a);
    EXPECT_LT(v, 4 / 3.0 * M_PI * 8);
    EXPECT_GT(v, 4 / 3.0 * M_PI * r_in * r_in * r_in);
    if (n == 64) {
      EXPECT_LT(1 - v / (4 / 3.0 * M_PI * 8), 0.005);
    }
  }
}

TEST(Csg, BoxMinusCylinderHasTheExactPrismVolume) {
  Collected c;
  const Scene scene = load_object(
      R"("segments": 16, "csg": {"op": "difference", "of": [{"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}},
          {"cylinder": {"a": [0, 0, -2], "b": [0, 0, 2], "radius": 0.5}}]})",
      &c);
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();
  EXPECT_TRUE(scene.dropped.empty());
  const Soup s = soup_of(scene);
  expect_valid_solid(s);
  EXPECT_NEAR(volume(s.points, s.triangles), 8 - 2 * ngon_area(16, 0.5), 1e-12);
  // Face order: the box's faces (leaf 0) first, then the hole's (leaf 1).
  std::size_t k = 0;
  const auto on_box = [](const Face& f) { return std::fabs(std::fabs(f.offset) - 1) < 1e-15; };
  while (k < scene.faces.size() && on_box(scene.faces[k])) ++k;
  EXPECT_GT(k, 12u);  // two sides retriangulated around the hole's ends
  EXPECT_GE(scene.faces.size() - k, 32u);  // the hole's 16 quads, cut at the box's sides
  for (std::size_t i = k; i < scene.faces.size(); ++i) {
    EXPECT_FALSE(on_box(scene.faces[i])) << i;
    for (std::uint32_t j = 0; j < 3; ++j) {  // on the hole's inscribed prism
      const double rho = std::hypot(scene.corner(scene.faces[i], j).x, scene.corner(scene.faces[i], j).y);
      EXPECT_LE(rho, 0.5 + 1e-15);
      EXPECT_GE(rho, 0.5 * std::cos(M_PI / 16) - 1e-15);
    }
  }
}

TEST(Csg, SphereMinusHalfSpaceIsHalfItsPolytopeWithinTheSphereBound) {
  Collected c;
  const Scene scene = load_object(
      R"("csg": {"op": "difference", "of": [{"sphere": {"center": [0, 0, 0], "radius": 1}},
          {"box": {"min": [-2, 0, -2], "max": [2, 2, 2]}}]})",
      &c);
  EXPECT_TRUE(c.warnings.empty());
  const Soup s = soup_of(scene);
  expect_valid_solid(s);
  const SolidMesh polytope = sphere_polytope(1, kCsgDefaultSegments);
  const double v = volume(s.points, s.triangles), r_in = inscribed_radius(polytope, P3(0));
  EXPECT_NEAR(v, volume(polytope.vertices, polytope.triangles) / 2, 1e-12);
  EXPECT_LT(v, 2 / 3.0 * M_PI);
  EXPECT_GT(v, 2 / 3.0 * M_PI * r_in * r_in * r_in);
  for (const Face& f : scene.faces)
    for (std::uint32_t k = 0; k < 3; ++k) EXPECT_LE(scene.corner(f, k).y, 0);
}

TEST(Csg, LensOfTwoSpheresIsWithinTheTessellationBound) {
  // The lens of spheres of radius r at distance d: pi (4r + d)(2r - d)^2 / 12.
  const auto lens = [](double r, double d) { return M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12; };
  for (const int n : {16, 64}) {
    const Scene scene = load_object(R"("segments": )" + std::to_string(n) + R"(, "csg": {"op": "intersection", "of": [)" +
                                    sphere({-0.5, 0, 0}, 1) + ", " + sphere({0.5, 0, 0}, 1) + "]}");
    const Soup s = soup_of(scene);
    expect_valid_solid(s);
    const double r_in = inscribed_radius(sphere_polytope(1, n), P3(0));
    const double v = volume(s.points, s.triangles);
    EXPECT_LT(v, lens(1, 1)) << n;
    EXPECT_GT(v, lens(r_in, 1)) << n;
  }
}

TEST(Csg, DataPartIsAValidSolidOfTheExpectedVolume) {
  Collected c;
  const Scene scene = load_scene(test::data_path("scenes/csg-part.json"), c.sink());
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();
  ASSERT_EQ(scene.objects.size(), 2u);
  ASSERT_EQ(scene.objects[1].csg, 0);
  EXPECT_TRUE(scene.dropped.empty());
  Scene part = scene;
  part.faces.erase(part.faces.begin(), part.faces.begin() + 1);  // the floor
  const Soup s = soup_of(part);
  expect_valid_solid(s);
  // The box, less the holes' inscribed prisms and the slot, plus the upper
  // half of the sphere's polytope (its lower half is inside the box).
  const SolidMesh ball = sphere_polytope(0.45, kCsgDefaultSegments);
  const double n = kCsgDefaultSegments;
  const double expected =
      6 - ngon_area(int(n), 0.35) - 2 * ngon_area(int(n), 0.25) - 0.32 + volume(ball.vertices, ball.triangles) / 2;
  const double v = volume(s.points, s.triangles);
  EXPECT_NEAR(v, expected, 1e-12);
  const double analytic = 6 - M_PI * 0.35 * 0.35 - 2 * M_PI * 0.25 * 0.25 - 0.32 + 2 / 3.0 * M_PI * std::pow(0.45, 3);
  EXPECT_NEAR(v, analytic, 2e-3);  // the prisms remove less, the polytope adds less
  // Loading twice gives the very same faces.
  const Scene again = load_scene(test::data_path("scenes/csg-part.json"), nullptr);
  ASSERT_EQ(again.faces.size(), scene.faces.size());
  for (std::size_t i = 0; i < scene.faces.size(); ++i)
    for (std::uint32_t k = 0; k < 3; ++k) ASSERT_EQ(again.corner(again.faces[i], k), scene.corner(scene.faces[i], k));
}

TEST(Csg, RandomSolidsRoundToClosedSurfacesWithoutWarnings) {
  test::RandomCsg random(5);
  int solids = 0;
  for (int t = 0; t < 25; ++t) {
    CsgSolid solid;
    solid.tree = random.tree(2);
    solid.segments = 12;
    Collected c;
    const MeshData mesh = csg_boundary(solid, c.sink());
    EXPECT_TRUE(c.warnings.empty()) << t << ": " << c.warnings.front();
    if (mesh.face_count() == 0) continue;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
      triangles.push_back({mesh.corners[3 * f], mesh.corners[3 * f + 1], mesh.corners[3 * f + 2]});
    EXPECT_TRUE(closed_and_oriented(triangles)) << t;
    EXPECT_GT(volume(mesh.vertices, triangles), 0) << t;
    ++solids;
  }
  EXPECT_GT(solids, 15);
}

TEST(Csg, BooleanThatNeverEndsIsStoppedWithAnError) {
  // A block notched below, less a vertical hole whose side touches the
  // block's face z = 0 along a line: CGAL 5.5's corefinement loops for ever.
  CsgSolid solid;
  solid.segments = 16;
  CsgTree& t = solid.tree;
  t.nodes.resize(4);
  t.nodes[0].op = CsgOp::subtract, t.nodes[0].children = {1, 2, 3}, t.nodes[0].where = "s.json#/objects/0/csg";
  t.nodes[1].shape = CsgShape::box, t.nodes[1].a = {-0.75, 0, 0}, t.nodes[1].b = {0.25, 1, 1.25};
  t.nodes[2].shape = CsgShape::box, t.nodes[2].a = {-0.75, -0.25, -0.5}, t.nodes[2].b = {0.25, 0.5, 0.5};
  t.nodes[3].shape = CsgShape::cylinder, t.nodes[3].a = {-0.25, -0.25, 0.25}, t.nodes[3].b = {-0.25, 0.75, 0.25};
  t.nodes[3].radius = 0.25;
  for (int k = 1; k < 4; ++k) t.nodes[std::size_t(k)].leaf = k - 1;
  t.leaf_count = 3;
  try {
    csg_boundary(solid, nullptr, 3);
    ADD_FAILURE() << "finished (if CGAL no longer loops here, keep the test on another case)";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "s.json#/objects/0/csg");
    EXPECT_NE(std::string(e.what()).find("did not finish in 3 s"), std::string::npos) << e.what();
  }
}

TEST(Csg, MirroringTransformKeepsTheSurfaceOutward) {
  const Scene scene = load_object(R"("transform": {"scale": [-1, 2, 1], "rotate_deg": [10, 20, 30]},
      "csg": {"op": "union", "of": [{"cone": {"apex": [0, 1, 0], "base": [0, -1, 0.5], "radius": 0.8}},
      {"box": {"min": [-0.3, -1.5, -0.3], "max": [0.3, 1.5, 0.3]}}]})");
  const Soup s = soup_of(scene);
  expect_valid_solid(s);
  EXPECT_GT(volume(s.points, s.triangles), 0);
  // Every face's normal (right-hand rule) points away from the axis's
  // centre, which is inside: the scene's normals are outward too.
  for (const Face& f : scene.faces) EXPECT_GT(f.offset - glm::dot(f.normal, P3(0)), -1e-9);
}

TEST(Csg, PolyhedronLeavesAreCheckedClosedAndOriented) {
  const std::string dir = test::scratch_dir();
  const SolidMesh oct = test::octahedron(P3(0), 1);
  MeshData inward;  // the octahedron turned inside out
  inward.vertices = oct.vertices;
  for (const auto& t : oct.triangles) inward.add_face({t[0], t[2], t[1]});
  write_mesh(dir + "/inward.off", inward, MeshFormat::off);
  MeshData open = inward;
  open.face_offsets.pop_back();
  open.corners.resize(open.face_offsets.back());
  write_mesh(dir + "/open.off", open, MeshFormat::off);

  const Scene scene = load_object(R"("csg": {"op": "difference", "of": [{"polyhedron": {"mesh": "inward.off"}},
      {"box": {"min": [0, 0, 0], "max": [2, 2, 2]}}]})",
                                  nullptr, dir);
  const Soup s = soup_of(scene);
  expect_valid_solid(s);
  EXPECT_NEAR(volume(s.points, s.triangles), 4 / 3.0 * 7 / 8, 1e-12);  // 7 of its 8 octants
  try {
    load_object(R"("csg": {"op": "union", "of": [{"sphere": {"center": [0, 0, 0], "radius": 1}},
        {"polyhedron": {"mesh": "open.off"}}]})",
                nullptr, dir);
    ADD_FAILURE() << "an open polyhedron loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "s.json#/objects/0/csg/of/1/polyhedron/mesh");
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
}

TEST(Csg, BadInputNamesItsPointer) {
  const std::string dir = test::scratch_dir();
  MeshData crossing;  // two octahedra that overlap
  for (const P3& c : {P3(0), P3(0.5, 0, 0)}) {
    const SolidMesh oct = test::octahedron(c, 1);
    const auto first = std::uint32_t(crossing.vertices.size());
    crossing.vertices.insert(crossing.vertices.end(), oct.vertices.begin(), oct.vertices.end());
    for (const auto& t : oct.triangles) crossing.add_face({first + t[0], first + t[1], first + t[2]});
  }
  write_mesh(dir + "/crossing.off", crossing, MeshFormat::off);
  std::string deep = sphere(P3(0), 1);
  for (int k = 0; k < kCsgMaxDepth + 1; ++k) deep = R"({"op": "union", "of": [)" + deep + "]}";
  std::string deepest = "/objects/0/csg";
  for (int k = 0; k < kCsgMaxDepth; ++k) deepest += "/of/0";
  const std::string s1 = sphere(P3(0), 1);
  const struct {
    std::string fields, pointer, what;
  } cases[] = {
      {R"("csg": {"op": "union", "of": []})", "/objects/0/csg/of", "at least one operand"},
      {R"("csg": {"op": "xor", "of": [)" + s1 + "]}", "/objects/0/csg/op", "unknown operation \"xor\""},
      {R"("csg": {"op": "union", "of": [{"torus": {"r": 1}}]})", "/objects/0/csg/of/0", "unknown primitive \"torus\""},
      {R"("csg": {"op": "union", "of": [{"sphere": {"center": [0, 0, 0], "radius": -1}}]})",
       "/objects/0/csg/of/0/sphere/radius", "must be positive"},
      {R"("csg": {"sphere": {"center": [0, 0, 0], "radius": 0}})", "/objects/0/csg/sphere/radius", "must be positive"},
      {R"("csg": {"sphere": {"center": [0, 0, 0]}})", "/objects/0/csg/sphere", "missing field \"radius\""},
      {R"("csg": {"op": "difference", "of": [)" + s1 + R"(, {"box": {"min": [0, 2, 0], "max": [1, 1, 1]}}]})",
       "/objects/0/csg/of/1/box/max", "must exceed \"min\""},
      {R"("csg": {"cylinder": {"a": [1, 2, 3], "b": [1, 2, 3], "radius": 1}})", "/objects/0/csg/cylinder/b",
       "no length"},
      {R"("csg": {"cone": {"apex": [0, 1, 0], "base": [0, 0, 0], "radius": -0.5}})", "/objects/0/csg/cone/radius",
       "must be positive"},
      {R"("csg": {"sphere": {"center": [0, 0, 0], "radius": 1}, "box": {"min": [0, 0, 0], "max": [1, 1, 1]}})",
       "/objects/0/csg", "one primitive"},
      {R"("csg": {"polyhedron": {"mesh": "missing.obj"}})", "/objects/0/csg/polyhedron/mesh", "not found"},
      {R"("csg": {"polyhedron": {"mesh": "crossing.off"}})", "/objects/0/csg/polyhedron/mesh", "crosses itself"},
      {R"("csg": )" + deep, deepest, "nested deeper than 16"},
      {R"("polygons": [], "csg": )" + s1, "/objects/0", "exactly one of"},
      {R"("mesh": "x.obj", "csg": )" + s1, "/objects/0", "exactly one of"},
      {R"("segments": 2, "csg": )" + s1, "/objects/0/segments", "from 3 to 1024"},
      {R"("segments": 8.5, "csg": )" + s1, "/objects/0/segments", "integer"},
      {R"("transform": {"scale": [1, 0, 1]}, "csg": )" + s1, "/objects/0/transform/scale", "zero scale"},
      {R"("csg": {"op": "union", "of": [{"box": {"min": [0, 0, 0], "max": [1, 1, 1]}},
           {"box": {"min": [1, 1, 0], "max": [2, 2, 1]}}]})",
       "/objects/0/csg", "not a manifold"},
      {R"("csg": {"sphere": {"center": [0, 0, 1e200], "radius": 1}})", "/objects/0/csg/sphere/center/2",
       "coordinate limit"},
  };
  for (const auto& c : cases) {
    try {
      load_object(c.fields, nullptr, dir);
      ADD_FAILURE() << "loaded: " << c.fields;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "s.json#" + c.pointer) << c.fields << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
    }
  }
}

TEST(Csg, EmptyResultAndSegmentsElsewhereWarn) {
  Collected c;
  const Scene scene = load_object(R"("csg": {"op": "intersection", "of": [)" + sphere(P3(-2, 0, 0), 1) + ", " +
                                      sphere(P3(2, 0, 0), 1) + "]}",
                                  &c);
  EXPECT_TRUE(scene.faces.empty());
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("s.json#/objects/0/csg: the CSG solid is empty"), std::string::npos) << c.warnings[0];
  Collected d;
  load_object(R"("segments": 8, "polygons": [[[0, 0, 0], [1, 0, 0], [0, 1, 0]]])", &d);
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("/objects/0/segments"), std::string::npos);
}

}  // namespace
}  // namespace faisceau
