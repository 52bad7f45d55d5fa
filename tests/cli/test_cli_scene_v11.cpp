// The v1.1 scene features on the command line: named cameras and the
// camera options on every command that reads a scene, OBJ materials in
// every renderer, spherical lights in `raytrace`, and the common options
// --max-depth, --no-shadows and --threads where the contract lists them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "gmap/parallel.h"
#include "render/image.h"
#include "render/shading.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;
namespace fs = std::filesystem;

std::string quoted(const std::string& path) { return "'" + path + "'"; }

// A red triangle facing +z at the origin. "camera" looks away from it;
// "front" (same size) looks at it, "top" is 24x12.
const std::string kCamerasScene = R"({
  "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 10], "fov_y_deg": 40, "width": 40, "height": 30},
  "cameras": {
    "front": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 40, "height": 30},
    "top": {"eye": [0, 4, 3], "look_at": [0, 0, 0], "fov_y_deg": 30, "width": 24, "height": 12}},
  "materials": {"red": {"color": [1, 0, 0]}},
  "objects": [{"name": "tri", "material": "red", "polygons": [[[-0.5, -0.4, 0], [0.5, -0.4, 0], [0, 0.5, 0]]]}]})";

std::string cameras_scene(const std::string& dir) {
  test::write_file(dir + "/cams.json", kCamerasScene);
  return quoted(dir + "/cams.json");
}

// The area `visible` reports for source face 0.
double visible_area(const std::string& args) {
  const auto r = run_faisceau("visible " + args + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto lines = test::lines_of(r.out);
  if (lines.size() != 2) {
    ADD_FAILURE() << r.out;
    return -1;
  }
  return std::stod(lines[1].substr(lines[1].rfind(',') + 1));
}

void expect_usage_error(const test::RunResult& r, const std::string& where, const std::string& what = "") {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto l = test::lines_of(r.err);
  ASSERT_EQ(l.size(), 1u) << r.err;
  EXPECT_EQ(l[0].rfind("faisceau: error: " + where + ": ", 0), 0u) << l[0];
  EXPECT_NE(l[0].find(what), std::string::npos) << l[0];
}

TEST(CliCameras, CameraPicksANamedCameraOnEveryCommand) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cameras_scene(dir);
  EXPECT_EQ(visible_area(scene), 0);  // "camera" looks away
  const double front = visible_area(scene + " --camera front");
  EXPECT_GT(front, 10);
  EXPECT_GT(visible_area(scene + " --camera=top"), 1);

  const auto info = run_faisceau("info " + scene + " --camera top");
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("cameras: 2\n"), std::string::npos) << info.out;

  ASSERT_EQ(run_faisceau("map " + scene + " --camera top --quiet -o " + dir + "/m.json").exit_code, 0);
  const nlohmann::json map = nlohmann::json::parse(test::read_file(dir + "/m.json"));
  EXPECT_EQ(map["width"], 24);  // the named camera's size
  EXPECT_EQ(map["height"], 12);
  EXPECT_EQ(map["regions"].size(), 2u);  // the triangle and the background

  for (const std::string& command : {"render " + scene + " --shading flat", "raytrace " + scene + " --spp 16 --shading flat"}) {
    ASSERT_EQ(run_faisceau(command + " --camera front --quiet -o " + dir + "/f.pfm").exit_code, 0) << command;
    const Image image = read_pfm(test::read_file(dir + "/f.pfm"), "f.pfm");
    ASSERT_EQ(image.width, 40);
    double red = 0;
    for (const auto& p : image.pixels) red += p.x;
    EXPECT_NEAR(red, front, 0.1 * front) << command;  // flat red: the pixels sum to the visible area
  }
  const auto bench = run_faisceau("bench-error " + scene + " --camera top --spp 1 --kernel exact --quiet");
  EXPECT_EQ(bench.exit_code, 0) << bench.err;
  EXPECT_NE(bench.out.find("24x12"), std::string::npos) << bench.out;
}

TEST(CliCameras, UnknownCameraIsAUsageErrorListingTheNames) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cameras_scene(dir);
  for (const std::string& command : {"info " + scene, "visible " + scene, "map " + scene + " -o " + dir + "/o.json",
                                    "render " + scene + " -o " + dir + "/o.svg",
                                    "raytrace " + scene + " --spp 1 -o " + dir + "/o.png",
                                    "bench-error " + scene + " --spp 1"}) {
    expect_usage_error(run_faisceau(command + " --camera side"), "--camera", "(its cameras: front, top)");
  }
  for (const char* out : {"o.json", "o.svg", "o.png"}) EXPECT_FALSE(fs::exists(dir + "/" + out)) << out;
  expect_usage_error(run_faisceau("visible " + scene + " --camera ''"), "--camera");
}

TEST(CliCameras, EyeLookAtUpAndFovReplaceTheCamerasFields) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cameras_scene(dir);
  const auto csv = [&](const std::string& args) { return run_faisceau("visible " + scene + " --quiet " + args).out; };
  // "camera" turned toward the triangle is "front".
  EXPECT_EQ(csv("--look-at 0,0,0"), csv("--camera front"));
  EXPECT_EQ(csv("--camera top --eye 0,0,5 --up 0,1,0 --fov 40 --size 40x30"), csv("--camera front"));
  // The triangle faces the camera: its screen area goes as 1 / tan(fov/2)^2.
  const double wide = visible_area(scene + " --camera front");
  const double narrow = visible_area(scene + " --camera front --fov 20");
  const double ratio = std::pow(std::tan(20 * M_PI / 180) / std::tan(10 * M_PI / 180), 2);
  EXPECT_NEAR(narrow / wide, ratio, 1e-9 * ratio);
  // --up turns the picture: a quarter turn of this camera keeps the area.
  EXPECT_NEAR(visible_area(scene + " --camera front --up 1,0,0 --size 30x30"),
              visible_area(scene + " --camera front --size 30x30"), 1e-6);
}

TEST(CliCameras, BadCameraOptionsNameTheOptionAndLeaveNoFile) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cameras_scene(dir);
  const std::string map = "map " + scene + " --quiet -o " + dir + "/m.json ";
  expect_usage_error(run_faisceau(map + "--eye 1,2"), "--eye", "expected X,Y,Z");
  expect_usage_error(run_faisceau(map + "--look-at 1,2,3,4"), "--look-at", "expected X,Y,Z");
  expect_usage_error(run_faisceau(map + "--up a,b,c"), "--up", "expected X,Y,Z");
  expect_usage_error(run_faisceau(map + "--eye 0,0,10"), "--eye", "look_at equals eye");
  expect_usage_error(run_faisceau(map + "--up 0,0,1"), "--up", "parallel");
  expect_usage_error(run_faisceau(map + "--fov 0"), "--fov");
  expect_usage_error(run_faisceau(map + "--fov wide"), "--fov");
  expect_usage_error(run_faisceau(map + "--eye 1e200,0,0"), "--eye", "coordinate limit");
  EXPECT_FALSE(fs::exists(dir + "/m.json"));
}

TEST(CliCameras, AllCamerasWritesOneOutputPerNamedCamera) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cameras_scene(dir);
  ASSERT_EQ(run_faisceau("map " + scene + " --all-cameras --quiet -o " + dir + "/v.json").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir + "/v.json"));
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir + "/v-front.json"))["width"], 40);
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir + "/v-top.json"))["width"], 24);
  for (const std::string& command : {"render " + scene + " --shading flat", "raytrace " + scene + " --spp 1"}) {
    const auto r = run_faisceau(command + " --all-cameras --quiet -o " + dir + "/p.pfm");
    ASSERT_EQ(r.exit_code, 0) << command << r.err;
    EXPECT_EQ(read_pfm(test::read_file(dir + "/p-front.pfm"), "p").height, 30) << command;
    EXPECT_EQ(read_pfm(test::read_file(dir + "/p-top.pfm"), "p").height, 12) << command;
    fs::remove(dir + "/p-front.pfm");
    fs::remove(dir + "/p-top.pfm");
  }
  expect_usage_error(run_faisceau("map " + scene + " --all-cameras --camera top -o " + dir + "/w.json"),
                     "--all-cameras", "contradicts --camera");
  expect_usage_error(run_faisceau("map " + scene + " --all-cameras --fov 20 -o " + dir + "/w.json"),
                     "--all-cameras", "contradicts --fov");
  test::write_file(dir + "/none.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40,
      "width": 4, "height": 4}})");
  expect_usage_error(run_faisceau("map '" + dir + "/none.json' --all-cameras -o " + dir + "/w.json"),
                     "--all-cameras", "has no \"cameras\"");
  // The last camera's image is over --max-pixels: no output is left, not even the first ones'.
  test::write_file(dir + "/big.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40,
      "width": 4, "height": 4}, "cameras": {
      "a": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 8, "height": 8},
      "b": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 100, "height": 100}}})");
  expect_usage_error(
      run_faisceau("raytrace '" + dir + "/big.json' --spp 1 --all-cameras --max-pixels 1000 --quiet -o " + dir + "/b.png"),
      "--size", "over the limit");
  EXPECT_FALSE(fs::exists(dir + "/b-a.png"));
  EXPECT_FALSE(fs::exists(dir + "/b-b.png"));
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find("b-"), std::string::npos) << entry.path();
}

// A 1x1 quad split along its diagonal into two OBJ triangles, red (lower
// right on screen) and green (upper left), seen square-on by an
// orthographic camera; without "obj_materials" both are the object's grey.
std::string obj_scene(const std::string& dir, bool obj_materials) {
  test::write_file(dir + "/quad.obj",
                   "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl red\nf 1 2 3\nusemtl green\nf 1 3 4\n");
  test::write_file(dir + "/quad.mtl", "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n");
  test::write_file(dir + "/quad.json", std::string(R"({
    "camera": {"eye": [0.5, 0.5, 5], "look_at": [0.5, 0.5, 0], "projection": "orthographic", "view_height": 1,
               "width": 8, "height": 8},
    "lights": [{"type": "point", "position": [0.5, 0.5, 3]}],
    "materials": {"grey": {"color": [0.5, 0.5, 0.5]}},
    "objects": [{"name": "quad", "material": "grey", "mesh": "quad.obj", "obj_materials": )") +
                                           (obj_materials ? "true" : "false") + "}]}");
  return quoted(dir + "/quad.json");
}

TEST(CliObjMaterials, EveryRendererShowsTheKdColours) {
  const std::string dir = test::scratch_dir();
  const std::string scene = obj_scene(dir, true);
  ASSERT_EQ(run_faisceau("map " + scene + " --quiet -o " + dir + "/m.json").exit_code, 0);
  const nlohmann::json map = nlohmann::json::parse(test::read_file(dir + "/m.json"));
  int red = 0, green = 0;
  for (const auto& region : map["regions"]) {
    if (region["path"].empty()) continue;
    const int face = region["path"][0]["face"];
    EXPECT_EQ(region["color"], face == 0 ? nlohmann::json({1, 0, 0}) : nlohmann::json({0, 1, 0}));
    (face == 0 ? red : green)++;
  }
  EXPECT_EQ(red, 1);
  EXPECT_EQ(green, 1);
  struct Case {
    std::string command;
    double tolerance;
  };
  for (const Case& c : {Case{"render " + scene + " --shading flat", 1e-6}, Case{"raytrace " + scene + " --spp 4 --shading flat", 0},
                        Case{"render " + scene, -1}, Case{"raytrace " + scene + " --spp 4", -1}}) {
    const auto r = run_faisceau(c.command + " --quiet -o " + dir + "/q.pfm");
    ASSERT_EQ(r.exit_code, 0) << c.command << r.err;
    const Image image = read_pfm(test::read_file(dir + "/q.pfm"), "q.pfm");
    const glm::dvec3 lower_right = image.at(6, 6), upper_left = image.at(1, 1);
    if (c.tolerance >= 0) {  // flat: the Kd colours
      EXPECT_NEAR(glm::length(lower_right - glm::dvec3(1, 0, 0)), 0, c.tolerance) << c.command;
      EXPECT_NEAR(glm::length(upper_left - glm::dvec3(0, 1, 0)), 0, c.tolerance) << c.command;
    } else {  // lit: the Kd colours times the light
      EXPECT_GT(lower_right.x, 0.5) << c.command;
      EXPECT_EQ(lower_right.y, 0) << c.command;
      EXPECT_EQ(upper_left.x, 0) << c.command;
      EXPECT_GT(upper_left.y, 0.5) << c.command;
    }
  }
  // Without the flag: v1, the object's material everywhere.
  const std::string plain = obj_scene(dir, false);
  ASSERT_EQ(run_faisceau("render " + plain + " --shading flat --quiet -o " + dir + "/p.pfm").exit_code, 0);
  const Image image = read_pfm(test::read_file(dir + "/p.pfm"), "p.pfm");
  for (const auto& p : image.pixels) EXPECT_NEAR(glm::length(p - glm::dvec3(0.5)), 0, 1e-6);
}

TEST(CliObjMaterials, AMissingLibraryIsAnErrorNamingTheObjLine) {
  const std::string dir = test::scratch_dir();
  const std::string scene = obj_scene(dir, true);
  fs::remove(dir + "/quad.mtl");
  expect_usage_error(run_faisceau("map " + scene + " --quiet -o " + dir + "/m.json"), dir + "/quad.obj:1",
                     "material library not found");
  EXPECT_FALSE(fs::exists(dir + "/m.json"));
}

// A floor under a light at (0, 2, 0) and a half-plane occluder at y = 1
// over x < 0, culled from the camera above; the camera sees x in [-1, 1].
std::string shadow_scene(const std::string& dir, const std::string& light) {
  test::write_file(dir + "/shadow.json", R"({
    "camera": {"eye": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "projection": "orthographic",
               "view_height": 0.5, "width": 16, "height": 4},
    "lights": [)" + light + R"(],
    "materials": {"white": {"color": [1, 1, 1]}},
    "objects": [
      {"name": "floor", "material": "white", "polygons": [[[-10, 0, -10], [-10, 0, 10], [10, 0, 10], [10, 0, -10]]]},
      {"name": "occluder", "material": "white", "backfaces": "culled",
       "polygons": [[[-10, 1, -10], [0, 1, -10], [0, 1, 10], [-10, 1, 10]]]}]})");
  return quoted(dir + "/shadow.json");
}

TEST(CliSphereLight, RaytraceDrawsThePenumbraAndTheMapUsesTheCentre) {
  const std::string dir = test::scratch_dir();
  const std::string scene =
      shadow_scene(dir, R"({"type": "sphere", "position": [0, 2, 0], "radius": 0.5, "intensity": 1})");
  const auto ray = run_faisceau("raytrace " + scene + " --spp 4 --light-samples 64 -o " + dir + "/r.pfm");
  ASSERT_EQ(ray.exit_code, 0) << ray.err;
  // 16 x 4 pixels, 4 samples each, 64 shadow rays per sample toward the sphere.
  EXPECT_NE(ray.err.find(", 256 primary, 16384 shadow, "), std::string::npos) << ray.err;
  const Image traced = read_pfm(test::read_file(dir + "/r.pfm"), "r.pfm");
  // Pixel 7 (x in [-0.125, 0]) is in the penumbra: partly lit.
  EXPECT_GT(traced.at(7, 1).x, 0.2);
  EXPECT_LT(traced.at(7, 1).x, 0.9);
  // The exact map: a point light at the centre, lit 0 or 1, the shadow edge at x = 0.
  ASSERT_EQ(run_faisceau("render " + scene + " --quiet -o " + dir + "/m.pfm").exit_code, 0);
  const Image mapped = read_pfm(test::read_file(dir + "/m.pfm"), "m.pfm");
  EXPECT_NEAR(mapped.at(7, 1).x, 0.15, 1e-6);
  EXPECT_GT(mapped.at(8, 1).x, 1);
  expect_usage_error(run_faisceau("raytrace " + scene + " --spp 1 --light-samples 0 -o " + dir + "/x.png"),
                     "--light-samples");
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
  test::write_file(dir + "/bad.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40,
      "width": 4, "height": 4}, "lights": [{"type": "sphere", "position": [0, 1, 0], "radius": -1}]})");
  expect_usage_error(run_faisceau("map " + quoted(dir + "/bad.json") + " -o " + dir + "/x.json"),
                     dir + "/bad.json#/lights/0/radius", "must be positive");
  EXPECT_FALSE(fs::exists(dir + "/x.json"));
}

TEST(CliCommonOptions, NoShadowsOnRenderAndRaytrace) {
  const std::string dir = test::scratch_dir();
  const std::string scene = shadow_scene(dir, R"({"type": "point", "position": [0, 2, 0]})");
  for (const std::string& command : {"render " + scene, "raytrace " + scene + " --spp 1"}) {
    ASSERT_EQ(run_faisceau(command + " --quiet -o " + dir + "/s.pfm").exit_code, 0) << command;
    const auto r = run_faisceau(command + " --quiet --no-shadows -o " + dir + "/n.pfm");
    ASSERT_EQ(r.exit_code, 0) << command << r.err;
    const Image shadowed = read_pfm(test::read_file(dir + "/s.pfm"), "s.pfm");
    const Image open = read_pfm(test::read_file(dir + "/n.pfm"), "n.pfm");
    EXPECT_NEAR(shadowed.at(2, 1).x, 0.15, 1e-6) << command;  // under the occluder
    EXPECT_GT(open.at(2, 1).x, 1) << command;                  // unoccluded
    EXPECT_EQ(shadowed.at(12, 1), open.at(12, 1)) << command;  // lit either way
  }
}

// A camera looking at a mirror facing it, which shows a red wall behind the camera.
std::string mirror_scene(const std::string& dir) {
  test::write_file(dir + "/mirror.json", R"({
    "camera": {"eye": [0, 0, 2], "look_at": [0, 0, 0], "fov_y_deg": 30, "width": 8, "height": 8},
    "materials": {"mirror": {"color": [0, 0, 0], "reflect": 1}, "red": {"color": [1, 0, 0]}},
    "objects": [
      {"name": "mirror", "material": "mirror", "polygons": [[[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]]]},
      {"name": "wall", "material": "red", "backfaces": "culled",
       "polygons": [[[-50, -50, 4], [-50, 50, 4], [50, 50, 4], [50, -50, 4]]]}]})");
  return quoted(dir + "/mirror.json");
}

TEST(CliCommonOptions, MaxDepthOnRenderRaytraceAndVisible) {
  const std::string dir = test::scratch_dir();
  const std::string scene = mirror_scene(dir);
  for (const std::string& command : {"render " + scene, "raytrace " + scene + " --spp 1"}) {
    ASSERT_EQ(run_faisceau(command + " --quiet -o " + dir + "/d.pfm").exit_code, 0) << command;
    ASSERT_EQ(run_faisceau(command + " --quiet --max-depth 0 -o " + dir + "/z.pfm").exit_code, 0) << command;
    const Image deep = read_pfm(test::read_file(dir + "/d.pfm"), "d.pfm");
    const Image none = read_pfm(test::read_file(dir + "/z.pfm"), "z.pfm");
    EXPECT_NEAR(deep.at(4, 4).x, kAmbient, 1e-6) << command;  // the wall, in the mirror
    EXPECT_EQ(none.at(4, 4).x, 0) << command;                 // the mirror, not followed: black
  }
  const auto csv = [&](const std::string& args) { return run_faisceau("visible " + scene + " --quiet " + args); };
  const auto plain = csv(""), shallow = csv("--max-depth 0 --no-shadows");
  EXPECT_EQ(shallow.exit_code, 0) << shallow.err;
  EXPECT_EQ(plain.out, shallow.out);  // direct visibility: neither changes it
  expect_usage_error(csv("--max-depth 65"), "--max-depth");
}

TEST(CliCommonOptions, ThreadsDefaultToTheCoresThisProcessMayUse) {
  const std::string dir = test::scratch_dir();
  const std::string scene = cameras_scene(dir);
  ASSERT_EQ(run_faisceau("map " + scene + " --quiet -o " + dir + "/all.json").exit_code, 0);
  const nlohmann::json all = nlohmann::json::parse(test::read_file(dir + "/all.json"));
  EXPECT_EQ(all["stats"]["threads"], available_threads());  // the child has this process's affinity
  const auto one = run_faisceau("map " + scene + " --quiet -o " + dir + "/one.json", "taskset -c 0");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir + "/one.json"))["stats"]["threads"], 1);
  const auto ray = run_faisceau("raytrace " + scene + " --spp 1 -o " + dir + "/r.png", "taskset -c 0");
  ASSERT_EQ(ray.exit_code, 0) << ray.err;
  EXPECT_NE(ray.err.find(" on 1 thread\n"), std::string::npos) << ray.err;
}

}  // namespace
}  // namespace faisceau
