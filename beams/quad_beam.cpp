// Four-sided beams and Rule 1 (beams/quad_beam.h).
//
// Why each family's test is exact and sound:
// - A side plane, or an edge-family plane, is {x : det(e1, e2, x - o) = 0}
//   with o, e1, e2 doubles; a point's side is that determinant's sign
//   (FilteredPlane, else exactly), a direction's
//   the sign of det(e1, e2, d).
// - The beam's vertices are its apex (or origins) and the points where its
//   lateral lines meet the cap. Against a plane through lateral line k
//   (the edge family) a vertex on line j is on the side of its direction
//   (perspective: det(d_k, E, t·d_j), t > 0) or of its origin (parallel:
//   det(d, E, o_j - o_k)), so only doubles enter. Against a face's own
//   plane, the cap points are the quotients X = P + t·d with
//   t = n_C·(a_C - P) / n_C·d: their sides are signs of polynomials in the
//   doubles, evaluated in interval arithmetic and, if that cannot decide,
//   exactly.
// Exact evaluations are ring operations on doubles (no division), done in
// CGAL's Mpzf: the cases the filters leave are mostly exact zeros (a
// vertex on a neighbour's plane, an edge parallel to a screen row), which
// no filter can certify and which a lazy kernel would pay dearly for.
// - A plane with every beam vertex on its closed side s and every polygon
//   corner on the closed side -s separates them but for points of the
//   plane in a face of the beam: a side face, which no sight line crosses,
//   or the cap, which every sight line ends on (a polygon in the cap's
//   plane is apart only where the caller says a touching is).
#include "beams/quad_beam.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "beams/beam.h"

namespace faisceau {
namespace {

// A three-vector of any number type, for the cap points' sides.
template <class NT>
struct V3 {
  NT x, y, z;
  V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
};
template <class NT>
V3<NT> cross(const V3<NT>& a, const V3<NT>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class NT>
NT dot(const V3<NT>& a, const V3<NT>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class NT>
V3<NT> v3(const Vec3& v) {
  return {NT(v.x), NT(v.y), NT(v.z)};
}

// The sign of det(u, v, w - o), exactly.
int det_sign(const Vec3& u, const Vec3& v, const Vec3& w, const Vec3& o = Vec3(0)) {
  using NT = CGAL::Mpzf;
  return int(CGAL::sign(dot(cross(v3<NT>(u), v3<NT>(v)), v3<NT>(w) - v3<NT>(o))));
}

// n_G·(P - a_G)·(n_C·d) + n_C·(a_C - P)·(n_G·d): the side, against the
// plane G, of the point where the line P + t·d meets the plane C, times
// the sign of n_C·d.
template <class NT>
NT cap_point_value(const FacePlane& g, const FacePlane& c, const Vec3& p, const Vec3& d) {
  const V3<NT> ag = v3<NT>(g.a()), ac = v3<NT>(c.a()), P = v3<NT>(p), D = v3<NT>(d);
  const V3<NT> ng = cross(v3<NT>(g.b()) - ag, v3<NT>(g.c()) - ag);
  const V3<NT> nc = cross(v3<NT>(c.b()) - ac, v3<NT>(c.c()) - ac);
  return dot(ng, P - ag) * dot(D, nc) + dot(ac - P, nc) * dot(ng, D);
}

using Interval = CGAL::Interval_nt<false>;  // only inside a Protect_FPU_rounding<true> scope

V3<Interval> interval_box(const Vec3& lo, const Vec3& hi) {
  return {Interval(lo.x, hi.x), Interval(lo.y, hi.y), Interval(lo.z, hi.z)};
}

// Folds one more vertex side into the side a set of vertices is on:
// 0 so far none off the plane, `kBoth` once they are on both sides.
constexpr int kBoth = 2;
int fold_side(int so_far, int s) {
  if (s == 0 || so_far == kBoth) return so_far;
  if (so_far == 0) return s;
  return so_far == s ? so_far : kBoth;
}

}  // namespace

// ---- FacePlane -------------------------------------------------------------

FacePlane::FacePlane(const Scene& scene, const Face& face) {
  std::vector<Vec3> corners(face.corner_count);
  for (std::uint32_t k = 0; k < face.corner_count; ++k) corners[k] = scene.corner(face, k);
  std::size_t b = 1, c = 2;
  spanning_corners(corners, b, c);
  a_ = corners[0], b_ = corners[b], c_ = corners[c];
  filter_ = FilteredPlane(a_, b_, c_);
  {
    CGAL::Protect_FPU_rounding<true> upward;
    const V3<Interval> a = v3<Interval>(a_), n = cross(v3<Interval>(b_) - a, v3<Interval>(c_) - a);
    normal_lo_ = {n.x.inf(), n.y.inf(), n.z.inf()};
    normal_hi_ = {n.x.sup(), n.y.sup(), n.z.sup()};
  }
  // A sign, not a decision near zero: the spanning triangle's normal is
  // within a small angle of the face's, or of its opposite.
  normal_sign_ = glm::dot(glm::cross(b_ - a_, c_ - a_), face.normal) >= 0 ? 1 : -1;
}

int FacePlane::side(const Vec3& q) const {
  if (const int s = filter_.sign(q)) return s;
  if (q == a_ || q == b_ || q == c_) return 0;  // a neighbour's shared corner: common, and dear to prove
  using P = CGAL::Epick::Point_3;
  return int(CGAL::orientation(P(a_.x, a_.y, a_.z), P(b_.x, b_.y, b_.z), P(c_.x, c_.y, c_.z), P(q.x, q.y, q.z)));
}

int FacePlane::direction_side(const Vec3& d) const {
  if (const int s = filter_.direction_sign(d)) return s;
  using NT = CGAL::Mpzf;
  const V3<NT> a = v3<NT>(a_);
  return int(CGAL::sign(dot(cross(v3<NT>(b_) - a, v3<NT>(c_) - a), v3<NT>(d))));
}

bool convex_polygon(const Vec3* corners, std::uint32_t count, const Vec3& normal) {
  if (count <= 3) return true;
  int axis = 0;  // dropped: the normal's largest component
  for (int i = 1; i < 3; ++i)
    if (std::fabs(normal[i]) > std::fabs(normal[axis])) axis = i;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  using P2 = CGAL::Epick::Point_2;
  const auto at = [&](std::uint32_t k) { return P2(corners[k % count][u], corners[k % count][v]); };
  int turn = 0;
  for (std::uint32_t k = 0; k < count && turn != kBoth; ++k)
    turn = fold_side(turn, int(CGAL::orientation(at(k), at(k + 1), at(k + 2))));
  return turn != kBoth;
}

bool segment_crosses(const Vec3& p, const Vec3& q, const Vec3* corners, std::uint32_t count,
                     const FacePlane& plane) {
  const int sp = plane.side(p), sq = plane.side(q);
  if (sp == 0 || sq == 0 || sp == sq) return false;
  using P3 = CGAL::Epick::Point_3;
  const P3 a(p.x, p.y, p.z), b(q.x, q.y, q.z);
  int turn = 0;
  for (std::uint32_t k = 0; k < count; ++k) {
    const Vec3& c = corners[k];
    const Vec3& d = corners[(k + 1) % count];
    const int o = int(CGAL::orientation(a, b, P3(c.x, c.y, c.z), P3(d.x, d.y, d.z)));
    if (o == 0) return false;
    turn = fold_side(turn, o);
    if (turn == kBoth) return false;
  }
  return true;
}

// ---- QuadBeam --------------------------------------------------------------

int QuadBeam::SidePlane::side(const Vec3& q) const {
  if (const int s = filter.sign(q)) return s;
  return det_sign(e1, e2, q, o);
}

int QuadBeam::SidePlane::direction_side(const Vec3& d) const {
  if (const int s = filter.direction_sign(d)) return s;
  return det_sign(e1, e2, d);
}

QuadBeam::SidePlane QuadBeam::spanned(const Vec3& o, const Vec3& e1, const Vec3& e2) {
  return {o, e1, e2, FilteredPlane::spanned(o, e1, e2), 0};
}

QuadBeam QuadBeam::from_apex(const Vec3& apex, const std::array<Vec3, 4>& directions) {
  QuadBeam b;
  b.origins_.fill(apex);
  b.directions_ = directions;
  b.build_sides();
  return b;
}

QuadBeam QuadBeam::parallel(const std::array<Vec3, 4>& origins, const Vec3& direction) {
  QuadBeam b;
  b.perspective_ = false;
  b.origins_ = origins;
  b.directions_.fill(direction);
  b.build_sides();
  return b;
}

void QuadBeam::build_sides() {
  for (int k = 0; k < 4 && !degenerate_; ++k) {
    const int k1 = (k + 1) % 4, k2 = (k + 2) % 4, k3 = (k + 3) % 4;
    SidePlane& p = sides_[k];
    int s2, s3;
    if (perspective_) {
      p = spanned(apex(), directions_[k], directions_[k1]);
      s2 = p.direction_side(directions_[k2]);
      s3 = p.direction_side(directions_[k3]);
    } else {
      p = spanned(origins_[k], directions_[k], origins_[k1] - origins_[k]);
      s2 = p.side(origins_[k2]);
      s3 = p.side(origins_[k3]);
    }
    // Convex: the two other lines strictly on one side of each side plane.
    degenerate_ = s2 == 0 || s3 != s2;
    p.inside = s2;
  }
  if (perspective_)
    for (int k = 0; k < 2; ++k) diagonals_[k] = spanned(apex(), directions_[k], directions_[k + 2]);
}

bool QuadBeam::set_cap(Cap& cap, const FacePlane& plane, int inside) {
  if (inside == 0) return false;
  cap.plane = &plane;
  cap.inside = inside;
  // X_k = P_k + t_k·d_k, t_k = n·(a - P_k) / n·d_k, enclosed once for every face tested.
  CGAL::Protect_FPU_rounding<true> upward;
  const V3<Interval> n = interval_box(plane.normal_lo(), plane.normal_hi()), a = v3<Interval>(plane.a());
  for (int k = 0; k < 4; ++k) {
    const V3<Interval> p = v3<Interval>(origins_[k]), d = v3<Interval>(directions_[k]);
    const Interval along = dot(n, d);
    if (along.inf() <= 0 && along.sup() >= 0) {  // no bound: every face falls back to exact
      cap.lo[k] = Vec3(-HUGE_VAL), cap.hi[k] = Vec3(HUGE_VAL);
      continue;
    }
    const Interval t = dot(n, a - p) / along;
    const V3<Interval> x = {p.x + t * d.x, p.y + t * d.y, p.z + t * d.z};
    cap.lo[k] = {x.x.inf(), x.y.inf(), x.z.inf()};
    cap.hi[k] = {x.x.sup(), x.y.sup(), x.z.sup()};
  }
  return true;
}

bool QuadBeam::close_at(const FacePlane& plane) {
  if (degenerate_) return false;
  const int inside = perspective_ ? plane.side(apex()) : -plane.direction_side(directions_[0]);
  for (int k = 0; k < 4; ++k) {
    if (plane.direction_side(directions_[k]) != -inside) return false;
    if (!perspective_ && plane.side(origins_[k]) != inside) return false;
  }
  return set_cap(far_, plane, inside);
}

bool QuadBeam::open_at(const FacePlane& plane) {
  if (degenerate_) return false;
  const int beyond = plane.direction_side(directions_[0]);
  for (int k = 1; k < 4; ++k)
    if (plane.direction_side(directions_[k]) != beyond) return false;
  if (perspective_ && plane.side(apex()) != -beyond) return false;
  return set_cap(near_, plane, beyond);
}

bool QuadBeam::outside_sides(const Vec3* corners, std::uint32_t count, unsigned sides) const {
  if (degenerate_) return false;
  for (int k = 0; k < 4; ++k) {
    if (!(sides >> k & 1)) continue;
    const SidePlane& p = sides_[k];
    bool out = true;
    for (std::uint32_t v = 0; v < count && out; ++v) out = p.side(corners[v]) * p.inside <= 0;
    if (out) return true;
  }
  return false;
}

std::array<int, 4> QuadBeam::beam_sides_of_edge_planes(const Vec3& e) const {
  std::array<int, 4> out;
  if (perspective_) {
    // Against the plane through the apex spanned by d_k and e, line j is on
    // the side sign det(d_k, e, d_j): for j = k ± 1 a side plane's
    // direction_side(e), for j = k + 2 a diagonal's.
    std::array<int, 4> side;
    for (int k = 0; k < 4; ++k) side[k] = sides_[k].direction_side(e);
    const std::array<int, 2> diagonal = {diagonals_[0].direction_side(e), diagonals_[1].direction_side(e)};
    for (int k = 0; k < 4; ++k) {
      const int across = (k < 2 ? -1 : 1) * diagonal[k % 2];
      const int folded = fold_side(fold_side(fold_side(0, -side[k]), side[(k + 3) % 4]), across);
      out[k] = folded == kBoth ? 0 : folded;
    }
    return out;
  }
  for (int k = 0; k < 4; ++k) {  // parallel: line j is on the side of its origin
    const SidePlane p = spanned(origins_[k], directions_[k], e);
    int folded = 0;
    for (int j = 0; j < 4; ++j)
      if (j != k) folded = fold_side(folded, p.side(origins_[j]));
    out[k] = folded == kBoth ? 0 : folded;
  }
  return out;
}

int QuadBeam::cap_points_side(const FacePlane& plane, const Cap& cap, bool& all_in_plane) const {
  // The boxes first, exactly where a box meets the plane.
  std::array<int, 4> box_side{};
  {
    CGAL::Protect_FPU_rounding<true> upward;
    const V3<Interval> n = interval_box(plane.normal_lo(), plane.normal_hi()), a = v3<Interval>(plane.a());
    for (int k = 0; k < 4; ++k) {
      const Interval v = dot(n, interval_box(cap.lo[k], cap.hi[k]) - a);
      box_side[k] = v.inf() > 0 ? 1 : v.sup() < 0 ? -1 : kBoth;
    }
  }
  int side = 0;
  all_in_plane = true;
  for (int k = 0; k < 4 && side != kBoth; ++k) {
    // cap_point_value is the side times sign(n_C·d), and n_C·d has the
    // sign the lines cross the cap with: -inside for the far cap, inside
    // for the near one.
    const int crossing = &cap == &far_ ? -cap.inside : cap.inside;
    const int s = box_side[k] != kBoth ? box_side[k]
                                       : crossing * int(CGAL::sign(cap_point_value<CGAL::Mpzf>(
                                                        plane, *cap.plane, origins_[k], directions_[k])));
    all_in_plane &= s == 0;
    side = fold_side(side, s);
  }
  return side;
}

int QuadBeam::beam_side_of(const FacePlane& plane, bool& cap_in_plane) const {
  // The beam's vertices: where the lines start (the near cap's points, or
  // the apex, or the origins), and the far cap's points.
  bool near_in_plane = false;
  int side = near_.plane ? cap_points_side(plane, near_, near_in_plane) : 0;
  if (!near_.plane && perspective_) side = fold_side(side, plane.side(apex()));
  for (int k = 0; k < 4 && !near_.plane && !perspective_; ++k) side = fold_side(side, plane.side(origins_[k]));
  if (side != kBoth) side = fold_side(side, cap_points_side(plane, far_, cap_in_plane));
  return side == kBoth ? 0 : side;
}

Separation QuadBeam::separate(const Vec3* corners, std::uint32_t count, const FacePlane* plane,
                              bool touching_cap) const {
  if (degenerate_) return Separation::none;
  // Beyond a cap; a polygon in the near cap's plane is apart too (the
  // lines leave that plane).
  for (const Cap* cap : {&far_, &near_}) {
    if (!cap->plane) continue;
    bool beyond = true, strictly = false;
    for (std::uint32_t v = 0; v < count && beyond; ++v) {
      const int s = cap->plane->side(corners[v]) * cap->inside;
      beyond = s <= 0;
      strictly |= s < 0;
    }
    if (beyond && (strictly || touching_cap || cap == &near_)) return Separation::cap;
  }
  const std::uint32_t edges = count == 2 ? 1 : count;
  for (std::uint32_t i = 0; i < edges; ++i) {
    const Vec3 e = corners[(i + 1) % count] - corners[i];
    if (e == Vec3(0)) continue;
    const std::array<int, 4> beam = beam_sides_of_edge_planes(e);
    for (int k = 0; k < 4; ++k) {
      if (beam[k] == 0) continue;
      const SidePlane p = spanned(origins_[k], directions_[k], e);
      bool apart = true;
      for (std::uint32_t v = 0; v < count && apart; ++v) apart = p.side(corners[v]) * beam[k] <= 0;
      if (apart) return Separation::edge;
    }
  }
  if (plane && far_.plane) {
    // The plane touches the beam in a face of it: a side face, which no
    // sight line crosses, or the cap itself, which they all end on.
    bool cap_in_plane = false;
    const int beam = beam_side_of(*plane, cap_in_plane);
    if (beam != 0 && (touching_cap || !cap_in_plane)) {
      bool apart = true;
      for (std::uint32_t v = 0; v < count && apart; ++v) apart = plane->side(corners[v]) * beam <= 0;
      if (apart) return Separation::face;
    }
  }
  return Separation::none;
}

}  // namespace faisceau
