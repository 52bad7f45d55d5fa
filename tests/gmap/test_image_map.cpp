// The image map's construction grid and its two ways of painting: one
// polygon at a time, and a batch in one sweep, which must give the very
// same map.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "gmap/construction_grid.h"
#include "gmap/image_map.h"

namespace faisceau {
namespace {

std::vector<ExactPoint2> box(double x0, double y0, double x1, double y1) {
  return {ExactPoint2(x0, y0), ExactPoint2(x1, y0), ExactPoint2(x1, y1), ExactPoint2(x0, y1)};
}

// Per label: exact area (Green's formula over the edges) and the number of
// faces, once the grid has been merged away.
std::map<int, std::pair<ExactFT, int>> summary(ImageMap& map) {
  map.merge_equal([](int label) { return long(label); });
  std::map<int, std::pair<ExactFT, int>> out;
  for (const ImageMap::Edge& e : map.edges()) {
    const ExactFT twice = e.a.x() * e.b.y() - e.b.x() * e.a.y();
    if (e.left != ImageMap::kOutside) out.emplace(e.left, std::make_pair(ExactFT(0), 0)).first->second.first += twice / 2;
    if (e.right != ImageMap::kOutside) out.emplace(e.right, std::make_pair(ExactFT(0), 0)).first->second.first -= twice / 2;
  }
  for (const ImageMap::LabelBox& b : map.label_boxes()) ++out[b.label].second;
  return out;
}

// A polygon with a depth a x + b y + c (lower is nearer).
struct DepthPolygon {
  std::vector<ExactPoint2> points;
  double a, b, c;
};

// Polygon k takes label k + 1 where its depth is below the label's.
ImageMap::BatchCompare by_depth(const std::vector<DepthPolygon>& polys) {
  return [&polys](std::size_t k, int existing) {
    ImageMap::Comparison c;
    c.label = int(k) + 1;
    if (existing == ImageMap::kBackground) return c;
    const DepthPolygon &p = polys[k], &q = polys[std::size_t(existing - 1)];
    // Nearer where p's depth is below q's: (q - p) > 0.
    c.nearer_where = {ExactFT(q.a) - ExactFT(p.a), ExactFT(q.b) - ExactFT(p.b), ExactFT(q.c) - ExactFT(p.c)};
    c.kind = ImageMap::kind_over(p.points, c.nearer_where);
    return c;
  };
}

// n random convex polygons of 3 to 6 corners on a 1/64 px grid, their
// centres in [x0, x1] x [y0, y1], radii 2 to 2 + r.
std::vector<DepthPolygon> random_polygons(std::mt19937_64& rng, int n, double x0, double x1, double y0, double y1,
                                          double r) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<DepthPolygon> polys;
  for (int k = 0; k < n; ++k) {
    const double cx = x0 + (x1 - x0) * u(rng), cy = y0 + (y1 - y0) * u(rng), radius = 2 + r * u(rng);
    std::vector<ExactPoint2> p;
    const int corners = 3 + int(u(rng) * 4);
    for (int i = 0; i < corners; ++i) {
      const double t = 6.283185307179586 * (i + 0.3 * u(rng)) / corners;
      p.emplace_back(std::round((cx + radius * std::cos(t)) * 64) / 64, std::round((cy + radius * std::sin(t)) * 64) / 64);
    }
    polys.push_back({p, u(rng) - 0.5, u(rng) - 0.5, 100 * u(rng)});
  }
  return polys;
}

TEST(ConstructionGrid, CellsFollowThePointsAndScaleWithTheScreen) {
  // A dense cluster in one corner of a sparse screen.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<glm::dvec2> points;
  for (int k = 0; k < 2000; ++k) points.emplace_back(10 * u(rng), 10 * u(rng));
  for (int k = 0; k < 20; ++k) points.emplace_back(320 * u(rng), 240 * u(rng));
  const ConstructionGrid grid(320, 240, points, 16, 2, 14);
  double area = 0, smallest = 1e300, largest = 0;
  std::size_t most = 0;
  for (const auto& c : grid.cells()) {
    const double a = (c.x1 - c.x0) * (c.y1 - c.y0);
    area += a;
    smallest = std::min(smallest, a);
    largest = std::max(largest, a);
    std::size_t in = 0;
    for (const auto& p : points) in += p.x >= c.x0 && p.x < c.x1 && p.y >= c.y0 && p.y < c.y1;
    most = std::max(most, in);
  }
  EXPECT_EQ(area, 320.0 * 240.0);  // the cells tile the screen (areas are exact here)
  EXPECT_LE(most, 16u);             // every cell holds at most max_points
  EXPECT_GE(largest, 80.0 * 60.0);  // the sparse part keeps the min_depth cells
  EXPECT_LT(smallest, 1.0);         // the cluster is cut fine
  EXPECT_EQ(grid.cells()[grid.cell_at(5, 5)].x0 <= 5, true);

  // The same picture at 8 times the size: the same cells, 8 times larger.
  std::vector<glm::dvec2> scaled;
  for (const auto& p : points) scaled.push_back(8.0 * p);
  const ConstructionGrid big(2560, 1920, scaled, 16, 2, 14);
  ASSERT_EQ(big.cells().size(), grid.cells().size());
  for (std::size_t k = 0; k < grid.cells().size(); ++k) {
    EXPECT_EQ(big.cells()[k].x0, 8 * grid.cells()[k].x0);
    EXPECT_EQ(big.cells()[k].y1, 8 * grid.cells()[k].y1);
  }
  // Boxes visit exactly the cells they meet.
  std::size_t visited = 0;
  grid.for_cells(0, 0, 320, 240, [&](std::size_t) { return ++visited, true; });
  EXPECT_EQ(visited, grid.cells().size());
}

// Polygons painted in depth order with a comparison that sometimes crosses
// (a linear "depth" per label): the batch must give what painting one by
// one gives, label by label, to the exact area.
TEST(ImageMap, BatchPaintsWhatPaintingInTurnPaints) {
  std::mt19937_64 rng(11);
  const std::vector<DepthPolygon> polys = random_polygons(rng, 60, 14, 66, 14, 46, 10);  // inside the screen
  const ImageMap::BatchCompare compare = by_depth(polys);
  std::vector<glm::dvec2> corners;
  for (const auto& p : polys)
    for (const auto& v : p.points) corners.emplace_back(CGAL::to_double(v.x()), CGAL::to_double(v.y()));

  ImageMap one(80, 60), batch(80, 60);
  one.set_grid(ConstructionGrid(80, 60, corners, 8, 1, 10));
  batch.set_grid(ConstructionGrid(80, 60, corners, 8, 1, 10));
  for (std::size_t k = 0; k < polys.size(); ++k)
    one.paint(polys[k].points, [&](int existing) { return compare(k, existing); });
  std::vector<std::vector<ExactPoint2>> all;
  for (const auto& p : polys) all.push_back(p.points);
  EXPECT_TRUE(batch.paint_batch(all, compare));
  EXPECT_TRUE(one.is_valid());
  EXPECT_TRUE(batch.is_valid());
  EXPECT_GT(batch.counters().depth_splits, 0u);  // the comparisons did cross
  EXPECT_EQ(batch.counters().batches, 1u);
  const auto a = summary(one), b = summary(batch);
  ASSERT_EQ(a.size(), b.size());
  ExactFT total = 0;
  for (const auto& [label, area_faces] : a) {
    ASSERT_TRUE(b.count(label)) << label;
    EXPECT_TRUE(area_faces.first == b.at(label).first) << label;  // exact areas
    EXPECT_EQ(area_faces.second, b.at(label).second) << label;
    total += area_faces.first;
  }
  EXPECT_TRUE(total == ExactFT(80 * 60));
  // One polygon painted alone takes its area from the background.
  ImageMap single(80, 60);
  single.paint_batch({box(10, 10, 20, 30)}, [](std::size_t, int) { return ImageMap::Comparison{ImageMap::Comparison::nearer, {}, 5}; });
  const auto s = summary(single);
  EXPECT_TRUE(s.at(5).first == ExactFT(200));
  EXPECT_EQ(s.at(5).second, 1);
}

// A fresh map whose grid is two levels deep painted in 4 x 4 tiles (joined
// along x = 20, 40, 60 and y = 15, 30, 45 here), each tile taking the
// polygons in an order of its own: the map must be the one painting in
// turn gives, whatever the threads. Polygons cross the seams, lie along
// them, have corners on them and on a tile corner; a fan shares its
// spokes; comparisons cross.
TEST(ImageMap, TiledBatchIsTheMapOfOneArrangement) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<DepthPolygon> polys = random_polygons(rng, 80, 12, 68, 12, 48, 9);
  auto add = [&](std::vector<ExactPoint2> p) { polys.push_back({std::move(p), u(rng) - 0.5, u(rng) - 0.5, 100 * u(rng)}); };
  add(box(20, 5, 27, 12));   // its left edge on the seam x = 20
  add(box(13, 15, 20, 22));  // along two seams, from the other side
  add({ExactPoint2(40, 30), ExactPoint2(47, 33), ExactPoint2(43, 38)});  // a corner on a tile corner
  const ExactPoint2 centre(39.5, 30.25);  // a fan over the tile corner (40, 30)
  std::vector<ExactPoint2> rim;
  for (int k = 0; k < 10; ++k)
    rim.emplace_back(std::round((39.5 + 6 * std::cos(k * 0.628)) * 64) / 64, std::round((30.25 + 5 * std::sin(k * 0.628)) * 64) / 64);
  for (int k = 0; k < 10; ++k) add({centre, rim[std::size_t(k)], rim[std::size_t(k + 1) % 10]});
  const ImageMap::BatchCompare compare = by_depth(polys);
  std::vector<glm::dvec2> corners;
  for (const auto& p : polys)
    for (const auto& v : p.points) corners.emplace_back(CGAL::to_double(v.x()), CGAL::to_double(v.y()));
  const ConstructionGrid grid(80, 60, corners, 8, 3, 10);
  ASSERT_GE(grid.min_depth(), 2);
  std::vector<std::vector<ExactPoint2>> all;
  for (const auto& p : polys) all.push_back(p.points);
  // Every polygon in every tile (those off a tile leave no part there),
  // in turn in odd tiles and backwards in even ones.
  std::vector<std::vector<std::size_t>> lists(ImageMap::kTiles);
  for (std::size_t n = 0; n < lists.size(); ++n)
    for (std::size_t k = 0; k < all.size(); ++k) lists[n].push_back(n % 2 ? k : all.size() - 1 - k);

  ImageMap one(80, 60);
  one.set_grid(grid);
  for (std::size_t k = 0; k < polys.size(); ++k)
    one.paint(polys[k].points, [&](int existing) { return compare(k, existing); });
  std::vector<std::vector<ImageMap::Edge>> edges;
  for (const int threads : {1, 3}) {
    ImageMap tiled(80, 60);
    tiled.set_grid(grid);
    tiled.set_threads(threads);
    ASSERT_TRUE(tiled.tileable());
    EXPECT_EQ(tiled.tile(6).x0, 40);
    EXPECT_EQ(tiled.tile(6).y1, 30);
    EXPECT_TRUE(tiled.paint_tiles(all, lists, compare));
    EXPECT_FALSE(tiled.tileable());
    EXPECT_TRUE(tiled.is_valid());
    EXPECT_GT(tiled.counters().depth_splits, 0u);
    // Later paints go into the joined map as into any.
    EXPECT_TRUE(tiled.paint(box(18, 13, 42, 32), [](int) { return ImageMap::Comparison{ImageMap::Comparison::nearer, {}, 999}; }));
    EXPECT_TRUE(tiled.is_valid());
    edges.push_back(tiled.edges());
  }
  one.paint(box(18, 13, 42, 32), [](int) { return ImageMap::Comparison{ImageMap::Comparison::nearer, {}, 999}; });
  ASSERT_EQ(edges[0].size(), edges[1].size());
  for (std::size_t k = 0; k < edges[0].size(); ++k) {  // the thread count changes nothing, in order
    EXPECT_TRUE(edges[0][k].a == edges[1][k].a && edges[0][k].b == edges[1][k].b);
    EXPECT_EQ(edges[0][k].left, edges[1][k].left);
    EXPECT_EQ(edges[0][k].right, edges[1][k].right);
  }
  ImageMap tiled(80, 60);
  tiled.set_grid(grid);
  tiled.paint_tiles(all, lists, compare);
  tiled.paint(box(18, 13, 42, 32), [](int) { return ImageMap::Comparison{ImageMap::Comparison::nearer, {}, 999}; });
  const auto a = summary(one), b = summary(tiled);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [label, area_faces] : a) {
    ASSERT_TRUE(b.count(label)) << label;
    EXPECT_TRUE(area_faces.first == b.at(label).first) << label;
    EXPECT_EQ(area_faces.second, b.at(label).second) << label;
  }
  EXPECT_EQ(one.vertex_count(), tiled.vertex_count());
}

// After merging, no vertex is left between two edges in line: where the
// edge between two faces of one key goes, its ends go too.
TEST(ImageMap, MergedMapHasNoVertexInTheMiddleOfAStraightEdge) {
  ImageMap map(40, 40);
  auto takes = [](int label) {
    return [label](int) {
      ImageMap::Comparison c;
      c.label = label;
      return c;
    };
  };
  map.paint(box(0, 0, 10, 20), takes(1));
  map.paint(box(10, 0, 20, 20), takes(2));
  map.paint(box(0, 20, 20, 40), takes(3));  // its lower edge runs along two edges already there
  map.merge_equal([](int label) { return long(label == 2 ? 1 : label); });
  // Left: the screen's 4 corners, (20, 0), (0, 20), (20, 20), (20, 40).
  EXPECT_EQ(map.vertex_count(), 8u);
  for (const ImageMap::Edge& e : map.edges())
    if (e.a.y() == 20 && e.b.y() == 20) {
      EXPECT_TRUE(CGAL::abs(e.b.x() - e.a.x()) == 20);
    }
  EXPECT_TRUE(map.is_valid());
}

}  // namespace
}  // namespace faisceau

namespace faisceau {
namespace {

// Point location follows the picture's local density, not the pixels: a
// dense cluster of small triangles painted one by one, in a map whose grid
// follows their corners, visits a bounded number of faces per located
// point; the same work under a uniform grid of cells 32 px wide (the grid
// this map once had) visits many more, and more at a smaller image size.
TEST(ImageMap, PointLocationCostFollowsTheDensityNotThePixels) {
  auto faces_per_point = [](double scale, bool adaptive) {
    const int width = int(64 * scale), height = int(48 * scale);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<std::vector<ExactPoint2>> triangles;
    std::vector<glm::dvec2> corners;
    for (int k = 0; k < 1500; ++k) {
      // A cluster in one corner: 1500 triangles of about 0.3 x 0.3 (scaled).
      const double x = 2 + 12 * u(rng), y = 2 + 12 * u(rng);
      std::vector<ExactPoint2> t;
      for (const auto& [dx, dy] : {std::pair{0.0, 0.0}, {0.3, 0.05}, {0.1, 0.3}}) {
        const double px = std::round((x + dx) * scale * 1024) / 1024, py = std::round((y + dy) * scale * 1024) / 1024;
        t.emplace_back(px, py);
        corners.emplace_back(px, py);
      }
      triangles.push_back(t);
    }
    ImageMap map(width, height);
    // Adaptive: the product's rule. Uniform: cells of 32 px (min depth until then, no split on density).
    const int uniform_depth = int(std::ceil(std::log2(std::max(width, height) / 32.0)));
    map.set_grid(adaptive ? ConstructionGrid(width, height, corners, 64, 0, 14)
                          : ConstructionGrid(width, height, corners, std::size_t(1) << 40, uniform_depth, uniform_depth));
    int label = 0;
    for (const auto& t : triangles)
      map.paint(t, [&](int existing) {
        ImageMap::Comparison c;
        c.label = ++label;
        if (existing != ImageMap::kBackground) c.kind = ImageMap::Comparison::farther;
        return c;
      });
    const ImageMap::Counters c = map.counters();
    EXPECT_GT(c.located_points, 1000u);
    return double(c.located_faces_visited) / double(c.located_points);
  };
  const double small_adaptive = faces_per_point(4, true), large_adaptive = faces_per_point(32, true);
  const double small_uniform = faces_per_point(4, false);
  EXPECT_LT(small_adaptive, 12);
  EXPECT_LT(large_adaptive, 12);
  EXPECT_LT(std::max(small_adaptive, large_adaptive), 1.5 * std::min(small_adaptive, large_adaptive));
  EXPECT_GT(small_uniform, 5 * small_adaptive);
}

}  // namespace
}  // namespace faisceau

namespace faisceau {
namespace {

ExactFT rings_area(const std::vector<ImageMap::Ring>& rings) {
  ExactFT twice = 0;
  for (const auto& r : rings)
    for (std::size_t k = 0; k < r.points.size(); ++k) {
      const ExactPoint2 &a = r.points[k], &b = r.points[(k + 1) % r.points.size()];
      twice += a.x() * b.y() - b.x() * a.y();
    }
  return twice / 2;
}

// The union by winding numbers (edges two polygons share cancel out) is
// the union by painting: a fan of triangles sharing their edges by their
// very points (a mesh patch's shadow), others overlapping it, some cut by
// the screen's border, some sharing an edge's line but not its points.
TEST(ImageMap, UnionByWindingIsTheUnionByPainting) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  auto at = [](double x, double y) { return ExactPoint2(std::round(x * 256) / 256, std::round(y * 256) / 256); };
  std::vector<ImageMap::Ring> polygons;
  // A fan: its spokes are shared objects, so its inner edges cancel.
  const ExactPoint2 centre = at(30, 20);
  std::vector<ExactPoint2> rim;
  for (int k = 0; k < 12; ++k) rim.push_back(at(30 + 10 * std::cos(k * 0.5236), 20 + 8 * std::sin(k * 0.5236)));
  for (int k = 0; k < 12; ++k) polygons.push_back({{centre, rim[k], rim[(k + 1) % 12]}, {}});
  // Overlapping triangles, some reaching the border x = 0 (clipped there).
  for (int k = 0; k < 20; ++k) {
    const double x = 60 * u(rng), y = 40 * u(rng);
    polygons.push_back({{at(x, y), at(x + 8 * u(rng) + 1, y + 2 * u(rng)), at(x + 3 * u(rng), y + 7 * u(rng) + 1)}, {}});
  }
  for (auto& p : polygons)
    p.points = clip_to_box(p.points, 0, 0, 64, 48);
  polygons.erase(std::remove_if(polygons.begin(), polygons.end(), [](const ImageMap::Ring& r) { return r.points.size() < 3; }),
                 polygons.end());
  // Two squares with collinear edges on the line y = 30 made of different points.
  polygons.push_back({{at(5, 30), at(15, 30), at(15, 40), at(5, 40)}, {}});
  polygons.push_back({{at(10, 30), at(20, 30), at(20, 35), at(10, 35)}, {}});
  std::vector<ImageMap::Ring> ccw;
  for (const auto& p : polygons) {
    ImageMap::Ring r = p;
    if (CGAL::orientation(r.points[0], r.points[1], r.points[2]) == CGAL::CLOCKWISE)
      std::reverse(r.points.begin(), r.points.end());
    ccw.push_back(r);
  }
  const ExactFT by_winding = rings_area(ImageMap::union_of(polygons, 64, 48));
  const ExactFT by_painting = rings_area(ImageMap::painted_union(ccw, 64, 48));
  EXPECT_TRUE(by_winding == by_painting) << CGAL::to_double(by_winding) << " " << CGAL::to_double(by_painting);
  EXPECT_GT(CGAL::to_double(by_winding), 300);
  // The fan alone: its outline, the 12-gon.
  const std::vector<ImageMap::Ring> fan(polygons.begin(), polygons.begin() + 12);
  const auto outline = ImageMap::union_of(fan, 64, 48);
  ASSERT_EQ(outline.size(), 1u);
  EXPECT_EQ(outline[0].points.size(), 12u);
  EXPECT_TRUE(rings_area(outline) == rings_area(ImageMap::painted_union(std::vector<ImageMap::Ring>(ccw.begin(), ccw.begin() + 12), 64, 48)));
}

}  // namespace
}  // namespace faisceau
