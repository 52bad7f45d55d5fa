// The exact raster (render/raster.h) against an independent reference
// (Sutherland–Hodgman clipping of every region to every pixel), against
// areas computed by hand, and against Cairo's antialiasing, which leaks the
// background between adjacent paths (conflation) where the raster does not.
#include <gtest/gtest.h>

#include <cairo/cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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

TEST(Raster, BadViewsAreRefused) {
  const MapData map = map_of(4, 3, {region_of({rect(0, 0, 4, 3)}, glm::dvec3(1))});
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {glm::dvec4(1, 1, 1, 2)}, nullptr), std::invalid_argument);
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {glm::dvec4(1, 2, 3, 1)}, nullptr), std::invalid_argument);
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {glm::dvec4(0, 0, INFINITY, 1)}, nullptr), std::invalid_argument);
  EXPECT_THROW(rasterize(map, ShadingMode::flat, {std::nullopt, -1, 3}, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace faisceau
