// A seeded generator of small near-degenerate scenes for the stability
// suite, and a count of the exactly degenerate orientation predicates a
// scene contains. No CGAL here.
//
// A scene is a few configurations chosen by the seed (coplanar, collinear,
// shared, fan, slivers, tiny_huge, near_plane, interpenetrating, cyclic),
// each built in a plane (facing the camera, tilted, steep or edge-on) at
// exact binary coordinates, under a perspective or orthographic camera
// (axis-aligned or oblique), then placed at unit scale or far from it
// (translated by 2^20 or 2^30, scaled by 2^-20 or 2^20). Near-degeneracy
// is made after placement, in the final doubles, with std::nextafter
// (offsets of a few ulps), so it survives the placement; exact degeneracy
// comes from exact binary fractions, which every placement keeps (base
// coordinates are multiples of 2^-10 below 2^6 in magnitude). Every
// polygon is exactly planar: those moved by ulps are triangles, or quads
// moved as a whole along an axis they are constant in; quads whose
// coordinates may round lie in a plane of constant x, y or z.
//
// Half the seeds, those whose lowest bit is set (has_lights), also get one
// or two point lights: anywhere in front of the construction, or on an
// exact degeneracy of a face (in its plane, on the line of an edge, at a
// corner, exactly above a corner), made in the final doubles and checked
// there with exact predicates. Half the seeds, lit or not, get a concave
// configuration too (arrowhead quads and L-shaped hexagons stacked so
// that they shadow each other and the rest, at most kConcaveBudget
// polygons beyond the others). Both come from a random stream of their
// own, after the other configurations: those, and the scene of a seed
// that gets neither, are what they were before lights and concave faces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "gmap/scene.h"
#include "hard/hard_scene.h"

namespace faisceau::reference {
class ReferenceRayCast;
}

namespace faisceau::hard {

struct DegenerateScene {
  std::uint64_t seed = 0;
  // What was chosen, e.g. "perspective oblique 96x72, translated 2^30:
  // coplanar(tilted) fan(facing) slivers(steep)".
  std::string name;
  HardScene scene;
};

DegenerateScene degenerate_scene(std::uint64_t seed);

// Whether seed's scene has lights (and its map shadows).
inline bool has_lights(std::uint64_t seed) { return seed & 1; }
// The most polygons the concave configuration adds.
constexpr int kConcaveBudget = 6;

// Exactly degenerate orientation predicates of a loaded scene (its faces
// after the loader: dropped polygons are not there, split ones are pieces).
// Points are the distinct corner positions (exact doubles); projections
// are the contract's, in exact rationals on the double camera frame
// (ReferenceRayCast::project).
//  - collinear: pairs (projected edge, projected vertex), the edge a face
//    edge with both ends at depth >= near and distinct projections, the
//    vertex any other distinct corner at depth >= near, with
//    CGAL::orientation(a, b, v) == COLLINEAR (vertices on edge lines:
//    T-junctions, shared and collinear edges, edge-on faces);
//  - coplanar: pairs (face, corner) with the corner not one of the face's
//    and CGAL::orientation(A, B, C, P) == COPLANAR, A B C the face's first
//    three non-collinear corners (shared planes, vertices on planes);
//  - edge_on: faces whose plane contains the eye (perspective) or the view
//    direction f (orthographic): seen exactly edge-on;
//  - lights: pairs (light, face) with the light in the face's plane
//    (light_coplanar), pairs (light, distinct edge) with the light on the
//    edge's line (light_collinear, a light at a corner included), pairs
//    (light, corner) with two of their three coordinates equal and the
//    third not (light_above).
struct DegeneracyCount {
  std::size_t collinear = 0, coplanar = 0, edge_on = 0;
  std::size_t collinear_tested = 0, coplanar_tested = 0;  // predicates evaluated
  std::size_t light_coplanar = 0, light_collinear = 0, light_above = 0;

  std::size_t total() const { return collinear + coplanar + edge_on + light_coplanar + light_collinear + light_above; }
  DegeneracyCount& operator+=(const DegeneracyCount& o);
};

DegeneracyCount count_degeneracies(const Scene& scene, const reference::ReferenceRayCast& ray);

}  // namespace faisceau::hard
