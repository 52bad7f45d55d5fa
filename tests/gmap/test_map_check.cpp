// `check_map` against docs/map-format.md: valid partitions pass (also
// slivery ones: the method is exact), and each kind of fault is reported
// with its own message.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "gmap/map_check.h"
#include "gmap/map_data.h"

namespace faisceau {
namespace {

PathElement element(int face, const std::string& object, PathEvent event, std::optional<std::vector<double>> lit) {
  PathElement e;
  e.face = face;
  e.object = object;
  e.event = event;
  e.lit = std::move(lit);
  return e;
}

Region region(int id, std::vector<Ring> rings, std::vector<PathElement> path = {},
              glm::dvec3 color = {0.1, 0.2, 0.3}) {
  Region r;
  r.id = id;
  r.rings = std::move(rings);
  r.path = std::move(path);
  r.color = color;
  return r;
}

// A 4x3 screen: a background region with two holes that touch each other
// at (3, 1), the second touching the outer ring at (4, 2) (inside one of its
// edges); a triangle in each hole, the second also touching the first hole
// at (3, 1).
MapData valid_map() {
  MapData m;
  m.width = 4;
  m.height = 3;
  m.background = {0.1, 0.2, 0.3};
  m.lights = 1;
  m.regions.push_back(region(0, {{{0, 0}, {4, 0}, {4, 3}, {0, 3}},
                                 {{1, 1}, {2, 2}, {3, 1}},
                                 {{3, 1}, {3, 2}, {4, 2}}}));
  m.regions.push_back(region(1, {{{1, 1}, {3, 1}, {2, 2}}}, {element(0, "a", PathEvent::eye, {{1}})},
                             {0.8, 0.8, 0.8}));
  PathElement first = element(1, "b", PathEvent::eye, {{0.5}});
  PathElement through = element(3, "c", PathEvent::refract, {{0}});
  through.truncated = true;
  first.transmitted = {through};
  PathElement second = element(2, "c", PathEvent::reflect, {{1}});
  second.truncated = true;
  m.regions.push_back(region(2, {{{3, 1}, {4, 2}, {3, 2}}}, {first, second}, {0.5, 0.5, 0}));
  return m;
}

std::string all(const MapCheckReport& r) {
  std::string s;
  for (const auto& p : r.problems) s += "  problem: " + p + "\n";
  for (const auto& w : r.warnings) s += "  warning: " + w + "\n";
  return s;
}

bool has(const std::vector<std::string>& lines, const std::string& part) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(part) != std::string::npos; });
}

// Invalid, with a problem containing every one of `parts` (in one line).
void expect_problem(const MapData& m, const std::vector<std::string>& parts) {
  const MapCheckReport r = check_map(m);
  EXPECT_FALSE(r.valid);
  EXPECT_GT(r.problem_count, 0u);
  const bool found = std::any_of(r.problems.begin(), r.problems.end(), [&](const std::string& l) {
    return std::all_of(parts.begin(), parts.end(), [&](const std::string& p) { return l.find(p) != std::string::npos; });
  });
  EXPECT_TRUE(found) << "no problem with \"" << parts.front() << "\"...\n" << all(r);
}

TEST(MapCheck, ValidPartitionPasses) {
  const MapData m = valid_map();
  for (const auto& reg : m.regions)
    for (std::size_t k = 0; k < reg.rings.size(); ++k) ASSERT_EQ(ring_area(reg.rings[k]) > 0, k == 0);
  const MapCheckReport r = check_map(m);
  EXPECT_TRUE(r.valid) << all(r);
  EXPECT_TRUE(r.problems.empty());
  EXPECT_TRUE(r.warnings.empty()) << all(r);
  EXPECT_EQ(r.regions, 3u);
  EXPECT_EQ(r.rings, 5u);
  EXPECT_EQ(r.vertices, 16u);
  EXPECT_DOUBLE_EQ(r.covered_area, 12);
  EXPECT_DOUBLE_EQ(r.screen_area, 12);
  EXPECT_GT(r.arrangement_faces, 3u);
  EXPECT_FALSE(r.edges_cross);  // the map's own points: no exact constructions
}

TEST(MapCheck, Gap) {
  MapData m = valid_map();
  m.regions.pop_back();
  expect_problem(m, {"gap: ", "0.5 px^2", "covered by no region"});
}

TEST(MapCheck, Overlap) {
  MapData m = valid_map();
  m.regions.push_back(region(3, {{{1, 1}, {3, 1}, {2, 2}}}, {element(4, "d", PathEvent::eye, {{1}})}, {1, 1, 1}));
  expect_problem(m, {"overlap: /regions/1 and /regions/3 both cover an area of 1 px^2"});
  // A region covering another's hole and more.
  MapData n = valid_map();
  n.regions[1].rings[0] = {{0.5, 1}, {3, 1}, {2, 2}};
  expect_problem(n, {"overlap: /regions/0 and /regions/1"});
}

TEST(MapCheck, WronglyOrientedRings) {
  MapData m = valid_map();
  std::reverse(m.regions[1].rings[0].begin(), m.regions[1].rings[0].end());
  expect_problem(m, {"/regions/1/rings/0: the outer ring has negative area"});
  MapData n = valid_map();
  std::reverse(n.regions[0].rings[1].begin(), n.regions[0].rings[1].end());
  expect_problem(n, {"/regions/0/rings/1: a hole has positive area"});
}

TEST(MapCheck, ZeroAreaRing) {
  MapData m = valid_map();
  m.regions[0].rings.push_back({{0.5, 0.5}, {1, 0.5}, {1.5, 0.5}});
  expect_problem(m, {"/regions/0/rings/3: zero area"});
  MapData n = valid_map();
  n.regions[0].rings.push_back({{0.1, 0.1}, {0.2, 0.2}, {0.30000000000000004, 0.30000000000000004}});
  expect_problem(n, {"/regions/0/rings/3: zero area"});
}

TEST(MapCheck, TooFewAndRepeatedVertices) {
  MapData m = valid_map();
  m.regions[0].rings.push_back({{0.5, 0.5}, {1, 0.5}});
  expect_problem(m, {"/regions/0/rings/3: 2 vertices"});
  MapData n = valid_map();
  n.regions[1].rings[0] = {{1, 1}, {3, 1}, {3, 1}, {2, 2}};
  expect_problem(n, {"/regions/1/rings/0: vertex 2 (3, 1) repeats the previous one"});
  MapData c = valid_map();
  c.regions[1].rings[0] = {{1, 1}, {3, 1}, {2, 2}, {1, 1}};  // closed: the last repeats the first
  expect_problem(c, {"/regions/1/rings/0: vertex 0 (1, 1) repeats the previous one"});
}

TEST(MapCheck, HoleOutsideItsOuterRing) {
  MapData m = valid_map();
  m.regions[1].rings.push_back({{0.2, 0.2}, {0.2, 0.4}, {0.4, 0.2}});
  ASSERT_LT(ring_area(m.regions[1].rings[1]), 0);
  expect_problem(m, {"/regions/1/rings/1: the hole is not inside the outer ring"});
}

TEST(MapCheck, HolesOverlapping) {
  MapData m = valid_map();
  m.regions[0].rings.push_back({{1.5, 1.2}, {2, 1.7}, {2.5, 1.2}});
  ASSERT_LT(ring_area(m.regions[0].rings[3]), 0);
  expect_problem(m, {"/regions/0: holes 1 and 3 overlap"});
}

TEST(MapCheck, HoleTouchingTheOuterRingAlongAnEdge) {
  MapData m = valid_map();
  m.regions[0].rings[2] = {{3, 1}, {4, 2}, {4, 1}};
  m.regions[2].rings[0] = {{3, 1}, {4, 1}, {4, 2}};
  expect_problem(m, {"/regions/0: hole 2 touches the outer ring along an edge"});
}

TEST(MapCheck, SelfIntersectingRing) {
  MapData m = valid_map();
  m.regions.push_back(region(3, {{{0.2, 0.2}, {0.8, 0.2}, {0.3, 0.8}, {0.5, 0.1}, {0.6, 0.8}}},
                             {element(5, "e", PathEvent::eye, {{1}})}, {1, 0, 0}));
  ASSERT_NE(ring_area(m.regions[3].rings[0]), 0);
  expect_problem(m, {"/regions/3/rings/0: not simple"});
  EXPECT_TRUE(check_map(m).edges_cross);  // the star's edges cross: checked again with exact constructions
  // Touching itself at a vertex (a pinched ring) is refused too.
  MapData n = valid_map();
  n.regions.push_back(region(3, {{{0.2, 0.2}, {0.6, 0.2}, {0.4, 0.4}, {0.6, 0.6}, {0.2, 0.6}, {0.4, 0.4}}},
                             {element(5, "e", PathEvent::eye, {{1}})}, {1, 0, 0}));
  expect_problem(n, {"/regions/3/rings/0: not simple: the ring touches or crosses itself at (0.4, 0.4)"});
  // Doubling back along itself.
  MapData b = valid_map();
  b.regions[1].rings[0] = {{1, 1}, {3, 1}, {2, 2}, {2.5, 2.5}, {2, 2}};
  expect_problem(b, {"/regions/1/rings/0: not simple"});
}

TEST(MapCheck, VertexOutsideTheScreen) {
  MapData m = valid_map();
  m.regions[0].rings[0][2] = {4.5, 3};
  expect_problem(m, {"/regions/0/rings/0: 1 vertex(es) outside the screen", "(4.5, 3)"});
  MapData n = valid_map();
  n.regions[0].rings[0][0] = {-1e-300, 0};
  expect_problem(n, {"/regions/0/rings/0: 1 vertex(es) outside the screen"});
}

TEST(MapCheck, MalformedPaths) {
  {
    MapData m = valid_map();
    m.regions[1].path[0].event = PathEvent::reflect;
    expect_problem(m, {"/regions/1/path/0/event: the first element of a path must be \"eye\""});
  }
  {
    MapData m = valid_map();
    m.regions[1].path[0].lit = std::vector<double>{1, 0};
    expect_problem(m, {"/regions/1/path/0/lit: 2 values, but the map has 1 light(s)"});
  }
  {
    MapData m = valid_map();
    m.regions[2].path[1].lit = std::vector<double>{1.5};
    expect_problem(m, {"/regions/2/path/1/lit/0: 1.5 is not in [0, 1]"});
  }
  {
    MapData m = valid_map();
    m.regions[2].path[0].truncated = true;
    expect_problem(m, {"/regions/2/path/0/truncated: only the last element"});
  }
  {
    MapData m = valid_map();
    m.regions[2].path[0].transmitted[0].event = PathEvent::eye;
    expect_problem(m, {"/regions/2/path/0/transmitted/0/event: \"eye\" after the first element"});
  }
  {
    MapData m = valid_map();
    m.regions[2].path[1].event = PathEvent::eye;
    expect_problem(m, {"/regions/2/path/1/event"});
  }
  {
    MapData m = valid_map();
    m.regions[2].path[0].face = -1;
    m.regions[2].path[1].object.clear();
    expect_problem(m, {"/regions/2/path/0/face: negative face index -1"});
    expect_problem(m, {"/regions/2/path/1/object: empty object name"});
  }
  {
    MapData m = valid_map();
    m.regions[1].color = {0.5, -0.1, 0};
    expect_problem(m, {"/regions/1/color: components must be finite and non-negative"});
    m = valid_map();
    m.regions[0].color = {0, 0, 0};
    expect_problem(m, {"/regions/0/color: an empty path (the background) must have the background colour"});
  }
  {
    MapData m = valid_map();
    m.regions[2].id = 1;
    expect_problem(m, {"/regions/2/id: id 1 is also used by /regions/1"});
    m.regions[2].id = -2;
    expect_problem(m, {"/regions/2/id: negative id -2"});
  }
}

TEST(MapCheck, NeighboursWithTheSamePathWarn) {
  MapData m;
  m.width = 4;
  m.height = 3;
  m.lights = 0;
  const std::vector<PathElement> path = {element(0, "a", PathEvent::eye, std::nullopt)};
  m.regions.push_back(region(0, {{{0, 0}, {2, 0}, {2, 3}, {0, 3}}}, path));
  m.regions.push_back(region(1, {{{2, 0}, {4, 0}, {4, 3}, {2, 3}}}, path));
  MapCheckReport r = check_map(m);
  EXPECT_TRUE(r.valid) << all(r);
  ASSERT_EQ(r.warnings.size(), 1u) << all(r);
  EXPECT_NE(r.warnings[0].find("/regions/0 and /regions/1 share an edge and have the same path"), std::string::npos);
  // Different paths: no warning. (The valid map's regions 1 and 2 touch at
  // a point only and are not neighbours either.)
  m.regions[1].path[0].face = 1;
  r = check_map(m);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.warnings.empty()) << all(r);
}

// A triangle 1e-12 px wide between two regions: a floating-point method
// would see collinear edges or crossing ones; the exact one sees a valid map.
TEST(MapCheck, SliverIsValid) {
  MapData m;
  m.width = 4;
  m.height = 3;
  m.lights = 0;
  const double x = 2 + 1e-12;
  const std::vector<PathElement> p0 = {element(0, "a", PathEvent::eye, std::nullopt)};
  const std::vector<PathElement> p1 = {element(1, "b", PathEvent::eye, std::nullopt)};
  const std::vector<PathElement> p2 = {element(2, "c", PathEvent::eye, std::nullopt)};
  m.regions.push_back(region(0, {{{0, 0}, {2, 0}, {2, 3}, {0, 3}}}, p0));
  m.regions.push_back(region(1, {{{2, 0}, {x, 0}, {2, 3}}}, p1));
  m.regions.push_back(region(2, {{{x, 0}, {4, 0}, {4, 3}, {2, 3}}}, p2));
  MapCheckReport r = check_map(m);
  EXPECT_TRUE(r.valid) << all(r);
  EXPECT_NEAR(r.covered_area, 12, 1e-12);
  // A sliver of the same size pointing into a neighbour: two triangles
  // sharing the long side, slivers of width ~1e-12 on both sides of x = 2.
  MapData n = m;
  n.regions[0].rings[0] = {{0, 0}, {2 - 1e-12, 0}, {2, 3}, {0, 3}};
  n.regions[1].rings[0] = {{2 - 1e-12, 0}, {x, 0}, {2, 3}};
  r = check_map(n);
  EXPECT_TRUE(r.valid) << all(r);
  // Moving the apex of the sliver by one ulp makes a gap and an overlap.
  MapData bad = m;
  bad.regions[1].rings[0][2] = {std::nextafter(2.0, 3.0), 3};
  r = check_map(bad);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has(r.problems, "gap") || has(r.problems, "overlap")) << all(r);
}

// A vertex of one ring exactly inside a slanted edge of its neighbour's
// (2, 1) on (0, 0)-(4, 2): valid; one ulp off the edge: not.
TEST(MapCheck, TJunctionOnASlantedEdge) {
  MapData m;
  m.width = 4;
  m.height = 3;
  m.lights = 0;
  m.regions.push_back(region(0, {{{0, 0}, {4, 0}, {4, 2}}}, {element(0, "a", PathEvent::eye, std::nullopt)}));
  m.regions.push_back(region(1, {{{0, 0}, {2, 1}, {4, 2}, {4, 3}, {0, 3}}}, {element(1, "b", PathEvent::eye, std::nullopt)}));
  MapCheckReport r = check_map(m);
  EXPECT_TRUE(r.valid) << all(r);
  EXPECT_FALSE(r.edges_cross);  // a T-junction splits the edge at the map's own point
  for (const double y : {std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0)}) {
    MapData bad = m;
    bad.regions[1].rings[0][1].y = y;
    r = check_map(bad);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has(r.problems, y < 1 ? "overlap: /regions/0 and /regions/1" : "gap: ")) << all(r);
  }
}

TEST(MapCheck, NestedRegions) {
  // Square in a hole of a square in a hole of the background.
  MapData m;
  m.width = 10;
  m.height = 10;
  m.background = {0.1, 0.2, 0.3};
  m.lights = 0;
  m.regions.push_back(region(0, {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{1, 1}, {1, 9}, {9, 9}, {9, 1}}}));
  m.regions.push_back(region(1, {{{1, 1}, {9, 1}, {9, 9}, {1, 9}}, {{2, 2}, {2, 8}, {8, 8}, {8, 2}}},
                             {element(0, "a", PathEvent::eye, std::nullopt)}));
  m.regions.push_back(region(2, {{{2, 2}, {8, 2}, {8, 8}, {2, 8}}, {{3, 3}, {3, 7}, {7, 7}, {7, 3}}},
                             {element(1, "a", PathEvent::eye, std::nullopt)}));
  m.regions.push_back(region(3, {{{3, 3}, {7, 3}, {7, 7}, {3, 7}}}, {element(2, "a", PathEvent::eye, std::nullopt)}));
  MapCheckReport r = check_map(m);
  EXPECT_TRUE(r.valid) << all(r);
  // Without the innermost region: a gap of 16 px^2.
  m.regions.pop_back();
  expect_problem(m, {"gap: an area of 16 px^2"});
}

// A jittered grid of quadrilaterals, one region each, with T-junctions (a
// vertex of one ring inside an edge of its neighbour's): the vertical line
// i = n/2 is kept straight and the cells on its right get the midpoint of
// their left side, as do the cells along the screen's left side.
MapData grid_map(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const double cell = 10;
  std::vector<glm::dvec2> v((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      glm::dvec2 p(i * cell, j * cell);
      if (i > 0 && i < n && i != n / 2) p.x += jitter(rng) * cell;
      if (j > 0 && j < n) p.y += jitter(rng) * cell;
      v[j * (n + 1) + i] = p;
    }
  MapData m;
  m.width = n * int(cell);
  m.height = n * int(cell);
  m.lights = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const glm::dvec2 a = v[j * (n + 1) + i], b = v[j * (n + 1) + i + 1], c = v[(j + 1) * (n + 1) + i + 1],
                       d = v[(j + 1) * (n + 1) + i];
      // Positive in screen coordinates: a (top left), b, c, d.
      Ring ring = {a, b, c, d};
      Region r = region(j * n + i, {ring}, {element(j * n + i, "grid", PathEvent::eye, std::nullopt)});
      m.regions.push_back(r);
    }
  for (int j = 0; j < n; ++j)
    for (int i : {0, n / 2}) {
      Ring& ring = m.regions[std::size_t(j * n + i)].rings[0];
      ring.push_back((ring[3] + ring[0]) * 0.5);  // same x as both ends: exactly on the side
    }
  return m;
}

TEST(MapCheck, JitteredGrid) {
  MapData m = grid_map(30, 1);
  auto start = std::chrono::steady_clock::now();
  MapCheckReport r = check_map(m);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.valid) << all(r);
  EXPECT_EQ(r.regions, 900u);
  EXPECT_NEAR(r.covered_area, 300.0 * 300.0, 1e-6);
  EXPECT_LT(seconds, 5.0);
  // One shared vertex moved by 1e-9 px in one of its rings only, one way
  // then the other: a gap one way, an overlap the other.
  bool gap = false, overlap = false;
  for (const double d : {1e-9, -1e-9}) {
    MapData bad = m;
    bad.regions[31].rings[0][0] += glm::dvec2(d, d);
    r = check_map(bad);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(has(r.problems, "gap: ") || has(r.problems, "overlap: ")) << all(r);
    gap = gap || has(r.problems, "gap: ");
    overlap = overlap || has(r.problems, "overlap: /regions/");
  }
  EXPECT_TRUE(gap);
  EXPECT_TRUE(overlap);
}

TEST(MapCheck, EdgesList) {
  MapData m = valid_map();
  m.edges = std::vector<MapEdge>{{{0, 0}, {4, 0}, -1, 0, EdgeKind::screen}, {{1, 1}, {3, 1}, 1, 0, EdgeKind::silhouette}};
  EXPECT_TRUE(check_map(m).valid);
  m.edges->push_back({{1, 1}, {1, 1}, 9, -1, EdgeKind::crease});
  expect_problem(m, {"/edges/2: a and b are the same point"});
  expect_problem(m, {"/edges/2/left: no region has id 9"});
}

TEST(MapCheck, ProblemsAreCapped) {
  MapData m = valid_map();
  for (int i = 0; i < 50; ++i) m.regions.push_back(region(10 + i, {{{0.5, 0.5}, {1, 0.5}}}));
  const MapCheckReport r = check_map(m, 10);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.problems.size(), 10u);
  EXPECT_EQ(r.problem_count, 50u);
}

}  // namespace
}  // namespace faisceau
