// Shadows from point lights (thesis §4.2.1.2, SEED-NOTES section 3): the
// visibility of a face from a light, with the light as apex and the face
// as screen. Every face blocks light, whatever `backfaces` says; the near
// plane does not clip light (CONTRACT.md, "Light").
#pragma once

#include <vector>

#include "gmap/exact.h"
#include "beams/scene_grid.h"
#include "gmap/scene.h"

namespace faisceau {

struct ShadowStats {
  std::size_t beams = 0;       // light beams built (one per convex piece and light)
  std::size_t candidates = 0;  // faces classified against them
  std::size_t polygons = 0;    // shadow polygons cast
  std::size_t covered = 0;     // pieces wholly hidden from the light by one face
  std::size_t culled = 0;      // shadow polygons far from where their face shows
  std::size_t merged = 0;      // shadow polygons painted as part of a neighbour's (one edge shared)
};

// A corner of a shadow polygon, given by the point of the occluder that
// casts it: exact, and when it is a scene point its doubles. A scene point
// on the face's plane is its own shadow, so that its projection can be the
// one the face's own corners use.
struct ShadowCorner {
  ExactPoint3 point;
  bool scene_point = false;
  Vec3 original{0, 0, 0};
  bool on_plane = false;
};

// A shadow polygon: the central projection from the light onto the plane
// {x : normal·(x - on_plane) = 0} of the occluder's corners.
struct ShadowPolygon {
  std::vector<ShadowCorner> corners;
  ExactVector3 normal;
  ExactPoint3 on_plane;
  // Corner k's shadow, homogeneously as n / d with d > 0: one division
  // per screen coordinate once projected, instead of a chain of them.
  void shadow(std::size_t k, const ExactPoint3& light, ExactVector3& n, ExactFT& d) const;
};

// The parts of face `face`'s plane, inside the face, that the open segment
// to `light` finds blocked: one convex polygon per occluding face and
// convex piece, on the face's plane (they may overlap); or `covered` when
// one occluder per piece hides the whole face, without polygons. The light
// must be off the face's plane.
struct FaceShadow {
  bool covered = false;
  std::vector<ShadowPolygon> polygons;
};
// Occluder candidates come from the scene's grid: the faces of the cells
// the light beam (light to piece, front part) meets.
FaceShadow shadow_of(const SceneGrid& grid, int face, const Vec3& light, ShadowStats& stats);

// Twice the vector area of a scene face: the exact sum of its fan's cross
// products, along its normal (right-hand rule on the vertex order).
ExactVector3 fan_normal(const Scene& scene, const Face& face);

// Does the planar polygon turn one way only about `normal` (no reflex corner)?
bool convex(const std::vector<Vec3>& corners, const Vec3& normal);

// The convex pieces of a scene face: itself when convex, else triangles.
std::vector<std::vector<Vec3>> convex_pieces(const Scene& scene, const Face& face);

// The side of the face's plane a point is on: +1 the side its normal (the
// exact sum of the fan's cross products) points to, -1 the other, 0 on it.
int plane_side(const Scene& scene, const Face& face, const ExactPoint3& point);
// The same for a point at infinity in direction `toward`.
int plane_side_toward(const Scene& scene, const Face& face, const ExactVector3& toward);

}  // namespace faisceau
