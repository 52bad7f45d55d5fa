// Deterministic, seeded generators of the large and synthetic scenes (they
// are made on demand, never committed): a city of boxes, sub-pixel
// triangles in front of a wall, a displaced sphere, a height-field terrain.
//
// Same kind, options and seed give byte-identical files on any machine: the
// random bits come from std::mt19937_64 (fully specified), mapped to doubles
// here; no std::*_distribution, no libm transcendental function (sin and tan
// are computed here with + - * / only); JSON numbers are the shortest text
// that reads back exactly (std::to_chars), mesh numbers the mesh writer's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gmap/mesh_io.h"
#include "gmap/scene.h"

namespace faisceau {

enum class SceneKind { city, subpixel, sphere, terrain };
enum class CityView { street, above };

struct GeneratorOptions {
  SceneKind kind = SceneKind::city;
  int boxes = 1000;         // city: number of buildings
  CityView view = CityView::street;
  int triangles = 0;        // subpixel, sphere, terrain; 0: the kind's default
  std::uint64_t seed = 1;
};

// Defaults of GeneratorOptions::triangles per kind.
constexpr int kSubpixelTriangles = 2000;
constexpr int kSphereTriangles = 75000;
constexpr int kTerrainTriangles = 100000;

// One object of a generated scene: inline polygons, or a mesh written to a
// file beside the scene JSON (when `polygons` is empty).
struct GeneratedObject {
  std::string name;
  std::string material;
  Backfaces backfaces = Backfaces::visible;
  std::vector<std::vector<Vec3>> polygons;
  MeshData mesh;
  MeshFormat mesh_format = MeshFormat::off;  // off or ply_binary
};

// A scene as data, before it is written (docs/scene-format.md).
struct GeneratedScene {
  Camera camera;
  Vec3 background{0, 0, 0};
  std::vector<PointLight> lights;
  std::vector<Material> materials;  // referred to by name
  std::vector<GeneratedObject> objects;
};

// The kinds. Each throws InputError (where = the CLI option name) on a bad
// parameter.
// N boxes of 6 outward quads each (one mesh), on a ground quad; lots on a
// grid of 2x2-lot blocks separated by streets.
GeneratedScene make_city(int boxes, CityView view, std::uint64_t seed);
// A wall facing the camera and N triangles, each projecting to a bounding
// box under 0.2 px on each axis, one per cell of a grid >= 1 px apart.
GeneratedScene make_subpixel(int triangles, std::uint64_t seed);
// A closed displaced sphere: octahedron of frequency n, 8 n^2 >= N
// triangles (n the smallest such); 75000 -> 75272, 1000000 -> 1002528.
GeneratedScene make_sphere(int triangles, std::uint64_t seed);
// A height field of nx x nz cells, 2 nx nz >= N triangles, seen grazing.
GeneratedScene make_terrain(int triangles, std::uint64_t seed);
GeneratedScene make_scene(const GeneratorOptions& options);

// The projected size bound make_subpixel guarantees, in pixels.
constexpr double kSubpixelMaxSize = 0.2;

// The scene's JSON text; mesh objects refer to `mesh_names` (one per mesh
// object, in order).
std::string scene_json(const GeneratedScene& scene, const std::vector<std::string>& mesh_names);

// Writes the scene to `json_path` (must end in .json, its folder must
// exist) and each mesh beside it: NAME.off / NAME.ply for a single mesh,
// NAME-OBJECT.ext for several. Atomic: temporary files renamed at the end,
// removed on failure. Returns the paths written, JSON first.
std::vector<std::string> write_scene(const GeneratedScene& scene, const std::string& json_path);

// make_scene + write_scene.
std::vector<std::string> generate_scene(const GeneratorOptions& options,
                                        const std::string& json_path);

}  // namespace faisceau
