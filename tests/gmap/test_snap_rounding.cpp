// snap_round: exact maps built by hand with rational coordinates (vertices
// closer than a double's spacing, within an ulp of an edge, slivers,
// hairline gaps, fans) round to maps that check_map accepts, with the big
// faces' labels and areas kept; naive rounding of the same maps fails.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <unordered_map>

#include "gmap/map_check.h"
#include "gmap/map_data.h"
#include "gmap/snap_rounding.h"

namespace faisceau {
namespace {

constexpr int kOut = -2;
constexpr double kGrid = 0x1p-32;

// An exact map given by its faces: vertices by index, rings with the face on
// their left (outer rings counter-clockwise, holes clockwise, y up).
struct ExactPolys {
  int width = 0, height = 0;
  std::vector<ExactPoint2> v;
  struct Face {
    int label;
    std::vector<std::vector<int>> rings;
  };
  std::vector<Face> faces;

  int add(const ExactFT& x, const ExactFT& y) {
    v.emplace_back(x, y);
    return int(v.size()) - 1;
  }

  // Each edge once, with the labels of both sides (kOut outside).
  std::vector<ExactEdge> edges() const {
    std::unordered_map<std::uint64_t, int> open;  // directed (a, b) -> label on its left
    std::vector<ExactEdge> out;
    auto key = [](int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); };
    for (const Face& f : faces)
      for (const auto& ring : f.rings)
        for (std::size_t k = 0; k < ring.size(); ++k) {
          const int a = ring[k], b = ring[(k + 1) % ring.size()];
          const auto twin = open.find(key(b, a));
          if (twin != open.end()) {
            out.push_back({v[b], v[a], twin->second, f.label});
            open.erase(twin);
          } else {
            open.emplace(key(a, b), f.label);
          }
        }
    // What is left borders the outside; keep a deterministic order.
    std::vector<std::pair<std::uint64_t, int>> rest(open.begin(), open.end());
    std::sort(rest.begin(), rest.end());
    for (const auto& [k, label] : rest) out.push_back({v[int(k >> 32)], v[int(k & 0xffffffffu)], label, kOut});
    return out;
  }

  // Exact area per label (to doubles at the end).
  std::map<int, double> areas() const {
    std::map<int, double> out;
    for (const Face& f : faces) {
      ExactFT twice = 0;
      for (const auto& ring : f.rings)
        for (std::size_t k = 0; k < ring.size(); ++k) {
          const ExactPoint2 &p = v[ring[k]], &q = v[ring[(k + 1) % ring.size()]];
          twice += p.x() * q.y() - q.x() * p.y();
        }
      out[f.label] += CGAL::to_double(twice / 2);
    }
    return out;
  }

  // Every vertex rounded to the nearest grid point on its own.
  MapData naive(double grid = kGrid) const {
    MapData m = frame(width, height);
    for (const Face& f : faces) {
      std::vector<Ring> rings;
      for (const auto& ring : f.rings) {
        Ring r;
        for (int i : ring)
          r.emplace_back(std::round(CGAL::to_double(v[i].x()) / grid) * grid,
                         std::round(CGAL::to_double(v[i].y()) / grid) * grid);
        rings.push_back(r);
      }
      add_region(m, f.label, std::move(rings));
    }
    return m;
  }

  static MapData frame(int width, int height) {
    MapData m;
    m.width = width;
    m.height = height;
    m.lights = 0;
    return m;
  }
  static void add_region(MapData& m, int label, std::vector<Ring> rings) {
    Region r;
    r.id = int(m.regions.size());
    PathElement e;
    e.face = label + 1000;
    e.object = "o";
    r.path = {e};
    r.color = {0.5, 0.5, 0.5};
    r.rings = std::move(rings);
    m.regions.push_back(std::move(r));
  }
};

MapData map_of(const RoundedMap& rounded, int width, int height) {
  MapData m = ExactPolys::frame(width, height);
  for (const RoundedFace& f : rounded.faces) ExactPolys::add_region(m, f.label, f.rings);
  return m;
}

std::map<int, double> areas_of(const RoundedMap& rounded) {
  std::map<int, double> out;
  for (const RoundedFace& f : rounded.faces)
    for (const auto& ring : f.rings) out[f.label] += ring_area(ring);
  return out;
}

std::string problems(const MapCheckReport& r) {
  std::string s;
  for (const auto& p : r.problems) s += p + "\n";
  return s;
}

bool on_grid(double x, double grid = kGrid) { return std::floor(x / grid) * grid == x; }

// The checks every rounded map must pass: check_map, coverage, grid
// coordinates, rings oriented, edges consistent with the faces.
void expect_valid(const RoundedMap& rounded, int width, int height, double grid = kGrid) {
  const MapCheckReport r = check_map(map_of(rounded, width, height));
  EXPECT_TRUE(r.valid) << problems(r);
  EXPECT_NEAR(r.covered_area, double(width) * height, 1e-9 * width * height);
  EXPECT_EQ(rounded.stats.label_conflicts, 0u);
  // The face on the left of each directed ring edge.
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, int> left_of;
  for (const RoundedFace& f : rounded.faces) {
    ASSERT_FALSE(f.rings.empty());
    for (std::size_t k = 0; k < f.rings.size(); ++k) {
      const auto& ring = f.rings[k];
      EXPECT_EQ(ring_area(ring) > 0, k == 0);
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec2 p = ring[i], q = ring[(i + 1) % ring.size()];
        EXPECT_TRUE(on_grid(p.x, grid) && on_grid(p.y, grid));
        left_of[{{p.x, p.y}, {q.x, q.y}}] = f.label;
      }
    }
  }
  std::size_t ring_edges = left_of.size();
  for (const RoundedEdge& e : rounded.edges) {
    EXPECT_NE(e.left, e.right);
    auto side = [&](glm::dvec2 p, glm::dvec2 q) {
      const auto it = left_of.find({{p.x, p.y}, {q.x, q.y}});
      return it == left_of.end() ? kOut : it->second;
    };
    EXPECT_EQ(side(e.a, e.b), e.left);
    EXPECT_EQ(side(e.b, e.a), e.right);
    ring_edges -= (e.left != kOut) + (e.right != kOut);
  }
  EXPECT_EQ(ring_edges, 0u);  // every ring edge is a map edge
}

void expect_areas_kept(const ExactPolys& exact, const RoundedMap& rounded, double min_area, double tolerance) {
  const auto before = exact.areas();
  const auto after = areas_of(rounded);
  for (const auto& [label, area] : before) {
    if (area < min_area) continue;
    const auto it = after.find(label);
    ASSERT_NE(it, after.end()) << "label " << label << " lost";
    EXPECT_NEAR(it->second, area, tolerance) << "label " << label;
  }
  for (const auto& [label, area] : after) EXPECT_TRUE(before.count(label)) << "label " << label << " invented";
}

TEST(SnapRound, PlainSplitKeepsAreasExactly) {
  // 4 x 3, split by the line (1, 0) - (3, 3) through (2, 1.5).
  ExactPolys m;
  m.width = 4, m.height = 3;
  const int a = m.add(0, 0), b = m.add(1, 0), c = m.add(4, 0), d = m.add(4, 3), e = m.add(3, 3), f = m.add(0, 3),
            mid = m.add(2, ExactFT(3) / 2);
  m.faces = {{7, {{a, b, mid, e, f}}}, {8, {{b, c, d, e, mid}}}};
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 4, 3);
  ASSERT_EQ(r.faces.size(), 2u);
  const auto areas = areas_of(r);
  EXPECT_EQ(areas.at(7), 6.0);
  EXPECT_EQ(areas.at(8), 6.0);
  EXPECT_EQ(r.stats.hot_pixels, 7u);
  EXPECT_EQ(r.stats.detours, 0u);
  // (2, 1.5) between two collinear edges is left out: 4 + 4 ring edges, 1
  // shared.
  EXPECT_EQ(r.edges.size(), 7u);
  for (const RoundedFace& f : r.faces) EXPECT_EQ(f.rings[0].size(), 4u);
}

TEST(SnapRound, VerticesCloserThanADoubleMerge) {
  // A boundary (2, 0) -> p -> p' -> (2, 3) with p' 1e-15 px right of p.
  ExactPolys m;
  m.width = 4, m.height = 3;
  const ExactFT px = ExactFT(7) / 3, py = ExactFT(3) / 2;
  const int a = m.add(0, 0), b = m.add(2, 0), c = m.add(4, 0), d = m.add(4, 3), e = m.add(2, 3), f = m.add(0, 3),
            p = m.add(px, py), q = m.add(px + ExactFT(1e-15), py);
  m.faces = {{1, {{a, b, p, q, e, f}}}, {2, {{b, c, d, e, q, p}}}};
  ASSERT_NE(m.v[p], m.v[q]);
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 4, 3);
  EXPECT_EQ(r.stats.hot_pixels, 7u);
  EXPECT_EQ(r.stats.collapsed_edges, 1u);
  ASSERT_EQ(r.faces.size(), 2u);
  for (const RoundedFace& f : r.faces) EXPECT_EQ(f.rings[0].size(), 5u);
  expect_areas_kept(m, r, 0, 1e-9);
  // Naive rounding repeats a vertex.
  EXPECT_FALSE(check_map(m.naive()).valid);
}

TEST(SnapRound, SliverTriangleCollapses) {
  // A (left) | S (sliver 1e-13 px wide) | B (right).
  ExactPolys m;
  m.width = 4, m.height = 3;
  const int a = m.add(0, 0), b = m.add(2, 0), c = m.add(4, 0), d = m.add(4, 3), e = m.add(2, 3), f = m.add(0, 3),
            s = m.add(ExactFT(2) + ExactFT(1e-13), ExactFT(3) / 2);
  m.faces = {{1, {{a, b, e, f}}}, {5, {{b, s, e}}}, {2, {{b, c, d, e, s}}}};
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 4, 3);
  ASSERT_EQ(r.faces.size(), 2u);
  const auto areas = areas_of(r);
  EXPECT_FALSE(areas.count(5));
  EXPECT_EQ(areas.at(1), 6.0);
  EXPECT_EQ(areas.at(2), 6.0);
  EXPECT_EQ(r.stats.shared_segments, 2u);  // A|S and S|B snapped together, twice
  EXPECT_FALSE(check_map(m.naive()).valid);  // the sliver rounds to zero area
}

// The classic case: a vertex 1e-14 px above an edge whose supporting line
// has no grid point near it; rounding the vertex alone puts it below.
ExactPolys vertex_near_edge() {
  ExactPolys m;
  m.width = 3, m.height = 2;
  const int a = m.add(0, 0), b = m.add(3, 0), c = m.add(3, 1), d = m.add(3, 2), e = m.add(0, 2);
  const int v = m.add(1, ExactFT(1) / 3 + ExactFT(1e-14)), p = m.add(ExactFT(3) / 2, 1), q = m.add(ExactFT(1) / 2, 1);
  m.faces = {{1, {{a, b, c}}},                  // A, below the line (0, 0) - (3, 1)
             {2, {{a, c, d, e}, {v, q, p}}},    // B, above, with a hole
             {3, {{v, p, q}}}};                 // C, the hole, its tip 1e-14 px above A
  return m;
}

TEST(SnapRound, VertexWithinAnUlpOfAnEdge) {
  const ExactPolys m = vertex_near_edge();
  // Naive rounding moves the tip across the edge: invalid.
  const MapCheckReport naive = check_map(m.naive());
  EXPECT_FALSE(naive.valid);
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 3, 2);
  EXPECT_EQ(r.stats.detours, 1u);  // the edge goes through the tip's pixel
  ASSERT_EQ(r.faces.size(), 3u);
  expect_areas_kept(m, r, 0, 1e-9);
  // B's boundary now passes the tip twice: an outer ring and a hole
  // touching it.
  for (const RoundedFace& f : r.faces)
    if (f.label == 2) {
      EXPECT_EQ(f.rings.size(), 2u);
    }
  // On the finest grid the screen allows (2^-50 px: the doubles near 2).
  const RoundedMap fine = snap_round(m.edges(), kOut, 0x1p-50);
  expect_valid(fine, 3, 2, 0x1p-50);
}

TEST(SnapRound, HairlineGap) {
  // A | G | B with G between the lines (1, 0) - (3, 3) and the same moved
  // 1e-12 px right, both bent at y = 1.
  ExactPolys m;
  m.width = 4, m.height = 3;
  const ExactFT eps(1e-12);
  const int a = m.add(0, 0), b = m.add(1, 0), b2 = m.add(1 + eps, 0), c = m.add(4, 0), d = m.add(4, 3),
            e2 = m.add(3 + eps, 3), e = m.add(3, 3), f = m.add(0, 3);
  const int k = m.add(ExactFT(5) / 3 + ExactFT(1e-13), 1), k2 = m.add(ExactFT(5) / 3 + eps, 1);
  m.faces = {{1, {{a, b, k, e, f}}}, {9, {{b, b2, k2, e2, e, k}}}, {2, {{b2, c, d, e2, k2}}}};
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 4, 3);
  const auto areas = areas_of(r);
  EXPECT_FALSE(areas.count(9));
  expect_areas_kept(m, r, 1, 1e-6);
  EXPECT_FALSE(check_map(m.naive()).valid);
}

TEST(SnapRound, FanOfThousandThinTriangles) {
  // 1000 triangles around an apex, in a disc of radius 1e-8 px (43 grid
  // steps): the rim has ~4 vertices per pixel, the triangles are thinner
  // than a pixel near the apex.
  ExactPolys m;
  m.width = 4, m.height = 3;
  const int a = m.add(0, 0), b = m.add(4, 0), c = m.add(4, 3), d = m.add(0, 3);
  const ExactFT cx = 2 + ExactFT(1) / 3, cy = ExactFT(3) / 2 + ExactFT(1) / 7;
  const int apex = m.add(cx, cy);
  const int n = 1000;
  std::vector<int> rim;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    rim.push_back(m.add(cx + ExactFT(1e-8 * std::cos(t)), cy + ExactFT(1e-8 * std::sin(t))));
  }
  std::vector<int> hole(rim.rbegin(), rim.rend());
  m.faces = {{0, {{a, b, c, d}, hole}}};
  for (int k = 0; k < n; ++k) m.faces.push_back({1 + k, {{apex, rim[k], rim[(k + 1) % n]}}});
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 4, 3);
  expect_areas_kept(m, r, 1, 1e-6);
  EXPECT_GT(r.stats.collapsed_edges, 0u);
  EXPECT_GT(r.faces.size(), 10u);
  EXPECT_LT(r.faces.size(), std::size_t(n));
  EXPECT_FALSE(check_map(m.naive()).valid);
}

TEST(SnapRound, NearlyCollinearEdges) {
  // A below (0, 1) - (4, 2); a sliver C between it and (0, 1) - (4, 2 + 1e-12);
  // B above. A grid point (2, 1.5) on the first line is a vertex, and the
  // second line passes 5e-13 px from it; a vertex 1e-12 px off the first
  // line splits the edge on the right.
  ExactPolys m;
  m.width = 4, m.height = 3;
  const ExactFT eps(1e-12);
  const int a = m.add(0, 0), b = m.add(4, 0), c = m.add(4, 2), c2 = m.add(4, 2 + eps), d = m.add(4, 3),
            e = m.add(0, 3), l = m.add(0, 1), mid = m.add(2, ExactFT(3) / 2),
            off = m.add(3, ExactFT(7) / 4 - eps);
  m.faces = {{1, {{a, b, c, off, mid, l}}}, {3, {{l, mid, off, c, c2}}}, {2, {{l, c2, d, e}}}};
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 4, 3);
  const auto areas = areas_of(r);
  EXPECT_FALSE(areas.count(3));
  expect_areas_kept(m, r, 1, 1e-6);
  EXPECT_GE(r.stats.detours, 1u);
  EXPECT_FALSE(check_map(m.naive()).valid);
}

TEST(SnapRound, EqualLabelsMergeAndIslandsCollapse) {
  // Two faces of label 1 side by side, an island of label 4 inside a ring of
  // label 5 1e-13 px wide inside the right one: the ring collapses, the
  // island stays, with label 1 around it.
  ExactPolys m;
  m.width = 4, m.height = 3;
  const ExactFT eps(1e-13);
  const int a = m.add(0, 0), b = m.add(2, 0), c = m.add(4, 0), d = m.add(4, 3), e = m.add(2, 3), f = m.add(0, 3);
  const int i0 = m.add(ExactFT(5) / 2, 1), i1 = m.add(ExactFT(7) / 2, 1), i2 = m.add(3, 2);
  const int o0 = m.add(ExactFT(5) / 2 - eps, 1 - eps), o1 = m.add(ExactFT(7) / 2 + 2 * eps, 1 - eps),
            o2 = m.add(3, 2 + 2 * eps);
  m.faces = {{1, {{a, b, e, f}}},
             {1, {{b, c, d, e}, {o0, o2, o1}}},
             {5, {{o0, o1, o2}, {i0, i2, i1}}},
             {4, {{i0, i1, i2}}}};
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 4, 3);
  ASSERT_EQ(r.faces.size(), 2u);
  const auto areas = areas_of(r);
  EXPECT_EQ(areas.at(4), 0.5);
  EXPECT_EQ(areas.at(1), 11.5);
  EXPECT_GE(r.stats.edges_merged, 1u);
}

TEST(SnapRound, TrivialMaps) {
  EXPECT_TRUE(snap_round({}, kOut).faces.empty());
  ExactPolys m;
  m.width = 5, m.height = 2;
  m.faces = {{3, {{m.add(0, 0), m.add(5, 0), m.add(5, 2), m.add(0, 2)}}}};
  std::vector<ExactEdge> edges = m.edges();
  edges.push_back({m.v[1], m.v[1], 3, 3});  // zero length: ignored
  const RoundedMap r = snap_round(edges, kOut);
  expect_valid(r, 5, 2);
  ASSERT_EQ(r.faces.size(), 1u);
  EXPECT_EQ(r.faces[0].label, 3);
  EXPECT_EQ(r.faces[0].rings.size(), 1u);
  EXPECT_EQ(ring_area(r.faces[0].rings[0]), 10.0);
  EXPECT_EQ(r.edges.size(), 4u);
  for (const RoundedEdge& e : r.edges) EXPECT_EQ(std::min(e.left, e.right), kOut);
}

TEST(SnapRound, RejectsABadGrid) {
  const ExactPolys m = vertex_near_edge();
  EXPECT_THROW(snap_round(m.edges(), kOut, 1e-9), std::invalid_argument);
  EXPECT_THROW(snap_round(m.edges(), kOut, 0), std::invalid_argument);
  EXPECT_THROW(snap_round(m.edges(), kOut, 0x1p-60), std::invalid_argument);  // 3 px = 3 * 2^60 steps
}

// Ties and pixel borders: coordinates exactly half-way between grid points
// round up (the pixels are half-open), an edge along a pixel's excluded top
// side does not go through it, one along its included bottom side does.
TEST(SnapRound, TiesRoundUpAndPixelsAreHalfOpen) {
  const ExactFT g(kGrid), half = g / 2;
  ExactPolys m;
  m.width = 3, m.height = 4;
  // e2: y = x - g/2 from (g/2, 0) to (3, 3 - g/2); e: y = x + g from (0, g)
  // to (3, 3 + g). Between them a strip S 1.5 g wide, around a triangle T
  // with corners (1, 1) and (2, 2) (e2 runs along the bottom side of their
  // pixels) and (1.5, 1.5 + g/2) (a tie: it rounds onto e).
  const int o = m.add(0, 0), e2a = m.add(half, 0), br = m.add(3, 0), e2b = m.add(3, 3 - half),
            eb = m.add(3, 3 + g), tr = m.add(3, 4), tl = m.add(0, 4), ea = m.add(0, g);
  const int t0 = m.add(1, 1), t1 = m.add(2, 2), t2 = m.add(ExactFT(3) / 2, ExactFT(3) / 2 + half);
  m.faces = {{1, {{e2a, br, e2b}}},
             {2, {{o, e2a, e2b, eb, ea}, {t0, t2, t1}}},
             {3, {{t0, t1, t2}}},
             {4, {{ea, eb, tr, tl}}}};
  const RoundedMap r = snap_round(m.edges(), kOut);
  expect_valid(r, 3, 4);
  expect_areas_kept(m, r, 0, 1e-9);
  std::set<std::pair<double, double>> points;
  for (const RoundedFace& f : r.faces)
    for (const auto& ring : f.rings)
      for (const auto& p : ring) points.insert({p.x, p.y});
  EXPECT_TRUE(points.count({kGrid, 0}));           // g/2 rounded up
  EXPECT_TRUE(points.count({1.5, 1.5 + kGrid}));   // 1.5 + g/2 rounded up
  EXPECT_TRUE(points.count({3, 3}));               // 3 - g/2 rounded up
  // e2 goes through (1, 1) and (2, 2): T's bottom side is shared with face 1.
  bool shared = false;
  for (const RoundedEdge& e : r.edges)
    shared |= ((e.a == glm::dvec2(1, 1) && e.b == glm::dvec2(2, 2)) ||
               (e.a == glm::dvec2(2, 2) && e.b == glm::dvec2(1, 1))) &&
              std::min(e.left, e.right) == 1 && std::max(e.left, e.right) == 3;
  EXPECT_TRUE(shared);
  // S splits in two where T touches e; both pieces keep its label.
  int pieces = 0;
  for (const RoundedFace& f : r.faces) pieces += f.label == 2;
  EXPECT_EQ(pieces, 2);
}

// A jittered triangulated grid with rational vertices, some moved to within
// 1e-16 .. 1e-9 px of a neighbour or of the opposite side of one of their
// triangles (inside their convex link, so the exact map stays valid).
ExactPolys near_degenerate_triangulation(unsigned seed, int labels) {
  const int w = 8, h = 6, nx = 16, ny = 12;
  ExactPolys m;
  m.width = w, m.height = h;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> jitter(-7, 7), pick(0, 5), scale(0, 3), label(0, std::max(labels, 1) - 1);
  auto at = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      ExactFT x = ExactFT(i) / 2, y = ExactFT(j) / 2;
      if (i > 0 && i < nx) x += ExactFT(jitter(rng)) / 168;  // at most 1/24 of a cell
      if (j > 0 && j < ny) y += ExactFT(jitter(rng)) / 168;
      m.add(x, y);
    }
  // The link of (i, j), counter-clockwise (each cell split by the diagonal
  // (i, j) - (i + 1, j + 1)): a convex hexagon.
  const int di[6] = {1, 1, 0, -1, -1, 0}, dj[6] = {0, 1, 1, 0, -1, -1};
  std::vector<bool> moved(m.v.size(), false);
  std::uniform_int_distribution<int> ci(1, nx - 1), cj(1, ny - 1);
  const double factors[4] = {1e-9, 1e-11, 1e-13, 1e-16};
  for (int n = 0; n < 40; ++n) {
    const int i = ci(rng), j = cj(rng);
    bool free = !moved[at(i, j)];
    for (int k = 0; k < 6; ++k) free = free && !moved[at(i + di[k], j + dj[k])];
    if (!free) continue;
    const int k = pick(rng);
    const ExactPoint2& a = m.v[at(i + di[k], j + dj[k])];
    const ExactPoint2& b = m.v[at(i + di[(k + 1) % 6], j + dj[(k + 1) % 6])];
    const ExactPoint2 target = n % 2 ? a : CGAL::midpoint(a, b);
    const ExactFT f(factors[scale(rng)]);
    m.v[at(i, j)] = target + (m.v[at(i, j)] - target) * f;
    moved[at(i, j)] = true;
  }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.faces.push_back({labels ? label(rng) : 2 * (j * nx + i), {{at(i, j), at(i + 1, j), at(i + 1, j + 1)}}});
      m.faces.push_back({labels ? label(rng) : 2 * (j * nx + i) + 1, {{at(i, j), at(i + 1, j + 1), at(i, j + 1)}}});
    }
  return m;
}

TEST(SnapRound, RandomNearDegenerateTriangulations) {
  std::size_t naive_invalid = 0, detours = 0, shared = 0;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ExactPolys m = near_degenerate_triangulation(seed, seed % 3 == 0 ? 3 : 0);
    const RoundedMap r = snap_round(m.edges(), kOut);
    expect_valid(r, m.width, m.height);
    expect_areas_kept(m, r, 1e-6, 1e-6);
    naive_invalid += !check_map(m.naive()).valid;
    detours += r.stats.detours;
    shared += r.stats.shared_segments;
  }
  EXPECT_GT(naive_invalid, 12u);  // the maps are hard
  EXPECT_GT(detours, 0u);
  EXPECT_GT(shared, 0u);
}

// A triangulated grid of ~200k edges with rational vertices, some of them
// nearly coincident: rounds fast and valid.
TEST(SnapRound, LargeMapIsFast) {
  const int w = 640, h = 480, nx = 300, ny = 222;
  ExactPolys m;
  m.width = w, m.height = h;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> jitter(-1000, 1000);
  std::vector<int> id((nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      ExactFT x = ExactFT(i * w) / nx, y = ExactFT(j * h) / ny;
      if (i > 0 && i < nx) x += ExactFT(jitter(rng)) / 3001 * ExactFT(w) / nx / 4;
      if (j > 0 && j < ny) y += ExactFT(jitter(rng)) / 3001 * ExactFT(h) / ny / 4;
      id[j * (nx + 1) + i] = m.add(x, y);
    }
  // Now and then a vertex a hair away from its left neighbour's edge.
  for (int j = 1; j < ny; j += 7)
    for (int i = 2; i < nx; i += 5) {
      const ExactPoint2& p = m.v[id[j * (nx + 1) + i - 1]];
      const ExactPoint2& q = m.v[id[(j + 1) * (nx + 1) + i]];
      m.v[id[j * (nx + 1) + i]] = ExactPoint2((p.x() + q.x()) / 2 + ExactFT(1e-13), (p.y() + q.y()) / 2);
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v00 = id[j * (nx + 1) + i], v10 = id[j * (nx + 1) + i + 1], v01 = id[(j + 1) * (nx + 1) + i],
                v11 = id[(j + 1) * (nx + 1) + i + 1];
      const int label = 2 * (j * nx + i);
      m.faces.push_back({label, {{v00, v10, v11}}});
      m.faces.push_back({label + 1, {{v00, v11, v01}}});
    }
  const std::vector<ExactEdge> edges = m.edges();
  ASSERT_GT(edges.size(), 195000u);
  const auto start = std::chrono::steady_clock::now();
  const RoundedMap r = snap_round(edges, kOut);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "snap_round: " << edges.size() << " edges, " << r.faces.size() << " faces in " << seconds
            << " s; hot " << r.stats.hot_pixels << ", candidates " << r.stats.candidates << ", detours "
            << r.stats.detours << ", shared " << r.stats.shared_segments << "\n";
  // ~0.2 s with -O2; the margin is for unoptimised builds and busy machines:
  // it catches super-linear behaviour; the figure itself is only printed.
  EXPECT_LT(seconds, 6.0);
  EXPECT_GT(r.stats.detours, 0u);
  expect_valid(r, w, h);
}

}  // namespace
}  // namespace faisceau
