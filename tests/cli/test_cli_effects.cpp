// Two independent computations of the lit picture agree: the exact map's
// raster (shadows and reflections from the map's paths) and the ray
// tracer (shadow rays and reflected rays from Embree, re-checked in
// double), at 16 samples per pixel. They differ only where a pixel holds
// an edge (sampling noise) — never by a whole shadow or reflection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/image.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

void expect_lit_pictures_agree(const std::string& name) {
  const std::string dir = test::scratch_dir();
  const std::string scene = "'" + test::data_path("scenes/" + name + ".json") + "'";
  const auto map = test::run_faisceau("render " + scene + " -o " + dir + "/map.pfm --quiet");
  ASSERT_EQ(map.exit_code, 0) << map.err;
  const auto ray = test::run_faisceau("raytrace " + scene + " --spp 16 -o " + dir + "/ray.pfm --quiet");
  ASSERT_EQ(ray.exit_code, 0) << ray.err;
  const Image a = read_pfm(test::read_file(dir + "/map.pfm"), "map.pfm");
  const Image b = read_pfm(test::read_file(dir + "/ray.pfm"), "ray.pfm");
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  double sum = 0;
  std::size_t off = 0, far_off = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(a.pixels[i][c] - b.pixels[i][c]));
    sum += worst;
    off += worst > 0.05;
    far_off += worst > 0.2;
  }
  const double n = double(a.pixels.size());
  std::printf("%s: mean %.2e, %.3f%% of pixels off by > 0.05, %.3f%% by > 0.2\n", name.c_str(), sum / n,
              100 * off / n, 100 * far_off / n);
  EXPECT_LT(sum / n, 2e-3) << name;
  EXPECT_LT(off / n, 5e-3) << name;
  EXPECT_LT(far_off / n, 1e-3) << name;
}

TEST(CliEffects, CornellBoxShadowsAgreeWithTheRayTracer) { expect_lit_pictures_agree("cornell-box"); }
TEST(CliEffects, MirrorAgreesWithTheRayTracer) { expect_lit_pictures_agree("cornell-mirror"); }
TEST(CliEffects, MirrorInAMirrorAgreesWithTheRayTracer) { expect_lit_pictures_agree("facing-mirrors"); }

}  // namespace
}  // namespace faisceau
