// The four-sided beams of the pyramidal beam tracer (the thesis, ch. 2-3):
// the sight lines through the four corners of a screen
// rectangle, or the lines from a light to the four corner hits of such a
// beam on a face, closed at a face's plane; and Rule 1 — a plane with the
// whole beam on one side and the whole face on the other shows the face
// outside the beam — with the four plane families the thesis kept.
//
// A beam is given by doubles: four lateral lines in order around it, from
// one apex along four directions (perspective) or from four origins along
// one direction (orthographic). Every side decision is exact on those
// doubles (FilteredPlane, then CGAL's exact predicates), with no
// tolerance. A beam built on rounded sight directions or rounded hit
// points is the beam of those doubles: it differs from the real-number
// pyramid they approximate by that rounding (relative 2^-52), never by a
// tolerance. No CGAL in this header.
#pragma once

#include <array>
#include <cstdint>

#include "beams/filtered_plane.h"
#include "gmap/scene.h"

namespace faisceau {

// A scene face's plane, through corner 0 and its spanning corners
// (beams/beam.h), with exact sides against it.
class FacePlane {
 public:
  FacePlane() = default;
  FacePlane(const Scene& scene, const Face& face);

  // The sign of orientation(a, b, c, q), exactly.
  int side(const Vec3& q) const;
  // The sign of d · ((b - a) × (c - a)), exactly.
  int direction_side(const Vec3& d) const;
  // +1 when side() is positive on the side the face's normal points to,
  // -1 when negative (a concave face's spanning corners may turn the other way).
  int normal_sign() const { return normal_sign_; }
  const Vec3& a() const { return a_; }
  const Vec3& b() const { return b_; }
  const Vec3& c() const { return c_; }
  // (b - a) × (c - a) lies in the box [normal_lo, normal_hi] (interval arithmetic).
  const Vec3& normal_lo() const { return normal_lo_; }
  const Vec3& normal_hi() const { return normal_hi_; }

 private:
  Vec3 a_{0, 0, 0}, b_{0, 0, 0}, c_{0, 0, 0};
  Vec3 normal_lo_{0, 0, 0}, normal_hi_{0, 0, 0};
  FilteredPlane filter_;
  int normal_sign_ = 1;
};

// Whether a planar polygon is convex: no two of its turns, seen along its
// normal's largest axis, have opposite signs (exact on the projected doubles).
bool convex_polygon(const Vec3* corners, std::uint32_t count, const Vec3& normal);

// Whether the open segment from p to q crosses the interior of a convex
// polygon in `plane`: p and q strictly on either side of the plane, and
// the line pq strictly inside every edge's plane through it. Exact.
bool segment_crosses(const Vec3& p, const Vec3& q, const Vec3* corners, std::uint32_t count, const FacePlane& plane);

// Rule 1's plane families, in the order QuadBeam tries them (the thesis's
// hit counts put the edge family first; its order changed run time by
// under 8 %, and here the side planes also build the lists sub-beams
// inherit, so they come first).
enum class Separation : std::uint8_t {
  none,  // no plane of the families shows the polygon apart
  side,  // one of the beam's four side planes
  cap,   // the plane the beam is closed at: the polygon beyond it
  edge,  // through a lateral edge e of the beam, parallel to an edge E of the polygon (normal E × e)
  face,  // the polygon's own plane: the whole beam on one side
};
constexpr int kSeparationFamilies = 4;  // side, cap, edge, face

class QuadBeam {
 public:
  // Lines from `apex` along directions[k], in order around the beam.
  static QuadBeam from_apex(const Vec3& apex, const std::array<Vec3, 4>& directions);
  // Lines from origins[k] along `direction`, in order around the beam.
  static QuadBeam parallel(const std::array<Vec3, 4>& origins, const Vec3& direction);

  // The side planes do not bound a convex four-sided beam (directions in
  // one plane, or their quad not convex once rounded): no plane of a
  // degenerate beam rejects anything.
  bool degenerate() const { return degenerate_; }
  bool perspective() const { return perspective_; }
  const Vec3& apex() const { return origins_[0]; }
  const std::array<Vec3, 4>& origins() const { return origins_; }
  const std::array<Vec3, 4>& directions() const { return directions_; }

  // Closes the beam at a face's plane, keeping the apex's side (parallel:
  // the side the lines come from). False, the beam left open, unless the
  // apex (every origin) is strictly on one side and every lateral line
  // meets the plane strictly ahead.
  bool close_at(const FacePlane& plane);
  bool closed() const { return far_.plane != nullptr; }
  // Starts the beam at a face's plane (a reflection beam at its mirror),
  // keeping the side away from the apex (parallel: the side the lines go
  // to). False, the beam left as it was, unless every lateral line crosses
  // the plane the same way and (perspective) the apex is strictly before it.
  bool open_at(const FacePlane& plane);

  // Rule 1 with the side planes: every corner outside one of them, or on
  // it; only the sides k whose bit is set in `sides` are tried.
  bool outside_sides(const Vec3* corners, std::uint32_t count, unsigned sides = 0xF) const;

  // The first family among cap (either cap), edge and face with a plane
  // that shows the polygon (or segment: count 2) apart from the beam, or
  // none; the face family needs a closed beam.
  // `plane`: the polygon's own (the face family; nullptr skips it).
  // `touching_cap`: a polygon lying in the cap's plane is apart (a shadow
  // beam: the open segment to the light leaves the plane at once) or not
  // (a sight beam: a face in the plane of the face hit may tie with it).
  Separation separate(const Vec3* corners, std::uint32_t count, const FacePlane* plane, bool touching_cap) const;

 private:
  // The plane through o spanned by the doubles e1 and e2, with the beam on
  // the side `inside` (+1 or -1).
  struct SidePlane {
    Vec3 o, e1, e2;
    FilteredPlane filter;
    int inside = 0;
    int side(const Vec3& q) const;            // sign of det(e1, e2, q - o), exactly
    int direction_side(const Vec3& d) const;  // sign of det(e1, e2, d), exactly
  };
  static SidePlane spanned(const Vec3& o, const Vec3& e1, const Vec3& e2);
  void build_sides();
  // The sides of the beam's vertices against the planes through each
  // lateral line k parallel to e (+1, -1; 0: no one side).
  std::array<int, 4> beam_sides_of_edge_planes(const Vec3& e) const;
  // A plane the beam starts or ends at, the side it keeps, and boxes
  // holding where the four lateral lines meet it.
  struct Cap {
    const FacePlane* plane = nullptr;  // not owned
    int inside = 0;
    std::array<Vec3, 4> lo{}, hi{};
  };
  bool set_cap(Cap& cap, const FacePlane& plane, int inside);
  // The side of a cap's four points against `plane` (+1, -1, 0 all in it,
  // kBoth), and whether they are all in it.
  int cap_points_side(const FacePlane& plane, const Cap& cap, bool& all_in_plane) const;
  // The side of the beam's vertices against `plane` (the face family), and
  // whether its far cap's four points are all in it.
  int beam_side_of(const FacePlane& plane, bool& cap_in_plane) const;

  bool perspective_ = true;
  std::array<Vec3, 4> origins_{};     // perspective: the apex, four times
  std::array<Vec3, 4> directions_{};  // parallel: the direction, four times
  std::array<SidePlane, 4> sides_{};      // side k through lines k and k + 1
  std::array<SidePlane, 2> diagonals_{};  // perspective: through lines 0 and 2, 1 and 3
  bool degenerate_ = false;
  Cap far_, near_;  // closed at, opened at
};

}  // namespace faisceau
