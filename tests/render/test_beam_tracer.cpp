// The beam tracer (render/beam_tracer.h): the flat image against the exact
// raster on every data scene (RMSE and max bounded, and printed), lit
// against the ray tracer; at max-sub 1 it is a tracer of one ray per pixel
// corner; no sight line is cast twice (keys recorded, counted per thread);
// the image does not depend on the thread count; a speck between pixel
// corners is found, and one seen only in a mirror; a convex occluder's
// shadow is proven hidden (not split to the limit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "gmap/diagnostics.h"
#include "gmap/scene.h"
#include "render/beam_tracer.h"
#include "render/raytracer.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;

struct ImageError {
  double rmse = 0, max = 0;
};

ImageError error_of(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ImageError e;
  double sum = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = std::fabs(a.pixels[i][c] - b.pixels[i][c]);
      sum += d * d;
      e.max = std::max(e.max, d);
    }
  e.rmse = std::sqrt(sum / (3.0 * double(a.pixels.size())));
  return e;
}

// What `faisceau render` (the exact map's box-filtered raster) or
// `faisceau raytrace` writes for a scene.
Image cli_image(const std::string& command, const std::string& scene, const std::string& options) {
  const std::string dir = test::scratch_dir();
  const auto r = test::run_faisceau(command + " '" + scene + "' " + options + " --quiet -o " + dir + "/x.pfm");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return read_pfm(test::read_file(dir + "/x.pfm"), "x.pfm");
}

Scene load(const std::string& path) { return load_scene(path, nullptr); }

BeamTraceResult beamtrace(const Scene& scene, ShadingMode mode, int max_sub, int width, int height, int threads = 2,
                          bool record = false) {
  BeamTraceSettings s;
  s.width = width, s.height = height;
  s.max_sub = max_sub;
  s.threads = threads;
  s.record_rays = record;
  return BeamTracer(scene, mode).render(s);
}

std::vector<std::string> data_scenes() {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(test::data_path("scenes")))
    if (entry.path().extension() == ".json") out.push_back(entry.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(BeamTracer, FlatImageIsCloseToTheExactRasterOnEveryDataScene) {
  const std::vector<std::string> scenes = data_scenes();
  ASSERT_GE(scenes.size(), 7u);
  std::cout << "flat, 200x150: scene, then RMSE / max error against the exact raster at max-sub 1 and 8\n";
  for (const std::string& path : scenes) {
    const Scene scene = load(path);
    if (std::any_of(scene.objects.begin(), scene.objects.end(), [](const Object& o) { return o.csg >= 0; })) {
      // Not beam traced yet: refused, naming the object.
      try {
        BeamTracer tracer(scene, ShadingMode::flat);
        ADD_FAILURE() << path << ": a CSG scene was accepted";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("CSG"), std::string::npos) << e.what();
      }
      continue;
    }
    const Image exact = cli_image("render", path, "--shading flat --size 200x150");
    const BeamTraceResult coarse = beamtrace(scene, ShadingMode::flat, 1, 200, 150);
    const BeamTraceResult fine = beamtrace(scene, ShadingMode::flat, 8, 200, 150);
    const ImageError e1 = error_of(coarse.image, exact), e8 = error_of(fine.image, exact);
    std::cout << "  " << fs::path(path).stem().string() << ": " << e1.rmse << " / " << e1.max << ", " << e8.rmse
              << " / " << e8.max << "\n";
    // Measured 0.0002-0.0023 RMSE and 0.008-0.038 max at max-sub 8 (64
    // jittered rays per pixel: 0.0010-0.0029 and 0.040-0.055); finer
    // windows must help, and no pixel may be a whole colour off.
    EXPECT_LT(e8.rmse, 0.004) << path;
    EXPECT_LT(e8.max, 0.08) << path;
    EXPECT_LT(e8.rmse, e1.rmse / 3) << path;
    // Rays where edges are: measured 0.9-8.8 a pixel (the bunny's 3.7k
    // triangles are a few pixels each at this size), under a quarter of 64.
    EXPECT_GT(fine.stats.uniform, 0u);
    EXPECT_LT(double(fine.stats.corner_rays + fine.stats.centre_rays), 16.0 * 200 * 150) << path;
  }
}

TEST(BeamTracer, LitImageIsCloseToTheRayTracer) {
  // Lit, the reference is the ray tracer with many rays (the exact raster
  // shades once per region part); glass is left out: the map follows
  // Heckbert's approximation of refraction, the tracers Snell's law.
  for (const char* name : {"cornell-box", "cornell-mirror", "bunny", "polyhedra"}) {
    const std::string path = test::data_path(std::string("scenes/") + name + ".json");
    const Image reference = cli_image("raytrace", path, "--spp 256 --size 160x120");
    const BeamTraceResult traced = beamtrace(load(path), ShadingMode::lit, 8, 160, 120);
    const ImageError e = error_of(traced.image, reference);
    std::cout << "lit, 160x120, max-sub 8 against raytrace --spp 256: " << name << ": RMSE " << e.rmse << ", max "
              << e.max << "\n";
    // Uniform windows take their corners' mean: a highlight peaking inside
    // a pixel (the Cornell lamp, 9 units from the light) is underestimated.
    EXPECT_LT(e.rmse, 0.006) << name;
    EXPECT_LT(e.max, 0.25) << name;
    EXPECT_GT(traced.stats.shadow_beams, 0u) << name;
  }
}

TEST(BeamTracer, AtMaxSubOneItIsATracerOfPixelCorners) {
  const Scene scene = load(test::data_path("scenes/polyhedra.json"));
  const int W = 64, H = 48;
  const BeamTraceResult r = beamtrace(scene, ShadingMode::flat, 1, W, H);
  // The reference: one ray per pixel corner and per pixel centre.
  const RayTracer tracer(scene, ShadingMode::flat);
  RayTracer::Caster caster(tracer, true, 16);
  std::vector<PathVertex> path;
  std::vector<glm::dvec3> corner((W + 1) * (H + 1));
  std::vector<int> face((W + 1) * (H + 1));
  for (int y = 0; y <= H; ++y)
    for (int x = 0; x <= W; ++x) {
      corner[y * (W + 1) + x] = caster.sample(W, H, {x, y}, 0, &path);
      face[y * (W + 1) + x] = path.front().face;
    }
  int four = 0, five = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int k[4] = {y * (W + 1) + x, y * (W + 1) + x + 1, (y + 1) * (W + 1) + x + 1, (y + 1) * (W + 1) + x};
      const glm::dvec3 sum = corner[k[0]] + corner[k[1]] + corner[k[2]] + corner[k[3]];
      const glm::dvec3 mean = sum / 4.0;
      const glm::dvec3 limit = sum / 8.0 + caster.sample(W, H, {x + 0.5, y + 0.5}, 0, nullptr) / 2.0;
      const glm::dvec3 got = r.image.at(x, y);
      const bool is_mean = glm::length(got - mean) < 1e-12, is_limit = glm::length(got - limit) < 1e-12;
      EXPECT_TRUE(is_mean || is_limit) << "pixel " << x << "," << y;
      const bool corners_differ = face[k[1]] != face[k[0]] || face[k[2]] != face[k[0]] || face[k[3]] != face[k[0]];
      if (corners_differ) {
        EXPECT_TRUE(is_limit) << "pixel " << x << "," << y;
      }
      four += is_mean && !is_limit;
      five += is_limit && !is_mean;
    }
  // A window found uniform has its centre ray agree with its corners (the
  // beam proves every sight line sees the same face); split ones exist.
  EXPECT_EQ(four, 0);
  EXPECT_GT(five, 0);
  EXPECT_GE(r.stats.limit, std::uint64_t(five));
  EXPECT_LE(r.stats.limit, std::uint64_t(W * H - four));
  // A ray per lattice point at most, and a centre ray per pixel at the limit.
  EXPECT_LE(r.stats.corner_rays, std::uint64_t((W + 1) * (H + 1)));
  EXPECT_EQ(r.stats.centre_rays, r.stats.limit);
}

TEST(BeamTracer, NoSightLineIsCastTwice) {
  // Lit, with mirrors and shadows, on three threads.
  const Scene scene = load(test::data_path("scenes/cornell-mirror.json"));
  const int W = 96, H = 80, sub = 8;
  const BeamTraceResult r = beamtrace(scene, ShadingMode::lit, sub, W, H, 3, true);
  const std::set<std::uint64_t> unique(r.cast.begin(), r.cast.end());
  EXPECT_EQ(unique.size(), r.cast.size());
  std::uint64_t per_thread = 0;
  ASSERT_EQ(r.stats.rays_per_thread.size(), 3u);
  for (const std::uint64_t n : r.stats.rays_per_thread) {
    EXPECT_GT(n, 0u);
    per_thread += n;
  }
  EXPECT_EQ(per_thread, r.cast.size());
  EXPECT_EQ(per_thread, r.stats.corner_rays + r.stats.centre_rays);
  // Every key is a lattice point, or the centre of a limit window.
  const std::uint64_t columns = W * sub + 1, points = columns * (H * sub + 1);
  for (const std::uint64_t key : r.cast) EXPECT_LT(key & ~(std::uint64_t(1) << 63), points);
  // Shared: far fewer corner rays than the four each window asks for.
  EXPECT_LT(double(r.stats.corner_rays), 0.5 * 4.0 * double(r.stats.windows));
}

TEST(BeamTracer, TheImageDoesNotDependOnTheThreadCount) {
  for (const char* name : {"cornell-mirror", "bunny"}) {
    const Scene scene = load(test::data_path(std::string("scenes/") + name + ".json"));
    const BeamTraceResult one = beamtrace(scene, ShadingMode::lit, 4, 72, 56, 1);
    for (const int threads : {2, 5}) {
      const BeamTraceResult more = beamtrace(scene, ShadingMode::lit, 4, 72, 56, threads);
      EXPECT_TRUE(one.image.pixels == more.image.pixels) << name << " on " << threads << " threads";
      EXPECT_EQ(one.stats.corner_rays + one.stats.centre_rays, more.stats.corner_rays + more.stats.centre_rays);
      EXPECT_EQ(one.stats.uniform, more.stats.uniform);
    }
  }
}

TEST(BeamTracer, SphericalLightsGoToRaysTheSameOnAnyThreadCount) {
  // The Cornell box's lamp as a sphere of radius 30: its penumbra is
  // sampled by the caster (16 rays a point), seeded by each ray's lattice
  // point, so the image does not depend on which thread casts what.
  Scene scene = load(test::data_path("scenes/cornell-box.json"));
  ASSERT_EQ(scene.lights.size(), 1u);
  scene.lights[0].radius = 30;
  const BeamTraceResult one = beamtrace(scene, ShadingMode::lit, 4, 64, 64, 1);
  const BeamTraceResult three = beamtrace(scene, ShadingMode::lit, 4, 64, 64, 3);
  EXPECT_TRUE(one.image.pixels == three.image.pixels);
  RaytraceSettings many;
  many.width = many.height = 64;
  many.spp = 256;
  const Image reference = RayTracer(scene, ShadingMode::lit).render(many).image;
  const ImageError e = error_of(one.image, reference);
  EXPECT_LT(e.rmse, 0.01);
  // Windows the sphere lights are not proven uniform: more go to the limit
  // than with the point light.
  scene.lights[0].radius = 0;
  EXPECT_GT(one.stats.limit, beamtrace(scene, ShadingMode::lit, 4, 64, 64, 1).stats.limit);
}

std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// An orthographic camera over [-4, 4]^2 at n x n pixels (n = 8: pixel
// (i, j) is x in [i - 4, i - 3], y in [3 - j, 4 - j]), looking down -z.
std::string ortho_scene(const std::string& objects, const std::string& lights = "[]", int n = 8) {
  return "{\"camera\": {\"eye\": [0, 0, 10], \"look_at\": [0, 0, 0], \"projection\": \"orthographic\", "
         "\"view_height\": 8, \"width\": " + std::to_string(n) + ", \"height\": " + std::to_string(n) +
         "}, \"lights\": " + lights +
         ", \"materials\": {\"white\": {\"color\": [1, 1, 1]}, \"red\": {\"color\": [1, 0, 0]}}, \"objects\": [" +
         objects + "]}";
}

TEST(BeamTracer, FindsASpeckBetweenPixelCorners) {
  // A red triangle of 0.08 px², inside pixel (5, 2) and off its centre,
  // above a white floor: no corner ray of that pixel meets it.
  const double x = 1.2, y = 1.3;  // pixel (5, 2) is x in [1, 2], y in [1, 2]
  const std::string speck = "{\"name\": \"speck\", \"material\": \"red\", \"polygons\": [[[" + num(x) + ", " + num(y) +
                            ", 1], [" + num(x + 0.4) + ", " + num(y) + ", 1], [" + num(x) + ", " + num(y + 0.4) +
                            ", 1]]]}";
  const std::string floor =
      "{\"name\": \"floor\", \"material\": \"white\", \"polygons\": [[[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]]]}";
  const Scene scene = load_scene_text(ortho_scene(floor + ", " + speck), "speck.json", ".", nullptr);
  const BeamTraceResult r = beamtrace(scene, ShadingMode::flat, 16, 0, 0, 1);
  // Green and blue lose the speck's share: 0.08 of the pixel.
  EXPECT_NEAR(r.image.at(5, 2).g, 1 - 0.08, 0.01);
  EXPECT_EQ(r.image.at(5, 2).r, 1.0);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      if (i != 5 || j != 2) EXPECT_EQ(r.image.at(i, j), glm::dvec3(1)) << i << "," << j;
  // Only that pixel was split: 63 pixels in uniform windows.
  EXPECT_LT(r.stats.limit, 16u * 16u);
}

TEST(BeamTracer, FindsASpeckSeenOnlyInAMirror) {
  // Looking down at a black mirror floor; above the camera (out of its
  // direct view) a white ceiling and, 2 units below it, the red speck of
  // FindsASpeckBetweenPixelCorners. No lights: the mirror shows the
  // ambient 0.15 of what it reflects.
  const double x = 1.2, y = 1.3;
  const std::string speck = "{\"name\": \"speck\", \"material\": \"red\", \"polygons\": [[[" + num(x) + ", " +
                            num(y) + ", 12], [" + num(x + 0.4) + ", " + num(y) + ", 12], [" + num(x) + ", " +
                            num(y + 0.4) + ", 12]]]}";
  const std::string mirror =
      "{\"name\": \"mirror\", \"material\": \"mirror\", \"polygons\": [[[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]]]}";
  const std::string ceiling =
      "{\"name\": \"ceiling\", \"material\": \"white\", \"polygons\": [[[-5, -5, 14], [5, -5, 14], [5, 5, 14], [-5, 5, 14]]]}";
  std::string text = ortho_scene(mirror + ", " + ceiling + ", " + speck);
  text.replace(text.find("\"materials\": {"), 14,
               "\"materials\": {\"mirror\": {\"color\": [0, 0, 0], \"reflect\": 1}, ");
  const Scene scene = load_scene_text(text, "mirror.json", ".", nullptr);
  const BeamTraceResult r = beamtrace(scene, ShadingMode::lit, 16, 0, 0, 1);
  EXPECT_NEAR(r.image.at(5, 2).g, 0.15 * (1 - 0.08), 0.15 * 0.01);
  EXPECT_NEAR(r.image.at(5, 2).r, 0.15, 1e-12);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      if (i != 5 || j != 2) EXPECT_EQ(r.image.at(i, j), glm::dvec3(0.15)) << i << "," << j;
  EXPECT_LT(r.stats.limit, 16u * 16u);
}

TEST(BeamTracer, AConvexOccludersShadowIsProvenHidden) {
  // A big square 2 units above the floor under a light 6 units above it:
  // its shadow covers the middle of the floor; the windows inside it are
  // proven hidden whole instead of being split to the limit.
  const std::string floor =
      "{\"name\": \"floor\", \"material\": \"white\", \"polygons\": [[[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]]]}";
  const std::string square =
      "{\"name\": \"square\", \"material\": \"red\", \"polygons\": [[[-1, -1, 2], [1, -1, 2], [1, 1, 2], [-1, 1, 2]]]}";
  const std::string light = "[{\"type\": \"point\", \"position\": [0.3, 0.2, 6], \"color\": [1, 1, 1], \"intensity\": 1}]";
  const Scene scene = load_scene_text(ortho_scene(floor + ", " + square, light, 64), "shadow.json", ".", nullptr);
  const BeamTraceResult r = beamtrace(scene, ShadingMode::lit, 8, 0, 0, 2);
  // On the floor the shadow is the square scaled by 1.5 about the light's
  // foot: x in [-1.65, 1.35], y in [-1.6, 1.4]; the square hides [-1, 1]^2.
  const glm::dvec3 shadowed = glm::dvec3(0.15);  // ambient only
  EXPECT_LT(glm::length(r.image.at(20, 32) - shadowed), 1e-12);  // x in [-1.5, -1.375]: shadowed, not behind the square
  // Edges only are split: the limit windows are a small share of the 64 x 64 x 64 sub-pixels.
  EXPECT_LT(double(r.stats.limit), 0.03 * 64 * 64 * 64);
  RaytraceSettings many;
  many.spp = 256;
  const Image reference = RayTracer(scene, ShadingMode::lit).render(many).image;
  EXPECT_LT(error_of(r.image, reference).rmse, 0.004);
}

TEST(BeamTracer, RefusesABadMaxSub) {
  const Scene scene = load(test::data_path("scenes/cornell-box.json"));
  const BeamTracer tracer(scene, ShadingMode::flat);
  for (const int bad : {0, 3, 6, 32, -8}) {
    BeamTraceSettings s;
    s.width = 8, s.height = 8, s.max_sub = bad;
    EXPECT_THROW(tracer.render(s), InputError) << bad;
  }
}

}  // namespace
}  // namespace faisceau
