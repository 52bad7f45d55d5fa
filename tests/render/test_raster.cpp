// The exact raster (render/raster.h) against an independent reference
// (Sutherland–Hodgman clipping of every region to every pixel), against
// areas computed by hand, and against Cairo's antialiasing, which leaks the
// background between adjacent paths (conflation) where the raster does not.
#include <gtest/gtest.h>

#include <cairo/cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>

#include <glm/geometric.hpp>

#include "render/raster.h"
#include "render/test_raster_reference.h"

namespace faisceau {
namespace {

using test::map_of;
using test::rect;
using test::region_of;
using test::reversed;

double max_difference(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  double worst = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(a.pixels[i][c] - b.pixels[i][c]));
  return worst;
}

// Every pixel's coverage summed over the regions (each region coloured 1).
Image coverage_sum(MapData map, const RasterView& view = {}) {
  for (auto& r : map.regions) r.color = glm::dvec3(1);
  return rasterize(map, ShadingMode::flat, view, nullptr);
}

double worst_coverage_error(const Image& sum) {
  double worst = 0;
  for (const auto& p : sum.pixels) worst = std::max(worst, std::abs(p.r - 1));
  return worst;
}

TEST(Raster, TriangleUnderOnePixelAddsItsAreaTimesItsColour) {
  const Ring tri{{3.1, 2.2}, {3.9, 2.3}, {3.4, 2.95}};
  const double area = ring_area(tri);
  ASSERT_GT(area, 0.1);
  const glm::dvec3 color{0.3, 0.6, 0.9};
  const Image image = rasterize(map_of(7, 5, {region_of({tri}, color)}), ShadingMode::flat, {}, nullptr);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      for (int c = 0; c < 3; ++c) {
        // Rounding: a few operations on numbers below 10.
        const double expected = x == 3 && y == 2 ? area * color[c] : 0.0;
        EXPECT_NEAR(image.at(x, y)[c], expected, 1e-12) << x << "," << y;
      }
}

TEST(Raster, HandMadeMapsEqualTheClippedReference) {
  // A concave region with a hole touching its outer ring, a sliver, a region
  // sticking out of the screen on every side, a square exactly on pixel
  // lines, and a nearly horizontal edge.
  const Ring concave{{0.5, 0.25}, {6.75, 0.5}, {3.2, 2.1}, {6.5, 4.6}, {0.3, 4.9}};
  const Ring hole = reversed({{0.5, 0.25}, {2.9, 1.4}, {1.1, 2.7}});
  const Ring sliver{{0.1, 4.95}, {6.9, 4.96}, {6.9, 4.9601}};
  const Ring outside{{-3.3, -2.1}, {9.2, 1.7}, {4.4, 8.8}};
  const Ring square = rect(2, 1, 4, 3);
  const Ring flat{{0.2, 3.0}, {6.8, 3.001}, {6.8, 3.9}};
  const MapData map = map_of(7, 5, {region_of({concave, hole}, {1, 0, 0}), region_of({sliver}, {0, 1, 0}),
                                    region_of({outside}, {0, 0, 1}), region_of({square}, {0.5, 0.5, 0}),
                                    region_of({flat}, {0.2, 0.3, 0.4})});
  for (const RasterView& view : {RasterView{}, RasterView{std::nullopt, 23, 17},
                                 RasterView{glm::dvec4(1.3, 0.7, 4.1, 3.9), 31, 29},
                                 RasterView{glm::dvec4(-2, -1, 9, 6), 5, 4}}) {
    const Image image = rasterize(map, ShadingMode::flat, view, nullptr);
    const Image reference = test::reference_raster(map, raster_frame(map, view));
    EXPECT_LT(max_difference(image, reference), 1e-12);
  }
}

TEST(Raster, CoverageSumsToOneOnAPartition) {
  const MapData map = test::jittered_partition(40, 30, 12, 7);
  const double worst = worst_coverage_error(coverage_sum(map));
  std::printf("jittered partition: worst |coverage sum - 1| = %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
  // Zoomed in, and at a size that does not divide the screen.
  EXPECT_LT(worst_coverage_error(coverage_sum(map, {glm::dvec4(10.01, 7.3, 10.11, 7.4), 50, 50})), 1e-12);
  EXPECT_LT(worst_coverage_error(coverage_sum(map, {std::nullopt, 97, 61})), 1e-12);
  const Image image = rasterize(map, ShadingMode::flat, {}, nullptr);
  EXPECT_LT(max_difference(image, test::reference_raster(map, raster_frame(map, {}))), 1e-12);
}

TEST(Raster, RealMapsEqualTheClippedReference) {
  // Both computations round a few dozen times on coordinates below 2^8:
  // 1e-9 is far above their rounding and far below any wrong area.
  for (const auto& [scene, size] : {std::pair<const char*, const char*>{"cornell-box", "96x96"}, {"bunny", "128x96"}}) {
    const MapData map = test::data_scene_map(scene, size);
    ASSERT_GT(map.regions.size(), 10u);
    for (const RasterView& view : {RasterView{}, RasterView{glm::dvec4(30.2, 20.7, 60.9, 51.1), 64, 64}}) {
      const double diff =
          max_difference(rasterize(map, ShadingMode::flat, view, nullptr), test::reference_raster(map, raster_frame(map, view)));
      std::printf("%s %s: max |raster - clipped reference| = %.3g\n", scene, view.window ? "zoom" : "whole", diff);
      EXPECT_LT(diff, 1e-9) << scene;
    }
    const double worst = worst_coverage_error(coverage_sum(map));
    std::printf("%s: worst |coverage sum - 1| = %.3g\n", scene, worst);
    EXPECT_LT(worst, 1e-12) << scene;
    EXPECT_LT(worst_coverage_error(coverage_sum(map, {glm::dvec4(40.01, 30.02, 40.11, 30.12), 32, 32})), 1e-12);
  }
}

// 10 000 coplanar triangles in two alternating colours, halves of squares
// of 0.5 px starting on half pixels, over a blue background: inside the
// rectangle every pixel is exactly half red, half green, with no blue; on
// its border the blue is the uncovered part. Cairo, filling the same
// triangles one by one with its antialiasing, lets the blue through along
// every shared edge.
TEST(Raster, NoSeamsBetweenTenThousandTriangles) {
  const glm::dvec3 red{1, 0, 0}, green{0, 1, 0}, blue{0, 0, 1};
  const double x0 = 5.5, y0 = 5.5, side = 0.5;
  const int columns = 50, rows = 100;
  const double x1 = x0 + columns * side, y1 = y0 + rows * side;
  const int w = 36, h = 61;
  std::vector<Region> regions{region_of({rect(0, 0, w, h), reversed(rect(x0, y0, x1, y1))}, blue)};
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const glm::dvec2 a{x0 + i * side, y0 + j * side}, b = a + glm::dvec2(side, 0), c = a + glm::dvec2(side),
                       d = a + glm::dvec2(0, side);
      const bool flip = (i + j) % 2 == 1;
      regions.push_back(region_of({{a, b, c}}, flip ? green : red));
      regions.push_back(region_of({{a, c, d}}, flip ? red : green));
    }
  const MapData map = map_of(w, h, regions);
  ASSERT_EQ(map.regions.size(), 10001u);
  const Image image = rasterize(map, ShadingMode::flat, {}, nullptr);
  const auto overlap = [](double a0, double a1, double b0, double b1) {
    return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
  };
  double worst = 0, leak = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double inside = overlap(x, x + 1, x0, x1) * overlap(y, y + 1, y0, y1);
      const glm::dvec3 expected = inside * (red + green) / 2.0 + (1 - inside) * blue;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(image.at(x, y)[c] - expected[c]));
      if (inside == 1) leak = std::max(leak, image.at(x, y).b);
    }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(leak, 1e-12);

  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 0, 0, 1);
  cairo_paint(cr);
  for (std::size_t r = 1; r < map.regions.size(); ++r) {
    const Ring& ring = map.regions[r].rings[0];
    cairo_move_to(cr, ring[0].x, ring[0].y);
    for (std::size_t k = 1; k < ring.size(); ++k) cairo_line_to(cr, ring[k].x, ring[k].y);
    cairo_close_path(cr);
    const glm::dvec3 c = map.regions[r].color;
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_fill(cr);
  }
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  double cairo_leak = 0;
  for (int y = int(std::ceil(y0)); y + 1 <= y1; ++y)
    for (int x = int(std::ceil(x0)); x + 1 <= x1; ++x) {
      const auto pixel = reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * stride)[x];
      cairo_leak = std::max(cairo_leak, (pixel & 0xff) / 255.0);  // blue, in 0x00RRGGBB
    }
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  std::printf("background showing inside the triangles: exact raster %.3g, Cairo %.3g\n", leak, cairo_leak);
  EXPECT_GT(cairo_leak, 1e-3);
}

// The number of pixels in row y that are neither pure `a` nor pure `b`.
int mixed_in_row(const Image& image, int y, const glm::dvec3& a, const glm::dvec3& b) {
  int n = 0;
  for (int x = 0; x < image.width; ++x) {
    const glm::dvec3 p = image.at(x, y);
    // Pure within rounding of sums of values below 2^7.
    n += glm::length(p - a) > 1e-9 && glm::length(p - b) > 1e-9;
  }
  return n;
}

TEST(Raster, EdgesStaySharpWhenZoomed) {
  const glm::dvec3 red{1, 0, 0}, green{0, 1, 0};
  // An axis-aligned edge at x = 40.300037 (off every output pixel line).
  const double e = 40.300037;
  const MapData straight = map_of(100, 100, {region_of({rect(0, 0, e, 100)}, red), region_of({rect(e, 0, 100, 100)}, green)});
  const Image zoomed = rasterize(straight, ShadingMode::flat, {glm::dvec4(40.25, 50, 40.35, 50.1), 100, 100}, nullptr);
  for (int y = 0; y < 100; ++y) {
    ASSERT_EQ(mixed_in_row(zoomed, y, red, green), 1) << y;
    // The edge falls at output x = (e - 40.25) * 1000 = 50.037.
    EXPECT_NEAR(zoomed.at(50, y).r, 0.037, 1e-9);
    EXPECT_EQ(zoomed.at(49, y), red);
    EXPECT_EQ(zoomed.at(51, y), green);
  }
  // A slanted edge, 0.7 px across per row (so one or two pixels), through (55, 50).
  const Ring left{{0, 0}, {20, 0}, {90, 100}, {0, 100}}, right{{20, 0}, {100, 0}, {100, 100}, {90, 100}};
  const MapData slanted = map_of(100, 100, {region_of({left}, red), region_of({right}, green)});
  const Image x1 = rasterize(slanted, ShadingMode::flat, {}, nullptr);
  const Image x1000 = rasterize(slanted, ShadingMode::flat, {glm::dvec4(54.95, 49.95, 55.05, 50.05), 100, 100}, nullptr);
  int max1 = 0, max1000 = 0;
  double mean1 = 0, mean1000 = 0;
  for (int y = 0; y < 100; ++y) {
    const int a = mixed_in_row(x1, y, red, green), b = mixed_in_row(x1000, y, red, green);
    max1 = std::max(max1, a), max1000 = std::max(max1000, b);
    mean1 += a / 100.0, mean1000 += b / 100.0;
  }
  std::printf("slanted edge, mixed pixels per row: x1 mean %.2f max %d, x1000 mean %.2f max %d\n", mean1, max1,
              mean1000, max1000);
  EXPECT_EQ(max1000, max1);
  EXPECT_NEAR(mean1000, mean1, 0.1);
}

TEST(Raster, BadViewsAreRefused) {
  const MapData map = map_of(4, 3, {region_of({rect(0, 0, 4, 3)}, glm::dvec3(1))});
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {glm::dvec4(1, 1, 1, 2)}, nullptr), std::invalid_argument);
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {glm::dvec4(1, 2, 3, 1)}, nullptr), std::invalid_argument);
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {glm::dvec4(0, 0, INFINITY, 1)}, nullptr), std::invalid_argument);
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {std::nullopt, -1, 3}, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace faisceau
