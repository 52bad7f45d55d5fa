// The image map as written to and read from a map file (CONTRACT.md
// section 5): regions with their visibility path, colour and rings, in
// double precision. Plain data, no CGAL: what render/, `check` and `zoom`
// work from, so that they never need the scene.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace faisceau {

enum class PathEvent { eye, reflect, refract };

// CONTRACT.md section 5, `path[].event`: "eye", "reflect" or "refract".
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

const char* edge_kind_name(EdgeKind kind);
std::optional<EdgeKind> edge_kind_from_name(const std::string& name);

struct MapEdge {
  glm::dvec2 a{0, 0}, b{0, 0};
  int left = -1, right = -1;  // region ids, -1 outside the screen (null)
  EdgeKind kind = EdgeKind::silhouette;
};

struct MapData {
  int width = 0, height = 0;
  glm::dvec3 background{0, 0, 0};
  int lights = 0;
  std::vector<Region> regions;
  std::optional<std::vector<MapEdge>> edges;  // optional in the file
  // `stats`: free-form counters, written in order; "valid" and "seconds"
  // among them. Values are numbers or booleans.
  std::vector<std::pair<std::string, double>> stats;
  std::vector<std::pair<std::string, bool>> flags;
};

// Signed shoelace area of a ring in screen coordinates (y down): positive
// for the contract's outer rings.
double ring_area(const Ring& ring);

}  // namespace faisceau
