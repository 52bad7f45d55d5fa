// The image map as written to and read from a map file (docs/map-format.md):
// regions with their visibility path, colour and rings, in double
// precision. Plain data, no CGAL: what render/, `check` and `zoom` work
// from, so that they never need the scene.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace faisceau {

enum class PathEvent { eye, reflect, refract };

// docs/map-format.md, `path[].event`: "eye", "reflect" or "refract".
const char* path_event_name(PathEvent event);

// One face met along a sight line, from the eye outwards.
struct PathElement {
  int face = -1;         // source face index
  std::string object;    // object name
  PathEvent event = PathEvent::eye;
  std::optional<std::vector<double>> lit;  // per light; absent: not computed
  bool truncated = false;                  // the path was not followed further
  std::vector<PathElement> transmitted;    // the transmitted branch, if any
};

using Ring = std::vector<glm::dvec2>;  // screen pixels, y down, not closed

struct Region {
  int id = 0;
  std::vector<PathElement> path;  // empty: the background
  glm::dvec3 color{0, 0, 0};      // flat colour: the first face's material
  std::vector<Ring> rings;        // outer ring (positive area) then holes
};

enum class EdgeKind { silhouette, crease, boundary, intersection, shadow, reflection, refraction, screen };
constexpr std::size_t kEdgeKindCount = static_cast<std::size_t>(EdgeKind::screen) + 1;

const char* edge_kind_name(EdgeKind kind);
std::optional<EdgeKind> edge_kind_from_name(const std::string& name);

// Faces of a tessellated curved surface differ by a few degrees, the faces
// of boxes and of the polyhedra by 36 and more (render/shading.h).
constexpr double kDefaultCreaseAngle = 30;

struct MapEdge {
  glm::dvec2 a{0, 0}, b{0, 0};
  int left = -1, right = -1;  // region ids, -1 outside the screen (null)
  EdgeKind kind = EdgeKind::silhouette;
};

// What lit shading needs, carried by the map (an extension of the
// map format, the `shading` member, written with shared tables of materials
// and mesh vertices) so that `zoom` needs no scene. Plain doubles: shading
// is never a visibility decision.
struct ShadingCamera {
  glm::dvec3 eye{0, 0, 0}, f{0, 0, -1}, r{1, 0, 0}, u{0, 1, 0};  // the contract's frame
  double t = 1;  // tan(fov_y/2), or view_height/2
  bool orthographic = false;
};

struct ShadingLight {
  glm::dvec3 position{0, 0, 0}, color{1, 1, 1};
  double intensity = 1;
};

// A source face met by some path: its plane and material.
struct ShadingFace {
  int face = -1;                     // source face index
  glm::dvec3 normal{0, 0, 1};        // unit, right-hand rule on the vertex order
  double offset = 0;                 // normal·x = offset on the face's plane
  glm::dvec3 color{0.8, 0.8, 0.8};
  double reflect = 0, transmit = 0, ior = 1;
  // Smooth shading, optional (both empty: the plane's normal everywhere):
  // the face's corners and a unit normal at each, interpolated
  // barycentrically across the triangles of a fan from corners[0].
  std::vector<glm::dvec3> corners, corner_normals;
  // A non-planar polygon the loader split into planar triangles: each
  // triangle's plane and corners (`normal` and `offset` above are the
  // first's); a point is shaded on the piece its sight line meets.
  struct Piece {
    glm::dvec3 normal{0, 0, 1};
    double offset = 0;
    std::array<glm::dvec3, 3> corners;
  };
  std::vector<Piece> pieces;
};

struct MapShading {
  ShadingCamera camera;
  std::vector<ShadingLight> lights;
  std::vector<ShadingFace> faces;  // sorted by `face`
  const ShadingFace* find(int source_face) const;
};

struct MapData {
  int width = 0, height = 0;
  glm::dvec3 background{0, 0, 0};
  int lights = 0;
  std::vector<Region> regions;
  std::optional<std::vector<MapEdge>> edges;  // optional in the file
  // The crease angle the edges were classified with (the `crease_angle`
  // member, degrees; absent in older maps): a shared mesh edge whose faces'
  // normals differ by less is no edge (visibility/visible_edges.h).
  std::optional<double> crease_angle;
  // `stats`: free-form counters, written in order; "valid" and "seconds"
  // among them. Values are numbers or booleans.
  std::vector<std::pair<std::string, double>> stats;
  std::vector<std::pair<std::string, bool>> flags;
  std::optional<MapShading> shading;  // absent: flat shading only
};

// Signed shoelace area of a ring in screen coordinates (y down): positive
// for the contract's outer rings.
double ring_area(const Ring& ring);

}  // namespace faisceau
