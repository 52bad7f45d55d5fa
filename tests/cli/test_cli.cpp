// The command line against docs/cli.md: exit codes, one-line
// errors naming the place, warnings, and `info` on every data scene.
#include <gtest/gtest.h>

#include <cstdint>
#include <regex>

#include "support/test_support.h"

namespace faisceau {
namespace {

using test::run_faisceau;

const std::string kCamera =
    R"("camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": 48})";
const std::string kWhite = R"("materials": {"white": {"color": [1, 1, 1]}})";
const std::string kTriangle = R"([[0,0,0],[1,0,0],[0,1,0]])";

std::string write_scene(const std::string& dir, const std::string& json) {
  test::write_file(dir + "/s.json", json);
  return dir + "/s.json";
}

std::string scene_json(const std::string& objects, const std::string& camera = kCamera) {
  return "{" + camera + ", " + kWhite + ", \"objects\": [" + objects + "]}";
}

std::string triangle_object(const std::string& name = "a") {
  return R"({"name": ")" + name + R"(", "material": "white", "polygons": [)" + kTriangle + "]}";
}


// One error line "faisceau: error: <where>: <what>", where containing `where`.
void expect_input_error(const test::RunResult& r, const std::string& where, const std::string& what = "") {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto l = test::lines_of(r.err);
  ASSERT_EQ(l.size(), 1u) << r.err;
  EXPECT_EQ(l[0].rfind("faisceau: error: ", 0), 0u) << l[0];
  EXPECT_NE(l[0].find(where), std::string::npos) << l[0] << " should name " << where;
  if (!what.empty()) {
    EXPECT_NE(l[0].find(what), std::string::npos) << l[0];
  }
  EXPECT_TRUE(r.out.empty()) << r.out;
}

test::RunResult info_of(const std::string& json) {
  const std::string dir = test::scratch_dir();
  return run_faisceau("info '" + write_scene(dir, json) + "'");
}

TEST(Cli, InfoOnEveryDataSceneIsValid) {
  for (const char* name : {"cornell-box", "bunny", "teapot", "polyhedra"}) {
    const auto r = run_faisceau(std::string("info '") + test::data_path("scenes/") + name + ".json'");
    EXPECT_EQ(r.exit_code, 0) << name << r.err;
    EXPECT_NE(r.out.find("\nvalid: true\n"), std::string::npos) << name << r.out;
    EXPECT_TRUE(r.err.empty()) << name << r.err;
  }
}

TEST(Cli, InfoReportsTheCounts) {
  const auto r = run_faisceau("info '" + test::data_path("scenes/cornell-box.json") + "'");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* line : {"objects: 8\n", "polygons: 16\n", "polygons split (non-planar): 1\n",
                           "faces: 17\n", "non-manifold edges: 0\n", "cells: 0:", "darts: ",
                           "boundary edges: ", "bounding box: [0, 0, 0] - [556, 548.8, 559.2]\n",
                           "load seconds: "})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
}

TEST(Cli, EmptySceneIsValid) {
  const auto r = info_of("{" + kCamera + "}");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("valid: true"), std::string::npos);
}

TEST(Cli, MissingFile) {
  expect_input_error(run_faisceau("info /nonexistent/scene.json"), "/nonexistent/scene.json");
}

TEST(Cli, MalformedJsonNamesLineAndColumn) {
  expect_input_error(info_of("{\n  \"camera\": {,\n}"), "s.json:2:14");
}

TEST(Cli, WrongTypeNamesTheJsonPointer) {
  expect_input_error(info_of(scene_json(R"({"name": "a", "material": "white", "polygons": [[[0,0,0],[1,"x",0],[0,1,0]]]})")),
                     "s.json#/objects/0/polygons/0/1/1", "expected a number");
  expect_input_error(info_of(scene_json(R"({"name": 7, "material": "white", "polygons": []})")),
                     "#/objects/0/name", "expected a string");
  expect_input_error(info_of("{" + kCamera + R"(, "objects": {}})"), "#/objects", "expected an array");
}

TEST(Cli, UnknownMaterial) {
  expect_input_error(info_of(scene_json(R"({"name": "a", "material": "gold", "polygons": []})")),
                     "#/objects/0/material", "gold");
}

TEST(Cli, PolygonWithFewerThanThreeVertices) {
  expect_input_error(info_of(scene_json(R"({"name": "a", "material": "white", "polygons": [[[0,0,0],[1,0,0]]]})")),
                     "#/objects/0/polygons/0");
}

TEST(Cli, OverflowingNumber) {
  expect_input_error(info_of(scene_json(R"({"name": "a", "material": "white", "polygons": [[[0,0,0],[1e999,0,0],[0,1,0]]]})")),
                     "s.json:1:", "overflow");
}

TEST(Cli, MeshFaceIndexOutOfRange) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  const auto r = run_faisceau("info '" + write_scene(dir, scene_json(R"({"name": "a", "material": "white", "mesh": "bad.obj"})")) + "'");
  expect_input_error(r, "bad.obj:4");
}

TEST(Cli, TruncatedBinaryStl) {
  const std::string dir = test::scratch_dir();
  std::string stl(80, '\0');
  const std::uint32_t count = 2;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  stl.append(50 + 20, '\0');  // one triangle and a part of the second
  test::write_file(dir + "/t.stl", stl);
  const auto r = run_faisceau("info '" + write_scene(dir, scene_json(R"({"name": "a", "material": "white", "mesh": "t.stl"})")) + "'");
  expect_input_error(r, "t.stl: byte");
}

TEST(Cli, TruncatedBinaryOff) {
  const std::string dir = test::scratch_dir();
  std::string off = "OFF BINARY\n";
  auto be32 = [&](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) off.push_back(char((v >> s) & 0xff));
  };
  be32(3);  // vertices
  be32(1);  // faces
  be32(0);  // edges
  for (int i = 0; i < 5; ++i) be32(0x3f800000);  // 5 of the 9 floats
  test::write_file(dir + "/t.off", off);
  const auto r = run_faisceau("info '" + write_scene(dir, scene_json(R"({"name": "a", "material": "white", "mesh": "t.off"})")) + "'");
  expect_input_error(r, "t.off: byte");
}

TEST(Cli, DuplicateObjectNames) {
  expect_input_error(info_of(scene_json(triangle_object("a") + "," + triangle_object("a"))),
                     "#/objects/1/name", "duplicate");
}

TEST(Cli, MeshPathThatDoesNotExist) {
  expect_input_error(info_of(scene_json(R"({"name": "a", "material": "white", "mesh": "nowhere.obj"})")),
                     "#/objects/0/mesh", "not found");
}

TEST(Cli, ImpossibleCameras) {
  const std::string base = R"("eye": [0, 0, 5], "width": 64, "height": 48)";
  struct Case {
    std::string camera, where;
  } cases[] = {
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 0, "width": 64, "height": 48)", "#/camera/fov_y_deg"},
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 180, "width": 64, "height": 48)", "#/camera/fov_y_deg"},
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 5], "fov_y_deg": 40, "width": 64, "height": 48)", "#/camera/look_at"},
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 0, 2], "fov_y_deg": 40, "width": 64, "height": 48)", "#/camera/up"},
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 0, "height": 48)", "#/camera/width"},
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": -3)", "#/camera/height"},
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 0], "projection": "orthographic", "view_height": 0, "width": 64, "height": 48)", "#/camera/view_height"},
      {R"("eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": 48, "near": 0)", "#/camera/near"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.camera);
    expect_input_error(info_of("{\"camera\": {" + c.camera + "}}"), c.where);
  }
  (void)base;
}

TEST(Cli, DeeplyNestedJsonIsRefusedWithoutCrashing) {
  expect_input_error(info_of("{\"camera\": " + std::string(100000, '[') + std::string(100000, ']') + "}"),
                     "s.json", "nested");
}

TEST(Cli, DegeneratePolygonAndUnknownFieldAreWarnings) {
  const auto r = info_of("{" + kCamera + ", " + kWhite + R"(, "colour": 1, "objects": [
      {"name": "a", "material": "white", "polygons": [[[0,0,0],[1,0,0],[2,0,0]], [[0,0,0],[1,0,0],[0,1,0]]]}]})");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto l = test::lines_of(r.err);
  ASSERT_EQ(l.size(), 2u) << r.err;
  for (const auto& line : l) EXPECT_EQ(line.rfind("faisceau: warning: ", 0), 0u) << line;
  EXPECT_NE(r.err.find("#/colour"), std::string::npos);
  EXPECT_NE(r.err.find("#/objects/0/polygons/0"), std::string::npos);
  EXPECT_NE(r.out.find("polygons: 2\n"), std::string::npos);
  EXPECT_NE(r.out.find("faces: 1\n"), std::string::npos);
}

TEST(Cli, UsageErrors) {
  expect_input_error(run_faisceau("frobnicate"), "frobnicate", "unknown command");
  expect_input_error(run_faisceau("info --bogus x.json"), "--bogus", "unknown option");
  expect_input_error(run_faisceau("map x.json -o m.json --sise 3x3"), "--sise", "unknown option (did you mean \"--size\"?)");
  expect_input_error(run_faisceau("render x.json -o m.svg -edges"), "-edges", "(did you mean \"--edges\"?)");
  expect_input_error(run_faisceau("info"), "SCENE", "missing");
  const auto help = run_faisceau("info --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: faisceau info"), std::string::npos);
  EXPECT_EQ(run_faisceau("--help").exit_code, 0);
}

// A scene where a map is expected says what to do; a colour over 1 is
// probably 0-255 (issue 16, item 6).
TEST(Cli, HintsForCommonMistakes) {
  const std::string scene = test::data_path("scenes/cornell-box.json");
  for (const char* command : {"check ", "inspect "}) {
    const auto r = run_faisceau(command + scene + " -o /tmp/unused-faisceau-page.html");
    const auto l = test::lines_of(r.err);
    EXPECT_EQ(r.exit_code, 2) << command;
    ASSERT_EQ(l.size(), 1u) << r.err;
    EXPECT_EQ(l[0], "faisceau: error: " + scene + ": this is a scene file, not a map: run `faisceau map` on it first");
  }
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/s.json", R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 45,
      "width": 32, "height": 24}, "materials": {"red": {"color": [255, 0, 0]}}, "objects": []})");
  const auto info = run_faisceau("info " + dir + "/s.json");
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(info.err, "faisceau: warning: " + dir + "/s.json#/materials/red/color: colours are 0-1; did you mean [1, 0, 0]?\n");
}

// --version; -h and -q on every command that has --help and --quiet.
TEST(Cli, VersionAndShortOptions) {
  const auto version = run_faisceau("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("faisceau 0.", 0), 0u) << version.out;
  for (const char* command : {"info", "map", "render", "zoom", "visible", "check", "inspect", "raytrace",
                              "bench-error", "generate"}) {
    const auto h = run_faisceau(std::string(command) + " -h");
    EXPECT_EQ(h.exit_code, 0) << command << h.err;
    EXPECT_NE(h.out.find(std::string("usage: faisceau ") + command), std::string::npos) << command << h.out;
  }
  const std::string dir = test::scratch_dir();
  const auto quiet = run_faisceau("visible " + test::data_path("scenes/cornell-box.json") + " -q -o " + dir + "/v.csv");
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  expect_input_error(run_faisceau("check -q x.json"), "-q", "unknown option");  // check has no --quiet
}

}  // namespace
}  // namespace faisceau
