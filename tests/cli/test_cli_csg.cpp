// CSG objects on the command line: the data part maps, checks valid, and
// its exact flat raster (of the tessellation) agrees with `raytrace --spp 16
// --shading flat` (of the true primitives) everywhere but within a pixel of
// an outline, where a coarse tessellation does not; `visible` counts the
// boolean's faces; bad CSG exits with 2 naming its JSON pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "render/image.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;

std::string part() { return test::data_path("scenes/csg-part.json"); }

// The data part with `"segments": n`, in a scratch folder.
std::string part_with_segments(const std::string& dir, int n) {
  std::string text = test::read_file(part());
  const std::string key = R"("backfaces": "culled",)";
  text.replace(text.find(key), key.size(), key + " \"segments\": " + std::to_string(n) + ",");
  const std::string path = dir + "/part" + std::to_string(n) + ".json";
  test::write_file(path, text);
  return path;
}

struct Agreement {
  double rmse = 0;
  long differing = 0;          // pixels differing by more than 1e-6 in some channel
  long differing_uniform = 0;  // ... whose 3x3 neighbourhood in the exact raster is one colour
};

// The exact flat raster against the ray tracer's, at 320 x 240.
Agreement flat_agreement(const std::string& scene, const std::string& dir) {
  const auto exact = run_faisceau("render '" + scene + "' --shading flat --size 320x240 -q -o " + dir + "/exact.pfm");
  EXPECT_EQ(exact.exit_code, 0) << exact.err;
  const auto traced = run_faisceau("raytrace '" + scene + "' --spp 16 --shading flat --size 320x240 -q -o " + dir +
                                   "/traced.pfm");
  EXPECT_EQ(traced.exit_code, 0) << traced.err;
  const Image a = read_pfm(test::read_file(dir + "/exact.pfm"), "exact.pfm");
  const Image b = read_pfm(test::read_file(dir + "/traced.pfm"), "traced.pfm");
  Agreement g;
  double sum = 0;
  const auto differs = [](const glm::dvec3& p, const glm::dvec3& q) {
    return std::fabs(p.x - q.x) > 1e-6 || std::fabs(p.y - q.y) > 1e-6 || std::fabs(p.z - q.z) > 1e-6;
  };
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const glm::dvec3 d = a.at(x, y) - b.at(x, y);
      sum += d.x * d.x + d.y * d.y + d.z * d.z;
      if (!differs(a.at(x, y), b.at(x, y))) continue;
      ++g.differing;
      bool uniform = true;
      for (int v = std::max(0, y - 1); v <= std::min(a.height - 1, y + 1); ++v)
        for (int u = std::max(0, x - 1); u <= std::min(a.width - 1, x + 1); ++u)
          uniform = uniform && !differs(a.at(u, v), a.at(x, y));
      if (uniform) ++g.differing_uniform;
    }
  g.rmse = std::sqrt(sum / (3.0 * a.width * a.height));
  return g;
}

TEST(CliCsg, PartMapsChecksValidAndCountsItsFaces) {
  const std::string dir = test::scratch_dir();
  const auto map = run_faisceau("map '" + part() + "' --size 320x240 -q -o " + dir + "/part.json");
  ASSERT_EQ(map.exit_code, 0) << map.err;
  EXPECT_EQ(map.err, "");  // no warning: nothing dropped, nothing crossing after rounding
  const auto check = run_faisceau("check " + dir + "/part.json");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  const auto info = run_faisceau("info '" + part() + "'");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("valid: true"), std::string::npos);
  EXPECT_NE(info.out.find("boundary edges: 4\n"), std::string::npos) << info.out;  // the floor's: the part is closed
  const auto visible = run_faisceau("visible '" + part() + "' -q -o " + dir + "/v.csv");
  ASSERT_EQ(visible.exit_code, 0) << visible.err;
  const auto rows = test::lines_of(test::read_file(dir + "/v.csv"));
  const std::size_t at = info.out.find("polygons: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(rows.size(), 1 + std::stoul(info.out.substr(at + 10)));  // the header, one row per source face
}

TEST(CliCsg, FlatRasterAgreesWithTheTrueSurfacesButNearOutlines) {
  const std::string dir = test::scratch_dir();
  const Agreement fine = flat_agreement(part(), dir);
  // At 64 segments the tessellation is within 0.1 px of the true surfaces
  // here: they differ only in pixels an outline crosses or touches.
  EXPECT_EQ(fine.differing_uniform, 0);
  EXPECT_GT(fine.differing, 200);  // the outlines' pixels, with sampling noise
  EXPECT_LT(fine.rmse, 0.004);
  std::printf("64 segments: RMSE %.5f, %ld pixels differ, %ld of them away from the exact raster's outlines\n",
              fine.rmse, fine.differing, fine.differing_uniform);
  // At 6 the polygonal outlines are pixels away from the circles.
  const Agreement coarse = flat_agreement(part_with_segments(dir, 6), dir);
  EXPECT_GT(coarse.differing_uniform, 20);
  EXPECT_GT(coarse.rmse, 1.5 * fine.rmse);
  std::printf("6 segments: RMSE %.5f, %ld pixels differ, %ld away from outlines\n", coarse.rmse, coarse.differing,
              coarse.differing_uniform);
}

TEST(CliCsg, BadCsgExitsWithTwoNamingItsPointer) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  const std::string head =
      R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 32, "height": 24},
          "materials": {"m": {"color": [0.5, 0.5, 0.5]}}, "objects": [{"name": "o", "material": "m", )";
  const std::string sphere = R"({"sphere": {"center": [0, 0, 0], "radius": 1}})";
  std::string deep = sphere;
  std::string deepest = "#/objects/0/csg";  // the 17th operation: one too deep
  for (int k = 0; k < 17; ++k) deep = R"({"op": "union", "of": [)" + deep + "]}";
  for (int k = 0; k < 16; ++k) deepest += "/of/0";
  const struct {
    std::string fields, pointer;
  } cases[] = {
      {R"("csg": {"op": "union", "of": []})", "#/objects/0/csg/of:"},
      {R"("csg": {"op": "merge", "of": [)" + sphere + "]}", "#/objects/0/csg/op:"},
      {R"("csg": {"op": "union", "of": [{"pyramid": {}}]})", "#/objects/0/csg/of/0:"},
      {R"("csg": {"cylinder": {"a": [0, 0, 0], "b": [0, 1, 0], "radius": -2}})", "#/objects/0/csg/cylinder/radius:"},
      {R"("csg": {"box": {"min": [0, 0, 0], "max": [1, -1, 1]}})", "#/objects/0/csg/box/max:"},
      {R"("csg": {"op": "difference", "of": [)" + sphere + R"(, {"polyhedron": {"mesh": "open.obj"}}]})",
       "#/objects/0/csg/of/1/polyhedron/mesh:"},
      {R"("csg": )" + deep, deepest + ":"},
      {R"("polygons": [[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], "csg": )" + sphere, "#/objects/0:"},
  };
  for (const auto& c : cases) {
    test::write_file(dir + "/bad.json", head + c.fields + "}]}");
    const auto r = run_faisceau("map " + dir + "/bad.json -o " + dir + "/out.json");
    EXPECT_EQ(r.exit_code, 2) << c.fields << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("faisceau: error: " + dir + "/bad.json", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.pointer), std::string::npos) << r.err;
    EXPECT_EQ(test::lines_of(r.err).size(), 1u) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out.json")) << c.fields;
  }
}

}  // namespace
}  // namespace faisceau
