// The scene grid against brute force: every cell and every face a segment,
// a ray or a beam truly meets (decided exactly with CGAL's Epeck on the
// same doubles) is in the walk, cells come front to back, and the
// degenerate cases: walls, corners, zero length, outside starts, huge and
// tiny coordinates, flat and single-face scenes.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <random>
#include <set>

#include "beams/scene_grid.h"
#include "gmap/scene.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using K = CGAL::Epeck;
using Point = K::Point_3;
using Polygons = std::vector<std::vector<Vec3>>;

Point exact(const Vec3& v) { return Point(v.x, v.y, v.z); }
K::Vector_3 exact_vector(const Vec3& v) { return K::Vector_3(v.x, v.y, v.z); }
K::Iso_cuboid_3 cuboid(const GridBox& b) { return K::Iso_cuboid_3(exact(b.lo), exact(b.hi)); }

Scene scene_of(const Polygons& polygons) {
  Scene s;
  for (const auto& polygon : polygons) {
    Face f;
    f.source = int(s.faces.size());
    f.first_corner = std::uint32_t(s.corners.size());
    f.corner_count = std::uint32_t(polygon.size());
    for (const Vec3& p : polygon) {
      s.corners.push_back(std::uint32_t(s.points.size()));
      s.points.push_back(p);
    }
    s.faces.push_back(f);
  }
  return s;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
Vec3 random_point(std::mt19937_64& rng, double lo, double hi) {
  return {uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi)};
}

// `count` triangles of size up to `size` in [0, 1]^3, times `scale`.
Polygons random_triangles(int count, double size, std::mt19937_64& rng, double scale = 1) {
  Polygons out;
  for (int i = 0; i < count; ++i) {
    const Vec3 c = random_point(rng, size, 1 - size);
    std::vector<Vec3> t;
    for (int k = 0; k < 3; ++k) t.push_back(scale * (c + random_point(rng, -size, size)));
    out.push_back(t);
  }
  return out;
}

// A face as the fan of triangles from its first corner.
std::vector<K::Triangle_3> triangles(const Scene& s, std::uint32_t f) {
  const Face& face = s.faces[f];
  std::vector<K::Triangle_3> out;
  for (std::uint32_t k = 1; k + 1 < face.corner_count; ++k)
    out.emplace_back(exact(s.corner(face, 0)), exact(s.corner(face, k)), exact(s.corner(face, k + 1)));
  return out;
}

// The exact object a walk follows: a segment (or a point) or a ray.
struct Probe {
  Point a, b;        // segment from a to b
  bool ray = false;  // the ray from a through b
  bool touches(const K::Iso_cuboid_3& c) const {
    if (ray) return CGAL::do_intersect(K::Ray_3(a, b), c);
    if (a == b) return !c.has_on_unbounded_side(a);
    return CGAL::do_intersect(K::Segment_3(a, b), c);
  }
  bool touches(const std::vector<K::Triangle_3>& face) const {
    for (const K::Triangle_3& t : face)
      if (ray      ? CGAL::do_intersect(K::Ray_3(a, b), t)
          : a == b ? t.has_on(a)
                   : CGAL::do_intersect(K::Segment_3(a, b), t))
        return true;
    return false;
  }
  // Where, from 0 at a to 1 at b, the probe enters the box.
  double entry(const GridBox& box) const {
    K::FT t = 0;
    for (int i = 0; i < 3; ++i) {
      const K::FT d = b[i] - a[i];
      if (d == 0) continue;
      const K::FT t0 = (box.lo[i] - a[i]) / d, t1 = (box.hi[i] - a[i]) / d;
      t = std::max(t, std::min(t0, t1));
    }
    return CGAL::to_double(t);
  }
};

Probe segment_probe(const Vec3& p, const Vec3& q) { return {exact(p), exact(q)}; }
Probe parametric_probe(const Vec3& o, const Vec3& d, double t0, double t1) {
  return {exact(o) + exact_vector(d) * t0, exact(o) + exact_vector(d) * t1};
}

// Checks a walk against brute force over every cell: each touched cell is
// visited, no cell twice, touched ones in order of entry; returns the
// number of visited cells the exact probe does not touch.
std::size_t check_walk(const SceneGrid& grid, const Probe& probe, const std::vector<std::uint32_t>& visited) {
  std::set<std::uint32_t> seen(visited.begin(), visited.end());
  EXPECT_EQ(seen.size(), visited.size()) << "a cell visited twice";
  std::size_t extra = 0;
  double last_entry = -1;
  for (const std::uint32_t c : visited) {
    if (!probe.touches(cuboid(grid.cell_box(c)))) {
      ++extra;
      continue;
    }
    // The walk orders by rounded entries: equal up to a few ulps of t in [0, 1].
    const double t = probe.entry(grid.cell_box(c));
    EXPECT_GE(t, last_entry - 1e-12) << "cell " << c << " out of order";
    last_entry = std::max(last_entry, t);
  }
  for (std::uint32_t c = 0; c < grid.cell_count(); ++c)
    if (!seen.count(c)) {
      EXPECT_FALSE(probe.touches(cuboid(grid.cell_box(c)))) << "cell " << c << " missed";
    }
  return extra;
}

std::vector<std::uint32_t> segment_cells(const SceneGrid& grid, const Vec3& p, const Vec3& q) {
  std::vector<std::uint32_t> cells;
  grid.for_each_cell_on_segment(p, q, [&](std::uint32_t c) { cells.push_back(c); });
  return cells;
}

std::vector<std::uint32_t> parametric_cells(const SceneGrid& grid, const Vec3& o, const Vec3& d, double t0, double t1) {
  std::vector<std::uint32_t> cells;
  grid.for_each_cell(o, d, t0, t1, [&](std::uint32_t c) { cells.push_back(c); });
  return cells;
}

// Every face the exact segment meets is a candidate.
void check_segment_faces(const SceneGrid& grid, const Vec3& p, const Vec3& q) {
  const std::vector<std::uint32_t> found = grid.faces_in_segment(p, q);
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
  EXPECT_EQ(std::adjacent_find(found.begin(), found.end()), found.end());
  const Probe probe = segment_probe(p, q);
  for (std::uint32_t f = 0; f < grid.scene().faces.size(); ++f)
    if (probe.touches(triangles(grid.scene(), f))) {
      EXPECT_TRUE(std::binary_search(found.begin(), found.end(), f)) << "face " << f << " missed";
    }
}

// Random segments, half with an end outside the faces' box, checked for
// cells and faces; returns the extra cells (touched within rounding only).
std::size_t check_random_segments(const SceneGrid& grid, int count, double scale, std::mt19937_64& rng) {
  std::size_t extra = 0;
  for (int i = 0; i < count; ++i) {
    const double reach = i % 2 ? 1.3 : 1.0;
    const Vec3 p = scale * random_point(rng, 1 - reach, reach), q = scale * random_point(rng, 1 - reach, reach);
    extra += check_walk(grid, segment_probe(p, q), segment_cells(grid, p, q));
    check_segment_faces(grid, p, q);
  }
  return extra;
}

TEST(SceneGrid, ListsEachFaceInExactlyTheCellsItsBoxTouches) {
  std::mt19937_64 rng(1);
  const Scene scene = scene_of(random_triangles(300, 0.15, rng));
  const SceneGrid grid(scene);
  EXPECT_GE(grid.cell_count(), 300u);  // λ = 2: about 600 cells
  EXPECT_LE(grid.cell_count(), 1200u);
  for (std::uint32_t c = 0; c < grid.cell_count(); ++c) {
    const SceneGrid::FaceList list = grid.faces(c);
    EXPECT_TRUE(std::is_sorted(list.begin(), list.end()));
    const GridBox cell = grid.cell_box(c);
    for (std::uint32_t f = 0; f < scene.faces.size(); ++f) {
      const GridBox box = grid.face_box(f);
      bool meets = true;
      for (int i = 0; i < 3; ++i) meets &= box.lo[i] <= cell.hi[i] && cell.lo[i] <= box.hi[i];
      EXPECT_EQ(meets, std::binary_search(list.begin(), list.end(), f)) << "cell " << c << " face " << f;
    }
  }
  // The walls span exactly the corners' bounds.
  GridBox all{Vec3(1e300), Vec3(-1e300)};
  for (const Vec3& p : scene.points) all = {glm::min(all.lo, p), glm::max(all.hi, p)};
  EXPECT_EQ(grid.bounds().lo, all.lo);
  EXPECT_EQ(grid.bounds().hi, all.hi);
}

TEST(SceneGrid, ResolutionFollowsTheBoxAndTheCaps) {
  // A slab 8 wide, 2 deep, flat in y: cells about square, one layer.
  Polygons flat;
  std::mt19937_64 rng(2);
  for (int i = 0; i < 400; ++i) {
    const double x = uniform(rng, 0, 7.9), z = uniform(rng, 0, 1.9);
    flat.push_back({{x, 1, z}, {x + 0.1, 1, z}, {x, 1, z + 0.1}});
  }
  const Scene scene = scene_of(flat);
  const SceneGrid grid(scene);
  EXPECT_EQ(grid.dim(1), 1);
  EXPECT_NEAR(double(grid.dim(0)) / grid.dim(2), 4.0, 0.5);
  EXPECT_NEAR(double(grid.cell_count()), 800, 100);
  GridOptions capped;
  capped.max_cells = 50;
  EXPECT_LE(SceneGrid(scene, capped).cell_count(), 50u);
  // Too many entries for the budget: the grid coarsens until they fit.
  capped = GridOptions();
  capped.max_entries = 1000;
  const SceneGrid coarse(scene, capped);
  EXPECT_LE(coarse.entry_count(), 1000u);
  EXPECT_LT(coarse.cell_count(), grid.cell_count());
  capped.max_entries = 100;  // fewer than the faces: impossible
  EXPECT_THROW(SceneGrid(scene, capped), std::length_error);
}

TEST(SceneGrid, SegmentWalkVisitsEveryTouchedCellInOrder) {
  std::mt19937_64 rng(3);
  const Scene scene = scene_of(random_triangles(200, 0.2, rng));
  const SceneGrid grid(scene);
  // Generic segments: the conservative test keeps no extra cell.
  EXPECT_EQ(check_random_segments(grid, 400, 1, rng), 0u);
}

TEST(SceneGrid, SegmentsOnWallsEdgesAndCorners) {
  std::mt19937_64 rng(4);
  const Scene scene = scene_of(random_triangles(100, 0.2, rng));
  const SceneGrid grid(scene);
  ASSERT_GE(grid.dim(0), 4);
  ASSERT_GE(grid.dim(1), 4);
  ASSERT_GE(grid.dim(2), 4);
  const auto vertex = [&](int i, int j, int k) { return Vec3(grid.wall(0, i), grid.wall(1, j), grid.wall(2, k)); };
  const GridBox b = grid.bounds();
  std::vector<std::pair<Vec3, Vec3>> cases = {
      {vertex(1, 1, 1), vertex(3, 3, 3)},                                    // grid vertex to vertex
      {vertex(0, 0, 0), vertex(grid.dim(0), grid.dim(1), grid.dim(2))},      // the whole diagonal
      {vertex(2, 1, 0), vertex(2, 1, grid.dim(2))},                          // along a cell edge line
      {vertex(2, 0, 1), vertex(2, grid.dim(1), 3)},                          // in a wall plane
      {vertex(1, 2, 3), vertex(3, 2, 1)},                                    // in a wall plane, through a vertex
      {vertex(2, 2, 2), vertex(2, 2, 2)},                                    // zero length at a vertex: 8 cells
      {vertex(0, 0, 0), vertex(0, 0, 0)},                                    // at the grid's corner: 1 cell
      {Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5)},                            // a point inside a cell
      {b.lo - Vec3(1), b.hi + Vec3(1)},                                      // from outside to outside, through
      {Vec3(b.lo.x - 1, b.lo.y, b.lo.z), Vec3(b.hi.x + 1, b.lo.y, b.lo.z)},  // grazing the grid's edge
      {Vec3(b.lo.x - 1, 0.5, 0.5), Vec3(b.lo.x, 0.5, 0.5)},                  // ending on the grid's face
      {Vec3(b.lo.x - 2, 0.5, 0.5), Vec3(b.lo.x - 1, 0.5, 0.5)},              // outside, missing
      {Vec3(0.3, 0.4, 0.5), Vec3(0.3, 0.4, 0.9)},                            // axis-aligned
  };
  for (int i = 0; i < 40; ++i) {  // edges between random grid vertices, some steps apart
    const int x = int(rng() % grid.dim(0)), y = int(rng() % grid.dim(1)), z = int(rng() % grid.dim(2));
    cases.push_back(
        {vertex(x, y, z), vertex(std::min(x + int(rng() % 3), grid.dim(0)), std::min(y + int(rng() % 3), grid.dim(1)),
                                 std::min(z + int(rng() % 3), grid.dim(2)))});
  }
  for (const auto& [p, q] : cases) {
    SCOPED_TRACE(testing::Message() << "segment " << p.x << "," << p.y << "," << p.z << " -> " << q.x << "," << q.y
                                    << "," << q.z);
    const std::vector<std::uint32_t> cells = segment_cells(grid, p, q);
    check_walk(grid, segment_probe(p, q), cells);
    check_segment_faces(grid, p, q);
  }
  EXPECT_EQ(segment_cells(grid, vertex(2, 2, 2), vertex(2, 2, 2)).size(), 8u);
  EXPECT_EQ(segment_cells(grid, vertex(0, 0, 0), vertex(0, 0, 0)).size(), 1u);
  EXPECT_TRUE(segment_cells(grid, Vec3(b.lo.x - 2, 0.5, 0.5), Vec3(b.lo.x - 1, 0.5, 0.5)).empty());
}

TEST(SceneGrid, RaysAndParametricSegments) {
  std::mt19937_64 rng(5);
  const Scene scene = scene_of(random_triangles(150, 0.2, rng));
  const SceneGrid grid(scene);
  for (int i = 0; i < 150; ++i) {
    const Vec3 o = random_point(rng, -0.5, 1.5), d = random_point(rng, -1, 1);
    const double t0 = uniform(rng, -1, 0.5), t1 = t0 + uniform(rng, 0, 2);
    check_walk(grid, parametric_probe(o, d, t0, t1), parametric_cells(grid, o, d, t0, t1));
    Probe ray{exact(o), exact(o) + exact_vector(d), true};
    const std::vector<std::uint32_t> cells = parametric_cells(grid, o, d, 0, INFINITY);
    std::set<std::uint32_t> seen(cells.begin(), cells.end());
    for (std::uint32_t c = 0; c < grid.cell_count(); ++c)
      EXPECT_EQ(ray.touches(cuboid(grid.cell_box(c))), seen.count(c) == 1) << "ray " << i << " cell " << c;
  }
  // Axis-aligned rays along a cell edge line, both ways, and a null direction.
  const Vec3 edge(grid.wall(0, 2), grid.wall(1, 3), (grid.wall(2, 1) + grid.wall(2, 2)) / 2);
  for (const double dir : {1.0, -1.0}) {
    const std::vector<std::uint32_t> cells = parametric_cells(grid, edge, Vec3(0, 0, dir), 0, INFINITY);
    check_walk(grid, parametric_probe(edge, Vec3(0, 0, dir), 0, 10), cells);
  }
  EXPECT_EQ(parametric_cells(grid, edge, Vec3(0), 0, INFINITY).size(), 4u);
  EXPECT_TRUE(parametric_cells(grid, edge, Vec3(1, 0, 0), 1, 0).empty());  // t_min > t_max
}

TEST(SceneGrid, HugeTinyAndFlatScenes) {
  for (const double scale : {1e30, 1e-30, 3e-200}) {
    SCOPED_TRACE(scale);
    std::mt19937_64 rng(6);
    const Scene scene = scene_of(random_triangles(150, 0.2, rng, scale));
    const SceneGrid grid(scene);
    EXPECT_GT(grid.cell_count(), 100u);
    check_random_segments(grid, 40, scale, rng);
  }
  // Every face in the plane y = 0.25: one layer of cells.
  std::mt19937_64 rng(7);
  Polygons flat = random_triangles(150, 0.2, rng);
  for (auto& t : flat)
    for (Vec3& p : t) p.y = 0.25;
  const Scene scene = scene_of(flat);
  const SceneGrid grid(scene);
  EXPECT_EQ(grid.dim(1), 1);
  check_random_segments(grid, 60, 1, rng);
  for (int i = 0; i < 30; ++i) {  // segments in the plane
    const Vec3 p(uniform(rng, 0, 1), 0.25, uniform(rng, 0, 1)), q(uniform(rng, 0, 1), 0.25, uniform(rng, 0, 1));
    check_walk(grid, segment_probe(p, q), segment_cells(grid, p, q));
    check_segment_faces(grid, p, q);
  }
}

TEST(SceneGrid, SingleFaceAndEmptyScene) {
  const Scene one = scene_of({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}});
  const SceneGrid grid(one);
  EXPECT_EQ(grid.dim(2), 1);
  EXPECT_LE(grid.cell_count(), 4u);
  EXPECT_EQ(grid.faces_in_segment({0.2, 0.2, -1}, {0.2, 0.2, 1}), std::vector<std::uint32_t>{0});
  EXPECT_EQ(grid.faces_in_segment({0.2, 0.2, 0}, {0.2, 0.2, 0}), std::vector<std::uint32_t>{0});
  EXPECT_TRUE(grid.faces_in_segment({0.2, 0.2, 0.5}, {0.2, 0.2, 1}).empty());  // apart along z

  const Scene none;
  const SceneGrid empty(none);
  EXPECT_EQ(empty.cell_count(), 0u);
  int visits = 0;
  EXPECT_TRUE(empty.for_each_cell_on_segment({0, 0, 0}, {1, 1, 1}, [&](std::uint32_t) { ++visits; }));
  EXPECT_TRUE(
      empty.for_each_cell(ConvexBeam::from_apex({0, 0, 5}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, BeamExtent::whole),
                          [&](std::uint32_t) { ++visits; }));
  EXPECT_EQ(visits, 0);
  Scene bad = scene_of({{{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}}});
  EXPECT_THROW(SceneGrid{bad}, std::invalid_argument);
}

TEST(SceneGrid, MailboxOffersEachFaceOnceAndVisitorsStop) {
  std::mt19937_64 rng(8);
  const Scene scene = scene_of(random_triangles(300, 0.3, rng));
  const SceneGrid grid(scene);
  FaceMailbox mailbox(scene.faces.size());
  for (int walk = 0; walk < 2; ++walk) {  // the second walk offers everything again
    mailbox.clear();
    std::vector<std::uint32_t> offered;
    std::set<std::uint32_t> listed;
    grid.for_each_cell_on_segment({0, 0, 0}, {1, 1, 1}, [&](std::uint32_t c) {
      for (std::uint32_t f : grid.faces(c)) listed.insert(f);
      return grid.offer_faces(c, mailbox, [&](std::uint32_t f) { offered.push_back(f); });
    });
    EXPECT_GT(offered.size(), 10u);
    EXPECT_EQ(std::set<std::uint32_t>(offered.begin(), offered.end()).size(), offered.size());
    EXPECT_EQ(std::set<std::uint32_t>(offered.begin(), offered.end()), listed);
  }
  // Stopping: at the first cell, and at the first offered face.
  int cells = 0;
  EXPECT_FALSE(grid.for_each_cell_on_segment({0, 0, 0}, {1, 1, 1}, [&](std::uint32_t) { return ++cells < 1; }));
  EXPECT_EQ(cells, 1);
  mailbox.clear();
  int faces = 0;
  EXPECT_FALSE(grid.for_each_cell_on_segment({0, 0, 0}, {1, 1, 1}, [&](std::uint32_t c) {
    return grid.offer_faces(c, mailbox, [&](std::uint32_t) { return ++faces < 1; });
  }));
  EXPECT_EQ(faces, 1);
}

TEST(SceneGrid, CandidatesAreFewOnABigScene) {
  const Scene bunny = load_scene(test::data_path("scenes/bunny.json"), nullptr);
  const SceneGrid grid(bunny);
  ASSERT_GT(bunny.faces.size(), 3000u);
  std::mt19937_64 rng(9);
  const Vec3 light = bunny.lights.at(0).position;
  std::size_t total = 0;
  const int count = 200;
  for (int i = 0; i < count; ++i) {  // shadow rays from points on random faces to the light
    const Face& f = bunny.faces[rng() % bunny.faces.size()];
    const Vec3 p = (bunny.corner(f, 0) + bunny.corner(f, 1) + bunny.corner(f, 2)) / 3.0;
    const std::vector<std::uint32_t> found = grid.faces_in_segment(p, light);
    total += found.size();
    if (i < 20) check_segment_faces(grid, p, light);
  }
  EXPECT_LT(double(total) / count, 0.02 * double(bunny.faces.size()));
}

// ---- Beams -------------------------------------------------------------------

// The beam within `reach` times its polygon's distance (orthographic: times
// the polygon's size, d being a unit-ish vector), as tetrahedra, exactly.
std::vector<K::Tetrahedron_3> beam_pieces(const ConvexBeam& beam, double reach) {
  const std::vector<Vec3>& c = beam.polygon;
  if (beam.orthographic) reach *= glm::length(c[1] - c[0]) / glm::length(beam.direction);
  std::vector<Point> near, far;  // the beam between the two polygons
  for (const Vec3& p : c) {
    if (beam.orthographic) {
      near.push_back(exact(p) - exact_vector(beam.direction) * reach);
      far.push_back(beam.extent == BeamExtent::front ? exact(p) : exact(p) + exact_vector(beam.direction) * reach);
    } else {
      near.push_back(exact(beam.apex));
      far.push_back(beam.extent == BeamExtent::front ? exact(p)
                                                     : exact(beam.apex) + (exact(p) - exact(beam.apex)) * reach);
    }
  }
  std::vector<K::Tetrahedron_3> out;
  for (std::size_t i = 1; i + 1 < c.size(); ++i) {  // prism (or pyramid) over each fan triangle
    const std::array<std::size_t, 3> t{0, i, i + 1};
    if (!beam.orthographic) {
      out.emplace_back(near[0], far[t[0]], far[t[1]], far[t[2]]);
      continue;
    }
    out.emplace_back(near[t[0]], near[t[1]], near[t[2]], far[t[0]]);
    out.emplace_back(near[t[1]], near[t[2]], far[t[0]], far[t[1]]);
    out.emplace_back(near[t[2]], far[t[0]], far[t[1]], far[t[2]]);
  }
  return out;
}

std::vector<std::uint32_t> beam_cells(const SceneGrid& grid, const ConvexBeam& beam) {
  std::vector<std::uint32_t> cells;
  grid.for_each_cell(beam, [&](std::uint32_t c) { cells.push_back(c); });
  return cells;
}

// Every cell and face the exact beam meets is visited, cells slab by slab
// away from the apex; returns {visited cells, cells truly met}.
std::pair<std::size_t, std::size_t> check_beam(const SceneGrid& grid, const ConvexBeam& beam) {
  const std::vector<K::Tetrahedron_3> pieces = beam_pieces(beam, 1e4);
  const auto meets = [&](const auto& object) {
    for (const K::Tetrahedron_3& t : pieces)
      if (CGAL::do_intersect(t, object)) return true;
    return false;
  };
  const auto meets_face = [&](std::uint32_t f) {
    for (const K::Triangle_3& t : triangles(grid.scene(), f))
      if (meets(t)) return true;
    return false;
  };
  const std::vector<std::uint32_t> cells = beam_cells(grid, beam);
  const std::set<std::uint32_t> seen(cells.begin(), cells.end());
  EXPECT_EQ(seen.size(), cells.size()) << "a cell visited twice";
  std::size_t met = 0;
  for (std::uint32_t c = 0; c < grid.cell_count(); ++c)
    if (meets(cuboid(grid.cell_box(c)))) {
      ++met;
      EXPECT_TRUE(seen.count(c)) << "cell " << c << " missed";
    }
  const std::vector<std::uint32_t> faces = grid.faces_in_beam(beam);
  for (std::uint32_t f = 0; f < grid.scene().faces.size(); ++f)
    if (meets_face(f)) {
      EXPECT_TRUE(std::binary_search(faces.begin(), faces.end(), f)) << "face " << f << " missed";
    }
  // Order: the slab axis is where the sight lines go most; slabs by
  // distance from the apex's slab, or along the direction.
  Vec3 along = beam.direction;
  if (!beam.orthographic) {
    Vec3 centroid(0);
    for (const Vec3& p : beam.polygon) centroid += p / double(beam.polygon.size());
    along = centroid - beam.apex;
  }
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(along[i]) > std::fabs(along[axis])) axis = i;
  const int first =
      beam.orthographic ? (along[axis] >= 0 ? 0 : grid.dim(axis) - 1) : grid.last_cell(axis, beam.apex[axis]);
  int last_distance = -1;
  for (const std::uint32_t c : cells) {
    const int distance = std::abs(grid.cell_coords(c)[axis] - first);
    EXPECT_GE(distance, last_distance) << "cell " << c << " out of order";
    last_distance = std::max(last_distance, distance);
  }
  return {cells.size(), met};
}

std::vector<Vec3> face_polygon(const Scene& s, std::uint32_t f) {
  std::vector<Vec3> out;
  for (std::uint32_t k = 0; k < s.faces[f].corner_count; ++k) out.push_back(s.corner(s.faces[f], k));
  return out;
}

TEST(SceneGrid, BeamWalkVisitsEveryCellAndFaceTheBeamMeets) {
  std::mt19937_64 rng(10);
  const Scene scene = scene_of(random_triangles(120, 0.2, rng));
  const SceneGrid grid(scene);
  for (int i = 0; i < 64; ++i) {
    SCOPED_TRACE(i);
    const std::vector<Vec3> polygon = face_polygon(scene, std::uint32_t(rng() % scene.faces.size()));
    const BeamExtent extent = i % 2 ? BeamExtent::whole : BeamExtent::front;
    const ConvexBeam beam = i % 4 < 2 ? ConvexBeam::from_apex(random_point(rng, -0.5, 1.5), polygon, extent)
                                      : ConvexBeam::along(random_point(rng, -1, 1), polygon, extent);
    const auto [visited, met] = check_beam(grid, beam);
    // With the edge axes the test is exact but for the slack: a generic beam gets no extra cell.
    EXPECT_EQ(visited, met);
  }
  // Not convex (a dart, reflex corner first): the beam over its hull is walked.
  SCOPED_TRACE("dart");
  check_beam(grid, ConvexBeam::from_apex({0.5, 1.4, 0.5},
                                         {{0.5, 0.4, 0.45}, {0.2, 0.4, 0.2}, {0.5, 0.45, 0.9}, {0.8, 0.4, 0.2}},
                                         BeamExtent::front));
  // Wide: the apex just above a large polygon inside the grid, so the beam
  // spreads both ways along the slab axis.
  SCOPED_TRACE("wide");
  check_beam(grid, ConvexBeam::from_apex({0.5, 0.5, 0.52}, {{0.1, 0.1, 0.5}, {0.9, 0.1, 0.5}, {0.5, 0.9, 0.5}},
                                         BeamExtent::whole));
  // A quad polygon, and an apex on a grid vertex.
  const Vec3 v(grid.wall(0, 2), grid.wall(1, 2), grid.wall(2, 2));
  check_beam(grid, ConvexBeam::from_apex(v, {{0.2, 0.1, 0.9}, {0.8, 0.1, 0.9}, {0.8, 0.7, 0.95}, {0.2, 0.7, 0.95}},
                                         BeamExtent::whole));
  check_beam(grid, ConvexBeam::along({0, 0, -1}, {{0.2, 0.1, 0.5}, {0.8, 0.1, 0.5}, {0.8, 0.7, 0.5}, {0.2, 0.7, 0.5}},
                                     BeamExtent::front));
}

TEST(SceneGrid, BeamsInHugeAndTinyScenes) {
  for (const double scale : {1e30, 1e-30}) {
    SCOPED_TRACE(scale);
    std::mt19937_64 rng(12);
    const Scene scene = scene_of(random_triangles(100, 0.2, rng, scale));
    const SceneGrid grid(scene);
    for (int i = 0; i < 16; ++i) {
      const std::vector<Vec3> polygon = face_polygon(scene, std::uint32_t(rng() % scene.faces.size()));
      const BeamExtent extent = i % 2 ? BeamExtent::whole : BeamExtent::front;
      const ConvexBeam beam = i % 4 < 2 ? ConvexBeam::from_apex(scale * random_point(rng, -0.5, 1.5), polygon, extent)
                                        : ConvexBeam::along(random_point(rng, -1, 1), polygon, extent);
      const auto [visited, met] = check_beam(grid, beam);
      EXPECT_EQ(visited, met) << "beam " << i;
    }
  }
}

TEST(SceneGrid, ABeamThroughASmallFarFaceVisitsFewCells) {
  std::mt19937_64 rng(11);
  const Scene scene = scene_of(random_triangles(4000, 0.01, rng));
  const SceneGrid grid(scene);
  const Vec3 light(0.5, 0.5, 40);
  const std::vector<Vec3> small{{0.5, 0.5, 0.1}, {0.51, 0.5, 0.1}, {0.5, 0.51, 0.1}};
  const ConvexBeam beam = ConvexBeam::from_apex(light, small, BeamExtent::front);
  const auto [visited, met] = check_beam(grid, beam);
  EXPECT_EQ(visited, met);
  EXPECT_LE(visited, 4u * grid.dim(2));  // one column of the 20^3 cells, four if along a cell edge
  EXPECT_LT(grid.faces_in_beam(beam).size(), 20u);
  // Degenerate: the apex in the polygon's plane; the flat triangle it spans
  // with the polygon is walked as such (its cells touch z = 0.1, and the
  // box of the apex and the polygon).
  const ConvexBeam flat = ConvexBeam::from_apex({0.9, 0.9, 0.1}, small, BeamExtent::front);
  const std::vector<std::uint32_t> flat_cells = beam_cells(grid, flat);
  EXPECT_GE(flat_cells.size(), 4u);
  EXPECT_LE(flat_cells.size(), 30u);
  for (const std::uint32_t c : flat_cells) {
    const GridBox box = grid.cell_box(c);
    EXPECT_TRUE(box.lo.z <= 0.1 && 0.1 <= box.hi.z && box.hi.x >= 0.5 && box.lo.x <= 0.9 && box.hi.y >= 0.5 &&
                box.lo.y <= 0.9);
  }
  EXPECT_THROW(grid.faces_in_beam(ConvexBeam::from_apex(light, {{0, 0, 0}, {1, 0, 0}}, BeamExtent::front)),
               std::invalid_argument);
}

}  // namespace
}  // namespace faisceau
