// Scale invariance (issue 13, item 4): a scene and the same scene scaled by
// a power of two, camera and lights included, have the same map, from
// 1e-150 to 1e150 (the loader brings far scenes to unit scale exactly);
// beyond the documented limit of 1e150 the scene is refused, naming the
// coordinate.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace faisceau {
namespace {

using json = nlohmann::json;
using test::run_faisceau;

json scaled_scene(const json& scene, int exponent) {
  json s = scene;
  const auto scale = [&](json& v) {
    for (auto& x : v) x = std::ldexp(x.get<double>(), exponent);
  };
  scale(s["camera"]["eye"]);
  scale(s["camera"]["look_at"]);
  if (s["camera"].contains("near")) s["camera"]["near"] = std::ldexp(s["camera"]["near"].get<double>(), exponent);
  for (auto& l : s["lights"]) scale(l["position"]);
  for (auto& o : s["objects"])
    for (auto& polygon : o["polygons"])
      for (auto& vertex : polygon) scale(vertex);
  return s;
}

json map_of(const std::string& dir, const json& scene, const std::string& name) {
  test::write_file(dir + "/" + name + ".json", scene.dump());
  const auto r = run_faisceau("map " + dir + "/" + name + ".json -o " + dir + "/" + name + "-map.json --quiet");
  EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
  EXPECT_EQ(r.err, "") << name;
  return json::parse(test::read_file(dir + "/" + name + "-map.json"));
}

TEST(CliScale, MapsAreTheSameAtEveryScale) {
  const std::string dir = test::scratch_dir();
  const json cornell = json::parse(test::read_file(test::data_path("scenes/cornell-box.json")));
  const json base = map_of(dir, cornell, "base");
  ASSERT_GT(base["regions"].size(), 10u);
  // The box is 800 wide: times 2^488 it reaches 6.4e149, times 2^-498
  // 1e-147; 2^120 and 2^-120 are scaled on loading too, 2^60 and 2^-60 not.
  for (const int e : {488, 120, 60, -60, -120, -498}) {
    const json m = map_of(dir, scaled_scene(cornell, e), "scaled" + std::to_string(e));
    EXPECT_EQ(m["regions"], base["regions"]) << "2^" << e;
    EXPECT_EQ(m["edges"], base["edges"]) << "2^" << e;
    // The shading data in the file's own units: the light scaled as given.
    EXPECT_EQ(m["shading"]["lights"][0]["position"][0].get<double>(),
              std::ldexp(base["shading"]["lights"][0]["position"][0].get<double>(), e))
        << "2^" << e;
  }
}

TEST(CliScale, CoordinatesBeyondTheLimitAreRefusedByName) {
  const std::string dir = test::scratch_dir();
  json cornell = json::parse(test::read_file(test::data_path("scenes/cornell-box.json")));
  json far = cornell;
  far["objects"][2]["polygons"][0][1][2] = 1.5e150;
  test::write_file(dir + "/far.json", far.dump());
  const auto r = run_faisceau("map " + dir + "/far.json -o " + dir + "/m.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "faisceau: error: " + dir + "/far.json#/objects/2/polygons/0/1/2: beyond the coordinate limit of "
                                          "1e150 (after the object's transform)\n");
  // Through a transform, and on the camera, the same.
  json moved = cornell;
  moved["objects"][0]["transform"] = {{"scale", 1e148}};
  test::write_file(dir + "/moved.json", moved.dump());
  const auto t = run_faisceau("map " + dir + "/moved.json -o " + dir + "/m.json");
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("moved.json#/objects/0/polygons/0/"), std::string::npos) << t.err;
  json eye = cornell;
  eye["camera"]["eye"][0] = -1e300;
  test::write_file(dir + "/eye.json", eye.dump());
  const auto c = run_faisceau("info " + dir + "/eye.json");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.err, "faisceau: error: " + dir + "/eye.json#/camera/eye/0: beyond the coordinate limit of 1e150\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.json"));
}

}  // namespace
}  // namespace faisceau
