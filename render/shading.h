// The shading model, one for every output (docs/cli.md): vector
// pictures evaluate it at one point per region, rasters per pixel, the ray
// tracer at its hits.
//
// `flat` paints each region with its `color`. `lit` follows the region's
// path from the eye outwards (Whitted's model, without distance falloff):
//   colour(e) = material · (kAmbient + Σ_lights lit · intensity · light colour · max(0, n·l))
//             + reflect · colour(reflected continuation)
//             + transmit · colour(transmitted continuation)
// with n the face's normal turned toward the incoming sight line and l the
// unit vector to the light (a spherical light's centre; its `lit` is then
// its lit fraction, render/light_fraction.h). A continuation the path does not hold is the
// background where the sight line left the scene, and black where the path
// is `truncated` (the depth limit). Without `lit` every light counts as
// unoccluded (with a warning).
//
// Secondary sight lines follow the program's approximation, the same one
// the map uses: a reflection mirrors the sight line in the face's plane; a
// refraction (Heckbert's virtual eye) scales the sight line's component
// along the face's normal by k = n_to / n_from about the plane, i.e. the
// (virtual) eye moves along the normal to k times its distance from the
// plane, and sight lines go straight on from it. Entering is against the
// face's normal (n_from = 1, n_to = ior), leaving is along it.
#pragma once

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "gmap/diagnostics.h"
#include "gmap/map_data.h"
#include "gmap/scene.h"

namespace faisceau {

enum class ShadingMode { flat, lit };

constexpr double kAmbient = 0.15;

// Smooth shading of meshes: a corner's normal is the area-weighted mean of
// the normals of the faces around its vertex (same object, vertices welded
// by exact coordinates) that make an angle below the crease angle with the
// corner's own face (default kDefaultCreaseAngle, 30°: the facets of a
// finely tessellated curved surface, the bunny, a 75k-triangle sphere,
// differ by a few degrees and blend; the edges of boxes and the corners of
// the polyhedra, 36° and more, stay sharp). The map's edges use the same
// angle, so that a mesh edge is either an edge or shaded smooth.

// A scene face's plane and material, as shading sees them (no corners:
// flat; see shading_faces).
ShadingFace shading_face(const Scene& scene, const Face& face);

// shading_face for every scene face, in order, with corners and corner
// normals for the faces of mesh and CSG objects (objects given by
// polygons, and the pieces of split non-planar polygons, stay flat).
std::vector<ShadingFace> shading_faces(const Scene& scene, double crease_angle = kDefaultCreaseAngle);

// The contract's camera frame (docs/scene-format.md).
ShadingCamera shading_camera(const Camera& camera);

// What lit shading needs about the scene: its camera, its lights, and
// every face named in the map's paths (from shading_faces, with the map's
// crease angle).
MapShading shading_of(const Scene& scene, const MapData& map);

// A sight line: origin + t·direction (t > 0 ahead).
struct SightLine {
  glm::dvec3 origin, direction;
};

// The contract's sight line through screen point s (px).
SightLine sight_line(const ShadingCamera& camera, int width, int height, const glm::dvec2& s);

// Where a sight line meets a face's plane (the origin when parallel).
glm::dvec3 hit_point(const SightLine& line, const ShadingFace& face);

// The face as the sight line meets it: for a split polygon (`pieces`), the
// nearest piece whose triangle holds the hit, else the one it misses
// least, as a face of that piece's plane with the polygon's material;
// otherwise the face itself.
ShadingFace piece_met(const SightLine& line, const ShadingFace& face);

// The sight line after a face, at its point `at`.
SightLine reflected(const SightLine& line, const ShadingFace& face, const glm::dvec3& at);
SightLine refracted(const SightLine& line, const ShadingFace& face, const glm::dvec3& at);

// The face's normal at a point of its plane: the corner normals
// interpolated barycentrically (in the fan triangle holding the point, or
// nearest to holding it), else the plane's normal. Unit length.
glm::dvec3 shading_normal(const ShadingFace& face, const glm::dvec3& point);

// The local term at a point of a face hit by a sight line with direction
// `direction`, with the shading normal turned toward the sight line as
// the plane's is; `lit` per light (nullptr: all lit).
glm::dvec3 local_color(const ShadingFace& face, const glm::dvec3& point, const glm::dvec3& direction,
                       const std::vector<double>* lit, const std::vector<ShadingLight>& lights);

// The lit colour of a path seen through screen point s.
glm::dvec3 path_color(const MapShading& shading, int width, int height, const std::vector<PathElement>& path,
                      const glm::dvec2& s, const glm::dvec3& background);

// A point inside the outer ring of a region: the centroid of the largest
// triangle of an ear-clipping of its outer ring.
glm::dvec2 shading_point(const Region& region);

// The mode a map can be drawn in: `lit` needs map.shading (else flat, with
// a warning); warns once when `lit` and the map has no `lit`.
ShadingMode usable_shading(const MapData& map, ShadingMode mode, const WarningSink& warn);

// One colour per region, at its shading point. `lit` needs map.shading
// (else flat, with a warning); warns once when the map has no `lit`.
std::vector<glm::dvec3> region_colors(const MapData& map, ShadingMode mode, const WarningSink& warn);

// Sets each region's flat `color` to `face_colors` at its first path
// face's source index (the background's stays): the flat picture of a
// per-face quantity, such as radiosity.
void color_regions_by_face(MapData& map, const std::vector<glm::dvec3>& face_colors);

}  // namespace faisceau
