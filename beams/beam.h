// A convex beam (thesis §4.2.1.4): all sight lines
// from an apex (perspective) or along a direction (orthographic) through a
// convex scene face, with one side plane per edge of the face; the face's
// plane splits it into a front part (the apex side) and a back part.
//
// Classification uses exact predicates on the scene's doubles: with a
// scene point as apex (the eye, a light), every plane goes through three
// input points and CGAL's Epick orientation is exact; with a virtual apex
// (a mirrored eye) or along a direction, the planes are evaluated in Epeck.
// No tolerance anywhere: a vertex on a plane is on it.
#pragma once

#include <cstdint>
#include <vector>

#include "beams/camera_frame.h"
#include "beams/filtered_plane.h"
#include "gmap/scene.h"

namespace faisceau {

// Where a convex face lies against a beam's side planes.
enum class BeamSide {
  outside,   // some side plane has the whole face on its outer side (or on it)
  inside,    // every vertex is inside the closed beam
  crossing,  // neither could be shown
};

// Where a face lies against the beam face's plane.
enum class DepthSide {
  front,      // every vertex on the apex side or on the plane, one strictly
  back,       // every vertex on the far side or on the plane, one strictly
  on,         // coplanar
  straddles,  // vertices strictly on both sides
};

struct BeamClass {
  BeamSide beam;
  DepthSide depth;
  // crossing: some vertex strictly inside every side plane, so that a face
  // seen with an area overlaps the beam's face with an area.
  bool vertex_inside = false;
};

// The two corners b < c spanning a face's plane with corner 0, chosen in
// doubles for conditioning (the largest triangle; beyond 16 corners, one of
// at least half its area in linear time): the plane Beam tests against.
void spanning_corners(const std::vector<Vec3>& corners, std::size_t& b, std::size_t& c);

class Beam {
 public:
  // `corners`: the convex face (at least 3 points, planar). A beam is
  // degenerate when the apex (or the direction) lies in the face's plane.
  Beam(const Apex& apex, const std::vector<Vec3>& corners);
  Beam(const CameraFrame& camera, const std::vector<Vec3>& corners) : Beam(camera.apex(), corners) {}

  bool degenerate() const { return degenerate_; }
  // +1 when the apex (or, orthographic, the viewer at -direction) is on the
  // side the right-hand rule on corners a < b < c points to, -1 opposite: for
  // a convex face, the side its normal points to.
  int apex_side() const { return front_sign_; }
  // What apex_side() of a beam through `corners` would be (0: degenerate),
  // without building its side planes.
  static int apex_side_of(const Apex& apex, const std::vector<Vec3>& corners);
  BeamClass classify(const Vec3* corners, std::uint32_t count) const;
  // The depth part alone: where a face lies against this face's plane.
  DepthSide depth_of(const Vec3* corners, std::uint32_t count) const;

 private:
  int side(std::size_t plane, const Vec3& q) const;  // +1 inside, 0 on, -1 outside
  int depth_side(const Vec3& q) const;               // +1 apex side, 0 on, -1 beyond

  // Sign of the apex side of the plane through a, b and the apex (or the
  // direction), for q.
  int apex_orientation(const Vec3& a, const Vec3& b, const Vec3& q) const;

  Apex apex_;
  std::vector<Vec3> corners_;
  std::vector<std::size_t> planes_;  // edges k with a proper side plane
  std::vector<int> inside_sign_;     // per planes_ entry
  // Double-precision filters in front of the exact side() and depth_side()
  // (side planes: only with the apex a scene point, else never deciding).
  std::vector<FilteredPlane> side_filters_;  // per planes_ entry
  FilteredPlane face_filter_;
  std::size_t a_ = 0, b_ = 1, c_ = 2;  // the three corners spanning the face plane
  int front_sign_ = 0;
  bool degenerate_ = false;
};

}  // namespace faisceau
