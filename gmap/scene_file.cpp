// The scene loader: docs/scene-format.md, to the letter.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>

#include "gmap/csg_boolean.h"
#include "gmap/csg_file.h"
#include "gmap/input_file.h"
#include "gmap/json_reader.h"
#include "gmap/mesh_io.h"
#include "gmap/polygon.h"
#include "gmap/scene.h"
#include "gmap/transform.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;

// Degenerate-polygon warnings per object beyond this are summed up in one.
constexpr int kMaxWarningsPerObject = 5;

// A position: finite and within the scene coordinate limit.
glm::dvec3 position(const JsonNode& node) {
  const glm::dvec3 v = node.vec3();
  for (int k = 0; k < 3; ++k)
    if (!(std::fabs(v[k]) <= kMaxCoordinate)) node.at(std::size_t(k)).fail("beyond the coordinate limit of 1e150");
  return v;
}

// A length (near plane, view height) within the limit.
double length_within_limit(const JsonNode& node, double v) {
  if (!(v <= kMaxCoordinate)) node.fail("beyond the coordinate limit of 1e150");
  return v;
}

// A camera's view direction, or what is wrong with it: `field` gets the
// field at fault ("look_at" or "up"). Shared by the file's cameras and the
// command line's (CameraChoice).
const char* view_fault(const Camera& c, const char*& field) {
  const glm::dvec3 f = c.look_at - c.eye;
  field = "look_at";
  if (f == glm::dvec3(0.0)) return "look_at equals eye: no view direction";
  field = "up";
  if (c.up == glm::dvec3(0.0)) return "up is the zero vector";
  // Scale-free test: the sine of the angle between f and up (each first
  // divided by its largest component, so that no square overflows).
  const auto unit = [](glm::dvec3 v) {
    v /= std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
    return v / glm::length(v);
  };
  const double sine = glm::length(glm::cross(unit(f), unit(c.up)));
  if (!(sine > 1e-9)) return "up is parallel to the view direction";
  return nullptr;
}

bool valid_fov(double fov_y_deg) { return fov_y_deg > 0 && fov_y_deg < 180; }
const char* const kFovRange = "field of view must be strictly between 0 and 180 degrees";

Camera read_camera(const JsonNode& node, const WarningSink& warn) {
  node.expect_object();
  node.warn_unknown({"eye", "look_at", "up", "fov_y_deg", "view_height", "width", "height",
                     "near", "projection"},
                    warn);
  Camera c;
  c.eye = position(node["eye"]);
  c.look_at = position(node["look_at"]);
  if (node.has("up")) c.up = node["up"].vec3();
  const std::string projection = node.string("projection", "perspective");
  if (projection != "perspective" && projection != "orthographic")
    node["projection"].fail("expected \"perspective\" or \"orthographic\"");
  c.orthographic = projection == "orthographic";
  for (const char* key : {"width", "height"}) {
    const JsonNode n = node[key];
    const long v = n.integer();
    if (v <= 0 || v > 1 << 16) n.fail("image size must be between 1 and 65536 pixels");
    (key[0] == 'w' ? c.width : c.height) = int(v);
  }
  if (c.orthographic) {
    c.view_height = node["view_height"].number();
    if (!(c.view_height > 0)) node["view_height"].fail("must be positive");
    length_within_limit(node["view_height"], c.view_height);
  } else {
    c.fov_y_deg = node["fov_y_deg"].number();
    if (!valid_fov(c.fov_y_deg)) node["fov_y_deg"].fail(kFovRange);
  }
  c.near = node.number("near", c.near);
  if (!c.orthographic && !(c.near > 0)) node["near"].fail("must be positive");
  if (node.has("near")) length_within_limit(node["near"], c.near);
  const char* field = nullptr;
  if (const char* fault = view_fault(c, field))
    (node.has(field) ? node[field] : node).fail(fault);
  return c;
}

// The camera `choice` picks among the scene's, its fields replaced.
Camera chosen_camera(const Scene& scene, const CameraChoice& choice) {
  Camera c = scene.camera;
  if (!choice.name.empty()) {
    const auto named = std::find_if(scene.cameras.begin(), scene.cameras.end(),
                                    [&](const NamedCamera& n) { return n.name == choice.name; });
    if (named == scene.cameras.end()) {
      std::string known;
      for (const NamedCamera& n : scene.cameras) known += (known.empty() ? "" : ", ") + n.name;
      throw InputError("--camera", "no camera \"" + choice.name + "\" in " + scene.path +
                                       (known.empty() ? " (it has no \"cameras\")" : " (its cameras: " + known + ")"));
    }
    c = named->camera;
  }
  const auto placed = [](const char* option, const glm::dvec3& v) {
    for (int k = 0; k < 3; ++k)
      if (!(std::fabs(v[k]) <= kMaxCoordinate)) throw InputError(option, "beyond the coordinate limit of 1e150");
    return v;
  };
  if (choice.eye) c.eye = placed("--eye", *choice.eye);
  if (choice.look_at) c.look_at = placed("--look-at", *choice.look_at);
  if (choice.up) c.up = *choice.up;
  if (choice.fov_y_deg) {
    if (c.orthographic) throw InputError("--fov", "the camera is orthographic (its view_height sets the view)");
    if (!valid_fov(*choice.fov_y_deg)) throw InputError("--fov", kFovRange);
    c.fov_y_deg = *choice.fov_y_deg;
  }
  const char* field = nullptr;
  if (const char* fault = view_fault(c, field)) {
    // Only options can be at fault here: the file's cameras were checked.
    const bool up = std::string(field) == "up" && choice.up;
    throw InputError(up ? "--up" : choice.look_at ? "--look-at" : choice.eye ? "--eye" : "--up", fault);
  }
  return c;
}

Material read_material(const std::string& name, const JsonNode& node, const WarningSink& warn) {
  node.expect_object();
  node.warn_unknown({"color", "reflect", "transmit", "ior", "emit"}, warn);
  Material m;
  m.name = name;
  m.color = node["color"].vec3();
  m.reflect = node.number("reflect", 0);
  m.transmit = node.number("transmit", 0);
  m.ior = node.number("ior", 1);
  for (double v : {m.color.x, m.color.y, m.color.z})
    if (v < 0) node["color"].fail("colour components must be non-negative");
  // Colours are 0-1 (lights may be brighter, materials rarely are): a
  // colour over 1 is most likely 0-255.
  if (warn && std::max({m.color.x, m.color.y, m.color.z}) > 1) {
    char hint[160];
    std::snprintf(hint, sizeof hint, "colours are 0-1; did you mean [%.4g, %.4g, %.4g]?", m.color.x / 255,
                  m.color.y / 255, m.color.z / 255);
    warn(node["color"].where(), hint);
  }
  if (m.reflect < 0 || m.reflect > 1) node["reflect"].fail("must be in [0, 1]");
  if (m.transmit < 0 || m.transmit > 1) node["transmit"].fail("must be in [0, 1]");
  if (m.reflect + m.transmit > 1) node.fail("reflect + transmit must not exceed 1");
  if (!(m.ior > 0)) node["ior"].fail("must be positive");
  if (node.has("emit")) {
    m.emit = node["emit"].vec3();
    if (std::min({m.emit.x, m.emit.y, m.emit.z}) < 0) node["emit"].fail("emitted exitance must be non-negative");
  }
  return m;
}

PointLight read_light(const JsonNode& node, const WarningSink& warn) {
  node.expect_object();
  const std::string type = node.string("type", "point");
  if (type != "point" && type != "sphere") node["type"].fail("expected \"point\" or \"sphere\"");
  const bool sphere = type == "sphere";
  if (sphere) node.warn_unknown({"type", "position", "radius", "color", "intensity"}, warn);
  else node.warn_unknown({"type", "position", "color", "intensity"}, warn);
  PointLight l;
  l.position = position(node["position"]);
  if (node.has("color")) l.color = node["color"].vec3();
  l.intensity = node.number("intensity", 1);
  if (l.intensity < 0) node["intensity"].fail("must be non-negative");
  if (sphere) {
    l.radius = length_within_limit(node["radius"], node["radius"].number());
    if (!(l.radius > 0)) node["radius"].fail("a spherical light's radius must be positive");
  }
  return l;
}

Transform read_transform(const JsonNode& node, const WarningSink& warn) {
  node.expect_object();
  node.warn_unknown({"scale", "rotate_deg", "translate"}, warn);
  Transform t;
  if (node.has("scale")) {
    const JsonNode s = node["scale"];
    t.scale = s.value().is_array() ? s.vec3() : glm::dvec3(s.number());
  }
  if (node.has("rotate_deg")) t.rotate_deg = node["rotate_deg"].vec3();
  if (node.has("translate")) t.translate = node["translate"].vec3();
  return t;
}

// Adds one input polygon under `source` with `material`, its corners indexing
// scene.points (already transformed): a planar face, planar triangles if it
// is not planar, or nothing if degenerate. Returns false when dropped.
// `points` is scratch space, kept by the caller across polygons.
bool add_polygon(Scene& scene, int object, int material, int source, std::vector<std::uint32_t>& corners,
                 std::vector<glm::dvec3>& points) {
  remove_repeated_vertices(corners, scene.points);
  points.clear();
  for (const std::uint32_t c : corners) points.push_back(scene.points[c]);
  const PolygonShape shape = classify_polygon(points);
  if (shape.kind == PolygonKind::degenerate) {
    scene.dropped.push_back(source);
    return false;
  }
  auto add_face = [&](const auto& face_corners, const PolygonShape& s) {
    Face f;
    f.source = source;
    f.object = object;
    f.material = material;
    f.first_corner = std::uint32_t(scene.corners.size());
    f.corner_count = std::uint32_t(face_corners.size());
    f.normal = s.normal;
    f.offset = s.offset;
    scene.corners.insert(scene.corners.end(), face_corners.begin(), face_corners.end());
    scene.faces.push_back(f);
  };
  if (shape.kind == PolygonKind::planar) {
    add_face(corners, shape);
    return true;
  }
  scene.split.push_back(source);
  for (const auto& t : triangulate_polygon(points, shape.normal)) {
    const PolygonShape piece = classify_polygon({points[t[0]], points[t[1]], points[t[2]]});
    if (piece.kind != PolygonKind::degenerate)
      add_face(std::array<std::uint32_t, 3>{corners[t[0]], corners[t[1]], corners[t[2]]}, piece);
  }
  return true;
}

// The materials of an OBJ's `usemtl` names (ObjMaterialRefs::materials),
// made from the object's material with each one's Kd from the `mtllib`
// files (relative to the OBJ; the first library defining a name wins),
// named OBJECT/NAME, appended to scene.materials: their indices.
std::vector<int> materials_of_obj(Scene& scene, const Object& object, const MeshData& mesh, const fs::path& obj,
                                  const WarningSink& warn) {
  const ObjMaterialRefs& refs = mesh.obj_materials;
  std::map<std::string, std::optional<glm::dvec3>> kd;
  for (const NamedLine& library : refs.libraries) {
    const fs::path path = obj.parent_path() / library.name;
    if (!fs::exists(path))
      throw InputError(obj.string() + ":" + std::to_string(library.line), "material library not found: " + path.string());
    for (const MtlMaterial& m : parse_mtl(read_input_file(path.string(), "material library"), path.string()))
      kd.emplace(m.name.name, m.kd);
  }
  std::vector<int> out;
  for (const NamedLine& used : refs.materials) {
    const auto it = kd.find(used.name);
    const std::string where = obj.string() + ":" + std::to_string(used.line);
    if (it == kd.end())
      throw InputError(where, "unknown material \"" + used.name + "\"" +
                                  (refs.libraries.empty() ? " (the file has no mtllib)" : " (in none of its mtllib files)"));
    Material m = scene.materials[std::size_t(object.material)];
    m.name = object.name + "/" + used.name;
    if (it->second) m.color = *it->second;
    else if (warn) warn(where, "material \"" + used.name + "\" has no Kd: it keeps the object's colour");
    out.push_back(int(scene.materials.size()));
    scene.materials.push_back(m);
  }
  return out;
}

void read_object(Scene& scene, const JsonNode& node, const std::map<std::string, int>& materials,
                 const std::string& base_dir, const WarningSink& warn) {
  node.expect_object();
  node.warn_unknown({"name", "material", "polygons", "mesh", "csg", "segments", "transform", "backfaces", "obj_materials"},
                    warn);
  Object o;
  o.name = node["name"].string();
  for (const auto& other : scene.objects)
    if (other.name == o.name) node["name"].fail("duplicate object name \"" + o.name + "\"");
  const std::string material = node["material"].string();
  const auto m = materials.find(material);
  if (m == materials.end()) node["material"].fail("unknown material \"" + material + "\"");
  o.material = m->second;
  const std::string backfaces = node.string("backfaces", "visible");
  if (backfaces != "visible" && backfaces != "culled")
    node["backfaces"].fail("expected \"visible\" or \"culled\"");
  o.backfaces = backfaces == "culled" ? Backfaces::culled : Backfaces::visible;
  const Transform transform = node.has("transform") ? read_transform(node["transform"], warn)
                                                    : Transform();
  if (int(node.has("polygons")) + int(node.has("mesh")) + int(node.has("csg")) != 1)
    node.fail("an object needs exactly one of \"polygons\", \"mesh\" and \"csg\"");
  if (node.has("segments") && !node.has("csg") && warn)
    warn(node["segments"].where(), "\"segments\" is for CSG objects: ignored");
  // A CSG object's faces come out of its boolean already placed.
  const Transform placement = node.has("csg") ? Transform() : transform;
  const bool use_obj_materials = node.boolean("obj_materials", false);
  const auto is_obj = [](std::string ext) {
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".obj";
  };
  if (use_obj_materials && !(node.has("mesh") && is_obj(fs::path(node["mesh"].string()).extension().string())))
    node["obj_materials"].fail("applies to objects with an .obj mesh only");

  // Subnormal coordinates (below 2^-1022 in magnitude) become 0: CGAL's
  // interval filters are not sound on them (an Epeck intersection of two
  // lines with a subnormal determinant is found empty, and the image map's
  // arrangement asserts), and such a coordinate moves by less than 2^-1022.
  std::size_t flushed = 0;
  auto placed = [&](const glm::dvec3& p, const auto& fail) {
    glm::dvec3 q = placement(p);
    for (int k = 0; k < 3; ++k) {
      if (!(std::fabs(q[k]) <= kMaxCoordinate)) fail(k);
      if (std::fpclassify(q[k]) == FP_SUBNORMAL) q[k] = 0, ++flushed;
    }
    return q;
  };
  const int index = int(scene.objects.size());
  o.first_source = scene.source_count;
  int dropped = 0;
  auto note_dropped = [&](const std::string& where, int source) {
    if (++dropped <= kMaxWarningsPerObject && warn)
      warn(where, "degenerate polygon (source face " + std::to_string(source) + ") dropped");
  };
  std::vector<std::uint32_t> corners;  // one polygon's, reused
  std::vector<glm::dvec3> points;
  if (node.has("polygons")) {
    const JsonNode polygons = node["polygons"];
    polygons.expect_array();
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const JsonNode polygon = polygons.at(i);
      polygon.expect_array();
      if (polygon.size() < 3) polygon.fail("a polygon needs at least 3 vertices");
      corners.clear();
      for (std::size_t k = 0; k < polygon.size(); ++k) {
        corners.push_back(std::uint32_t(scene.points.size()));
        const JsonNode vertex = polygon.at(k);
        scene.points.push_back(placed(vertex.vec3(), [&](int c) {
          vertex.at(std::size_t(c)).fail("beyond the coordinate limit of 1e150 (after the object's transform)");
        }));
      }
      const int source = scene.source_count++;
      if (!add_polygon(scene, index, o.material, source, corners, points)) note_dropped(polygon.where(), source);
    }
  } else {
    MeshData mesh;
    std::string display;  // names the faces in messages
    std::vector<int> obj_materials;
    if (node.has("mesh")) {
      o.mesh = node["mesh"].string();
      const fs::path path = fs::path(base_dir) / o.mesh;
      if (!fs::exists(path)) node["mesh"].fail("mesh file not found: " + path.string());
      display = path.string();
      mesh = read_mesh(display, display);
      if (mesh.face_count() == 0 && warn) warn(display, "mesh file with no faces: the object is empty");
      if (use_obj_materials) obj_materials = materials_of_obj(scene, o, mesh, path, warn);
    } else {
      o.csg = int(scene.csg_solids.size());
      scene.csg_solids.push_back(read_csg_solid(node, transform, base_dir, warn));
      display = node["csg"].where();
      mesh = csg_boundary(scene.csg_solids.back(), warn);
      if (mesh.face_count() == 0 && warn) warn(display, "the CSG solid is empty");
    }
    const std::vector<int>& face_material = mesh.obj_materials.face_material;
    // The mesh's vertices are the object's points, shared by its faces'
    // corners as the file shares them (welding, by value, is the 3-G-map's).
    const auto first_point = std::uint32_t(scene.points.size());
    if (mesh.vertices.size() > std::numeric_limits<std::uint32_t>::max() - first_point)
      node["mesh"].fail("too many vertices in all (at most 2^32 - 1)");
    scene.points.reserve(scene.points.size() + mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
      scene.points.push_back(placed(mesh.vertices[v], [&](int) {
        throw InputError(display, "vertex " + std::to_string(v + 1) +
                                            " beyond the coordinate limit of 1e150 (after the object's transform)");
      }));
    scene.corners.reserve(scene.corners.size() + mesh.corners.size());
    scene.faces.reserve(scene.faces.size() + mesh.face_count());
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      corners.clear();
      for (std::uint32_t k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k)
        corners.push_back(first_point + mesh.corners[k]);
      const int source = scene.source_count++;
      const int used = f < face_material.size() && !obj_materials.empty() ? face_material[f] : -1;
      const int material = used < 0 ? o.material : obj_materials[std::size_t(used)];
      if (!add_polygon(scene, index, material, source, corners, points))
        note_dropped(display + ": face " + std::to_string(f), source);
    }
  }
  if (dropped > kMaxWarningsPerObject && warn)
    warn(node.where(), std::to_string(dropped) + " degenerate polygons dropped in all");
  if (flushed > 0 && warn)
    warn(node.where(), std::to_string(flushed) + " subnormal coordinates (below 2^-1022) flushed to 0");
  o.source_count = scene.source_count - o.first_source;
  scene.objects.push_back(o);
}

}  // namespace

// Scene::scale_exponent: a scene whose largest coordinate is beyond 2^100
// or below 2^-100 is scaled by the power of two that brings it to
// [2^9, 2^10), exactly (no digit changes), before anything is computed.
void normalize_scale(Scene& scene) {
  double largest = 0;
  const auto see = [&](const glm::dvec3& v) {
    largest = std::max({largest, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  };
  for (const auto& p : scene.points) see(p);
  see(scene.camera.eye);
  see(scene.camera.look_at);
  for (const auto& [name, c] : scene.cameras) see(c.eye), see(c.look_at);
  for (const auto& l : scene.lights) see(l.position);
  if (largest == 0 || (largest <= 0x1p100 && largest >= 0x1p-100)) return;
  int e = 0;
  std::frexp(largest, &e);
  const int k = 10 - e;
  const auto scale = [k](glm::dvec3& v) { v = glm::dvec3(std::ldexp(v.x, k), std::ldexp(v.y, k), std::ldexp(v.z, k)); };
  const auto scale_camera = [&](Camera& c) {
    scale(c.eye);
    scale(c.look_at);
    c.near = std::ldexp(c.near, k);
    c.view_height = std::ldexp(c.view_height, k);
  };
  for (auto& p : scene.points) scale(p);
  scale_camera(scene.camera);
  for (auto& [name, c] : scene.cameras) scale_camera(c);
  for (auto& l : scene.lights) scale(l.position), l.radius = std::ldexp(l.radius, k);
  for (auto& f : scene.faces) f.offset = std::ldexp(f.offset, k);
  scene.scale_exponent = k;
}

Scene load_scene_text(const std::string& text, const std::string& display,
                      const std::string& base_dir, const WarningSink& warn, const CameraChoice& choice) {
  const nlohmann::json document = parse_json(text, display, warn);
  const JsonNode root(document, display);
  root.expect_object();
  root.warn_unknown({"camera", "cameras", "background", "lights", "materials", "objects", "render"}, warn);
  Scene scene;
  scene.path = display;
  scene.camera = read_camera(root["camera"], warn);
  if (root.has("cameras")) {
    const JsonNode cameras = root["cameras"];
    cameras.expect_object();
    for (auto it = cameras.value().begin(); it != cameras.value().end(); ++it)
      scene.cameras.push_back({it.key(), read_camera(cameras[it.key().c_str()], warn)});
  }
  scene.camera = chosen_camera(scene, choice);
  if (root.has("background")) scene.background = root["background"].vec3();
  if (root.has("lights")) {
    const JsonNode lights = root["lights"];
    lights.expect_array();
    for (std::size_t i = 0; i < lights.size(); ++i) scene.lights.push_back(read_light(lights.at(i), warn));
  }
  std::map<std::string, int> materials;
  if (root.has("materials")) {
    const JsonNode node = root["materials"];
    node.expect_object();
    for (auto it = node.value().begin(); it != node.value().end(); ++it) {
      materials[it.key()] = int(scene.materials.size());
      scene.materials.push_back(read_material(it.key(), node[it.key().c_str()], warn));
    }
  }
  if (root.has("render")) {
    const JsonNode render = root["render"];
    render.expect_object();
    render.warn_unknown({"max_depth"}, warn);
    if (render.has("max_depth")) {
      const long depth = render["max_depth"].integer();
      if (depth < 0 || depth > 64) render["max_depth"].fail("must be between 0 and 64");
      scene.max_depth = int(depth);
    }
  }
  if (root.has("objects")) {
    const JsonNode objects = root["objects"];
    objects.expect_array();
    for (std::size_t i = 0; i < objects.size(); ++i)
      read_object(scene, objects.at(i), materials, base_dir, warn);
  }
  normalize_scale(scene);
  return scene;
}

Scene load_scene(const std::string& path, const WarningSink& warn, const CameraChoice& choice) {
  // Standard input's relative mesh paths are relative to the working folder.
  const std::string dir = path == "-" ? "." : fs::path(path).parent_path().string();
  return load_scene_text(read_input_file(path, "scene file"), path, dir, warn, choice);
}

}  // namespace faisceau
