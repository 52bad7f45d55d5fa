// The scene loader's v1.1 fields (docs/scene-format.md): named cameras and
// the command line's camera choice, spherical lights, emitting materials,
// and OBJ materials.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gmap/mesh_io.h"
#include "gmap/scene.h"
#include "support/test_support.h"

namespace faisceau {
namespace {

const std::string kCamera =
    R"("camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": 48})";
const std::string kCameras = R"("cameras": {
    "top": {"eye": [0, 9, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov_y_deg": 30, "width": 20, "height": 10},
    "side": {"eye": [7, 0, 0], "look_at": [0, 0, 0], "projection": "orthographic", "view_height": 4,
             "width": 32, "height": 32}})";

struct Warnings {
  std::vector<std::string> seen;
  WarningSink sink() {
    return [this](const std::string& where, const std::string& what) { seen.push_back(where + ": " + what); };
  }
};

Scene load(const std::string& body, const CameraChoice& choice = {}, Warnings* warnings = nullptr,
           const std::string& dir = ".") {
  Warnings local;
  return load_scene_text("{" + kCamera + (body.empty() ? "" : ", ") + body + "}", "s.json", dir,
                         (warnings ? *warnings : local).sink(), choice);
}

// The InputError `load` throws: "where: what".
std::string load_error(const std::string& body, const CameraChoice& choice = {}, const std::string& dir = ".") {
  try {
    load(body, choice, nullptr, dir);
  } catch (const InputError& e) {
    return e.where() + ": " + e.what();
  }
  return "no error";
}

CameraChoice named(const std::string& name) {
  CameraChoice c;
  c.name = name;
  return c;
}

TEST(SceneCameras, NamedCamerasAreReadAndTheChoicePicksOne) {
  const Scene plain = load(kCameras);
  ASSERT_EQ(plain.cameras.size(), 2u);
  EXPECT_EQ(plain.cameras[0].name, "side");  // by name
  EXPECT_EQ(plain.cameras[1].name, "top");
  EXPECT_TRUE(plain.cameras[0].camera.orthographic);
  EXPECT_EQ(plain.camera.eye, Vec3(0, 0, 5));  // "camera" unless chosen
  EXPECT_EQ(plain.camera.width, 64);

  const Scene top = load(kCameras, named("top"));
  EXPECT_EQ(top.camera.eye, Vec3(0, 9, 0));
  EXPECT_EQ(top.camera.up, Vec3(0, 0, -1));
  EXPECT_EQ(top.camera.fov_y_deg, 30);
  EXPECT_EQ(top.camera.width, 20);
  EXPECT_EQ(top.camera.height, 10);
  EXPECT_TRUE(load(kCameras, named("side")).camera.orthographic);
}

TEST(SceneCameras, UnknownNameNamesTheOptionAndListsTheCameras) {
  const std::string e = load_error(kCameras, named("front"));
  EXPECT_EQ(e.rfind("--camera: ", 0), 0u) << e;
  EXPECT_NE(e.find("\"front\""), std::string::npos) << e;
  EXPECT_NE(e.find("side, top"), std::string::npos) << e;
  const std::string none = load_error("", named("top"));
  EXPECT_EQ(none.rfind("--camera: ", 0), 0u) << none;
  EXPECT_NE(none.find("no \"cameras\""), std::string::npos) << none;
}

TEST(SceneCameras, NamedCamerasAreCheckedLikeTheCamera) {
  EXPECT_NE(load_error(R"("cameras": {"a": {"eye": [0, 0, 1], "look_at": [0, 0, 1], "fov_y_deg": 40,
                          "width": 4, "height": 4}})")
                .find("s.json#/cameras/a/look_at: look_at equals eye"),
            std::string::npos);
  EXPECT_NE(load_error(R"("cameras": {"a": {"eye": [0, 0, 1], "look_at": [0, 0, 0], "fov_y_deg": 40,
                          "width": 0, "height": 4}})")
                .find("s.json#/cameras/a/width"),
            std::string::npos);
  EXPECT_NE(load_error(R"("cameras": [])").find("s.json#/cameras"), std::string::npos);
}

TEST(SceneCameras, CommandLineFieldsReplaceTheChosenCamerasFields) {
  CameraChoice c = named("top");
  c.eye = Vec3(1, 8, 0);
  c.fov_y_deg = 55;
  const Scene s = load(kCameras, c);
  EXPECT_EQ(s.camera.eye, Vec3(1, 8, 0));
  EXPECT_EQ(s.camera.look_at, Vec3(0, 0, 0));  // kept
  EXPECT_EQ(s.camera.fov_y_deg, 55);
  EXPECT_EQ(s.camera.width, 20);

  CameraChoice d;
  d.look_at = Vec3(0, 1, 0);
  d.up = Vec3(1, 0, 0);
  const Scene t = load("", d);
  EXPECT_EQ(t.camera.eye, Vec3(0, 0, 5));
  EXPECT_EQ(t.camera.look_at, Vec3(0, 1, 0));
  EXPECT_EQ(t.camera.up, Vec3(1, 0, 0));
}

TEST(SceneCameras, BadCommandLineFieldsNameTheirOption) {
  CameraChoice same;
  same.look_at = Vec3(0, 0, 5);
  EXPECT_EQ(load_error("", same).rfind("--look-at: look_at equals eye", 0), 0u);
  CameraChoice eye;
  eye.eye = Vec3(0, 0, 0);
  EXPECT_EQ(load_error("", eye).rfind("--eye: look_at equals eye", 0), 0u);
  CameraChoice up;
  up.up = Vec3(0, 0, 2);
  EXPECT_EQ(load_error("", up).rfind("--up: up is parallel", 0), 0u);
  CameraChoice zero;
  zero.up = Vec3(0, 0, 0);
  EXPECT_EQ(load_error("", zero).rfind("--up: up is the zero vector", 0), 0u);
  CameraChoice fov;
  fov.fov_y_deg = 180;
  EXPECT_EQ(load_error("", fov).rfind("--fov: ", 0), 0u);
  CameraChoice ortho = named("side");
  ortho.fov_y_deg = 30;
  EXPECT_NE(load_error(kCameras, ortho).find("--fov: the camera is orthographic"), std::string::npos);
  CameraChoice far;
  far.eye = Vec3(1e151, 0, 0);
  EXPECT_EQ(load_error("", far).rfind("--eye: beyond the coordinate limit", 0), 0u);
}

TEST(SceneCameras, NamedCamerasAreScaledWithTheScene) {
  // A scene at 1e-120 is brought to unit scale by a power of two: every
  // camera with it, the named ones included.
  const std::string tiny = R"("camera": {"eye": [0, 0, 5e-120], "look_at": [0, 0, 0], "fov_y_deg": 40,
      "width": 8, "height": 8, "near": 1e-123},
      "cameras": {"a": {"eye": [3e-120, 0, 0], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 8, "height": 8,
                        "near": 1e-123}})";
  const Scene s = load_scene_text("{" + tiny + "}", "s.json", ".", nullptr);
  ASSERT_NE(s.scale_exponent, 0);
  EXPECT_EQ(s.cameras[0].camera.eye.x, std::ldexp(3e-120, s.scale_exponent));
  EXPECT_EQ(s.cameras[0].camera.near, std::ldexp(1e-123, s.scale_exponent));
  CameraChoice c = named("a");
  c.look_at = Vec3(0, 1e-120, 0);
  const Scene chosen = load_scene_text("{" + tiny + "}", "s.json", ".", nullptr, c);
  EXPECT_EQ(chosen.camera.eye.x, std::ldexp(3e-120, chosen.scale_exponent));
  EXPECT_EQ(chosen.camera.look_at.y, std::ldexp(1e-120, chosen.scale_exponent));
}

TEST(SceneLights, SphereLightsHaveARadius) {
  const Scene s = load(R"("lights": [{"type": "point", "position": [1, 2, 3]},
      {"type": "sphere", "position": [0, 4, 0], "radius": 0.5, "color": [1, 0.5, 0.25], "intensity": 2}])");
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].radius, 0);
  EXPECT_EQ(s.lights[1].position, Vec3(0, 4, 0));
  EXPECT_EQ(s.lights[1].radius, 0.5);
  EXPECT_EQ(s.lights[1].color, Vec3(1, 0.5, 0.25));
  EXPECT_EQ(s.lights[1].intensity, 2);
}

TEST(SceneLights, BadSphereLightsNameTheirPointer) {
  for (const char* radius : {"0", "-1", "\"big\""})
    EXPECT_EQ(load_error(std::string(R"("lights": [{"type": "sphere", "position": [0, 4, 0], "radius": )") + radius +
                         "}]")
                  .rfind("s.json#/lights/0/radius: ", 0),
              0u)
        << radius;
  EXPECT_EQ(load_error(R"("lights": [{"type": "sphere", "position": [0, 4, 0]}])").rfind("s.json#/lights/0", 0), 0u);
  EXPECT_EQ(load_error(R"("lights": [{"type": "area", "position": [0, 4, 0]}])").rfind("s.json#/lights/0/type: ", 0),
            0u);
  // A radius on a point light is an unknown field: a warning.
  Warnings w;
  load(R"("lights": [{"type": "point", "position": [0, 4, 0], "radius": 1}])", {}, &w);
  ASSERT_EQ(w.seen.size(), 1u);
  EXPECT_NE(w.seen[0].find("s.json#/lights/0/radius"), std::string::npos);
}

TEST(SceneLights, SphereRadiusIsScaledWithTheScene) {
  const Scene s = load_scene_text(
      R"({"camera": {"eye": [0, 0, 5e130], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 8, "height": 8,
                     "near": 1e127},
          "lights": [{"type": "sphere", "position": [0, 1e130, 0], "radius": 3e129}]})",
      "s.json", ".", nullptr);
  ASSERT_NE(s.scale_exponent, 0);
  EXPECT_EQ(s.lights[0].radius, std::ldexp(3e129, s.scale_exponent));
}

TEST(SceneMaterials, EmitDefaultsToZeroAndIsKept) {
  const Scene s = load(R"("materials": {"lamp": {"color": [1, 1, 1], "emit": [4, 3.5, 0]},
                                        "wall": {"color": [0.5, 0.5, 0.5]}})");
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "lamp");
  EXPECT_EQ(s.materials[0].emit, Vec3(4, 3.5, 0));
  EXPECT_EQ(s.materials[1].emit, Vec3(0, 0, 0));
  EXPECT_EQ(load_error(R"("materials": {"lamp": {"color": [1, 1, 1], "emit": [1, -1, 0]}})")
                .rfind("s.json#/materials/lamp/emit: ", 0),
            0u);
  EXPECT_EQ(load_error(R"("materials": {"lamp": {"color": [1, 1, 1], "emit": 3}})")
                .rfind("s.json#/materials/lamp/emit", 0),
            0u);
}

// An OBJ of four triangles: one before any usemtl, then red, green, red.
const char* const kObj =
    "mtllib colours.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
    "f 1 2 3\n"
    "usemtl red\nf 2 4 3\n"
    "usemtl green\nf 1 3 2\n"
    "usemtl red\nf 2 3 4\n";
const char* const kMtl =
    "# two materials\nnewmtl red\nKa 0 0 0\nKd 0.9 0.1 0.05\nillum 2\n\nnewmtl green\nKd 0.25\n";

std::string mesh_object(const std::string& extra) {
  return R"("materials": {"white": {"color": [0.8, 0.8, 0.8], "reflect": 0.25}},
            "objects": [{"name": "tris", "material": "white", "mesh": "m.obj")" +
         extra + "}]";
}

TEST(ObjMaterials, FacesTakeTheirUsemtlKd) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/m.obj", kObj);
  test::write_file(dir + "/colours.mtl", kMtl);
  const Scene s = load(mesh_object(R"(, "obj_materials": true)"), {}, nullptr, dir);
  ASSERT_EQ(s.faces.size(), 4u);
  ASSERT_EQ(s.materials.size(), 3u);  // white, then tris/red and tris/green in order of use
  EXPECT_EQ(s.material(s.faces[0]).name, "white");
  EXPECT_EQ(s.material(s.faces[1]).name, "tris/red");
  EXPECT_EQ(s.material(s.faces[1]).color, Vec3(0.9, 0.1, 0.05));
  EXPECT_EQ(s.material(s.faces[1]).reflect, 0.25);  // the rest from the object's material
  EXPECT_EQ(s.material(s.faces[2]).name, "tris/green");
  EXPECT_EQ(s.material(s.faces[2]).color, Vec3(0.25, 0.25, 0.25));  // Kd r: g = b = r
  EXPECT_EQ(s.faces[3].material, s.faces[1].material);
  EXPECT_EQ(s.objects[0].material, 0);

  // Without the flag, v1: every face has the object's material.
  const Scene v1 = load(mesh_object(""), {}, nullptr, dir);
  ASSERT_EQ(v1.materials.size(), 1u);
  for (const Face& f : v1.faces) EXPECT_EQ(f.material, 0);
}

TEST(ObjMaterials, ErrorsNameTheFileAndLine) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/m.obj", kObj);
  const std::string missing = load_error(mesh_object(R"(, "obj_materials": true)"), {}, dir);
  EXPECT_NE(missing.find("m.obj:1: material library not found: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("colours.mtl"), std::string::npos) << missing;

  test::write_file(dir + "/colours.mtl", "newmtl red\nKd 1 0 0\n");
  const std::string unknown = load_error(mesh_object(R"(, "obj_materials": true)"), {}, dir);
  EXPECT_NE(unknown.find("m.obj:9: unknown material \"green\""), std::string::npos) << unknown;

  test::write_file(dir + "/colours.mtl", "newmtl red\nKd 1 -1 0\n");
  const std::string negative = load_error(mesh_object(R"(, "obj_materials": true)"), {}, dir);
  EXPECT_NE(negative.find("colours.mtl:2: "), std::string::npos) << negative;

  test::write_file(dir + "/colours.mtl", "newmtl red\nKd 1 0 0\n");
  test::write_file(dir + "/m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  const std::string no_library = load_error(mesh_object(R"(, "obj_materials": true)"), {}, dir);
  EXPECT_NE(no_library.find("m.obj:4: unknown material \"red\" (the file has no mtllib)"), std::string::npos)
      << no_library;

  EXPECT_NE(load_error(R"("materials": {"white": {"color": [1, 1, 1]}}, "objects": [{"name": "a",
                         "material": "white", "obj_materials": true, "polygons": [[[0,0,0],[1,0,0],[0,1,0]]]}])")
                .find("s.json#/objects/0/obj_materials: applies to objects with an .obj mesh only"),
            std::string::npos);
  EXPECT_NE(load_error(mesh_object(R"(, "obj_materials": 1)"), {}, dir).find("s.json#/objects/0/obj_materials"),
            std::string::npos);
}

TEST(ObjMaterials, MaterialWithoutKdKeepsTheObjectsColourWithAWarning) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/m.obj", "mtllib a.mtl b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl plain\nf 1 2 3\n"
                                   "usemtl blue\nf 1 3 2\n");
  test::write_file(dir + "/a.mtl", "newmtl plain\nNs 10\n");
  test::write_file(dir + "/b.mtl", "newmtl blue\nKd 0 0 1\nnewmtl plain\nKd 1 1 1\n");
  Warnings w;
  const Scene s = load(mesh_object(R"(, "obj_materials": true)"), {}, &w, dir);
  ASSERT_EQ(s.faces.size(), 2u);
  EXPECT_EQ(s.material(s.faces[0]).color, Vec3(0.8, 0.8, 0.8));  // a.mtl's "plain" comes first
  EXPECT_EQ(s.material(s.faces[1]).color, Vec3(0, 0, 1));         // from the second library
  ASSERT_EQ(w.seen.size(), 1u);
  EXPECT_NE(w.seen[0].find("m.obj:5: material \"plain\" has no Kd"), std::string::npos) << w.seen[0];
}

TEST(ObjMaterials, MtlParser) {
  const std::vector<MtlMaterial> m = parse_mtl("newmtl a b\n  Kd 0.5 0.25 1 # comment\nnewmtl c\n", "x.mtl");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].name.name, "a b");
  EXPECT_EQ(m[0].name.line, 1);
  ASSERT_TRUE(m[0].kd.has_value());
  EXPECT_EQ(*m[0].kd, glm::dvec3(0.5, 0.25, 1));
  EXPECT_FALSE(m[1].kd.has_value());
  const auto error = [](const char* text) {
    try {
      parse_mtl(text, "x.mtl");
    } catch (const InputError& e) {
      return e.where() + ": " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("Kd 1 1 1\n").rfind("x.mtl:1: Kd before any newmtl", 0), 0u);
  EXPECT_EQ(error("newmtl a\nKd spectral r.rfl\n").rfind("x.mtl:2: Kd spectral is not supported", 0), 0u);
  EXPECT_EQ(error("newmtl a\nKd 1 0\n").rfind("x.mtl:2: ", 0), 0u);
  EXPECT_EQ(error("newmtl a\nKd 1 nan 0\n").rfind("x.mtl:2: ", 0), 0u);
  EXPECT_EQ(error("newmtl\n").rfind("x.mtl:1: newmtl without a material name", 0), 0u);
}

TEST(ObjMaterials, ObjReaderKeepsTheMaterialStatements) {
  const MeshData mesh = parse_mesh(kObj, "obj", "m.obj");
  const ObjMaterialRefs& refs = mesh.obj_materials;
  ASSERT_EQ(refs.libraries.size(), 1u);
  EXPECT_EQ(refs.libraries[0].name, "colours.mtl");
  ASSERT_EQ(refs.materials.size(), 2u);
  EXPECT_EQ(refs.materials[0].name, "red");
  EXPECT_EQ(refs.materials[0].line, 7);
  EXPECT_EQ(refs.materials[1].line, 9);
  EXPECT_EQ(refs.face_material, (std::vector<int>{-1, 0, 1, 0}));
  EXPECT_TRUE(parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "m.obj").obj_materials.face_material.empty());
}

}  // namespace
}  // namespace faisceau
