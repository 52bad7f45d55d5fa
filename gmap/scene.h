// The scene as loaded (docs/scene-format.md): camera, lights, materials,
// objects and their faces, every coordinate already transformed, in double
// precision. Plain data, no CGAL: included widely.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gmap/csg.h"
#include "gmap/diagnostics.h"

namespace faisceau {

using Vec3 = glm::dvec3;

struct Camera {
  Vec3 eye{0, 0, 0};
  Vec3 look_at{0, 0, -1};
  Vec3 up{0, 1, 0};
  bool orthographic = false;
  double fov_y_deg = 40;   // perspective
  double view_height = 2;  // orthographic
  int width = 640;
  int height = 480;
  double near = 0.001;
};

// One of the scene's "cameras" (docs/scene-format.md), by name.
struct NamedCamera {
  std::string name;
  Camera camera;
};

// The camera a command uses, as the command line chooses it: the named one
// of "cameras" (empty: "camera"), then the fields given replaced. Errors
// name the options: --camera, --eye, --look-at, --up, --fov.
struct CameraChoice {
  std::string name;
  std::optional<glm::dvec3> eye, look_at, up;
  std::optional<double> fov_y_deg;
};

struct PointLight {
  Vec3 position{0, 0, 0};
  Vec3 color{1, 1, 1};
  double intensity = 1;
  // A spherical light's radius ("type": "sphere"); 0 for a point light. The
  // exact map treats a sphere as a point light at its centre; see
  // render/light_fraction.h for the lit fraction the ray tracer samples.
  double radius = 0;
};

struct Material {
  std::string name;
  Vec3 color{0.8, 0.8, 0.8};
  double reflect = 0;
  double transmit = 0;
  double ior = 1;
  Vec3 emit{0, 0, 0};  // radiant exitance, for radiosity (docs/scene-format.md)
};

enum class Backfaces { visible, culled };

struct Object {
  std::string name;
  int material = 0;
  Backfaces backfaces = Backfaces::visible;
  std::string mesh;         // path as written in the scene, empty for polygons
  int csg = -1;             // a CSG object: its index in Scene::csg_solids (faces: csg_boundary's)
  int first_source = 0;     // source face indices [first_source, +source_count)
  int source_count = 0;
};

// One planar scene face: an input polygon, or a planar piece of a
// non-planar one. Its corners index Scene::points, in input order (the
// orientation `backfaces: culled` uses).
struct Face {
  int source = 0;  // source face index (docs/scene-format.md)
  int object = 0;
  int material = 0;  // index into Scene::materials: its object's, or its OBJ material's (obj_materials)
  std::uint32_t first_corner = 0;
  std::uint32_t corner_count = 0;
  Vec3 normal{0, 0, 0};  // unit Newell normal, right-hand rule on the corners
  double offset = 0;     // plane: dot(normal, p) == offset
};

// The largest coordinate magnitude a scene may have (after transforms):
// within it every scene computes as at unit scale (load_scene scales by a
// power of two, see Scene::scale_exponent); beyond it, loading fails.
constexpr double kMaxCoordinate = 1e150;

struct Scene {
  std::string path;  // the scene file, for messages
  Camera camera;                    // the one in use (CameraChoice)
  std::vector<NamedCamera> cameras;  // "cameras", by name (the JSON object's order)
  Vec3 background{0, 0, 0};
  std::vector<PointLight> lights;
  std::vector<Material> materials;
  std::vector<Object> objects;
  std::vector<Vec3> points;            // transformed vertices, shared as the input shares them; not welded
  std::vector<std::uint32_t> corners;  // Face::first_corner indexes this
  std::vector<Face> faces;
  std::vector<CsgSolid> csg_solids;    // Object::csg indexes this
  int source_count = 0;          // number of source face indices used
  std::vector<int> dropped;      // source indices of degenerate polygons
  std::vector<int> split;        // source indices split into planar pieces
  int max_depth = 4;
  // Every length here (points, camera, lights, face offsets) is the file's
  // times 2^scale_exponent: a scene far outside unit scale (largest
  // coordinate beyond 2^100 or below 2^-100) is brought to it on loading,
  // exactly, so that no product in the pipeline overflows or underflows;
  // 0 for ordinary scenes. Outputs in scene units divide it out.
  int scale_exponent = 0;

  const Vec3& corner(const Face& f, std::uint32_t i) const {
    return points[corners[f.first_corner + i]];
  }
  const Material& material(const Face& f) const { return materials[std::size_t(f.material)]; }
};

// Loads a scene file with the camera `choice` picks. Throws InputError on
// bad input; warnings (unknown fields, dropped degenerate polygons) go to
// `warn`.
Scene load_scene(const std::string& path, const WarningSink& warn, const CameraChoice& choice = {});

// Loads a scene from JSON text; mesh paths are relative to `base_dir`.
Scene load_scene_text(const std::string& text, const std::string& display,
                      const std::string& base_dir, const WarningSink& warn,
                      const CameraChoice& choice = {});

}  // namespace faisceau
