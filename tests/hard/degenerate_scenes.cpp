#include "hard/degenerate_scenes.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include <glm/geometric.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "support/reference_ray_cast.h"

namespace faisceau::hard {
namespace {

// Deterministic choices: only mt19937_64's bits (the standard fixes them),
// never std:: distributions (their algorithms are the library's own). The
// fan's rim rounds std::cos and std::sin to 2^-7, so a libm differing in
// the last bit changes a scene only at an exact halfway point.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : bits_(seed) {}
  int between(int lo, int hi) { return lo + int(bits_() % std::uint64_t(hi - lo + 1)); }
  bool percent(int p) { return between(0, 99) < p; }
  // k / 2^bits for k in [lo, hi]: an exact binary fraction.
  double binary(int lo, int hi, int bits) { return std::ldexp(double(between(lo, hi)), -bits); }

 private:
  std::mt19937_64 bits_;
};

// Where the unit-scale construction goes: p' = scale p + offset.
struct Placement {
  const char* name;
  double scale;
  double offset;  // on each axis, with the signs below
};
// Base coordinates are multiples of 2^-10 below 2^6: exact under each.
const Placement kPlacements[] = {{"unit", 1, 0},
                                 {"translated 2^20", 1, 0x1p20},
                                 {"translated 2^30", 1, 0x1p30},
                                 {"scaled 2^-20", 0x1p-20, 0},
                                 {"scaled 2^20", 0x1p20, 0},
                                 {"scaled 2^-20, translated 2^20", 0x1p-20, 0x1p20},
                                 {"scaled 2^20, translated 2^30", 0x1p20, 0x1p30}};

// `x` moved by `ulps` representable doubles (towards +inf when positive).
double nudge(double x, int ulps) {
  for (int k = 0; k < std::abs(ulps); ++k) x = std::nextafter(x, ulps > 0 ? HUGE_VAL : -HUGE_VAL);
  return x;
}
Vec3 nudge(Vec3 p, int axis, int ulps) {
  p[axis] = nudge(p[axis], ulps);
  return p;
}

// A plane of the construction: o + u e1 + v e2 + w n (base coordinates).
struct Plane {
  const char* name;
  Vec3 e1, e2, n;
  int off_axis;       // the axis along which an ulp moves a point off the plane
  bool axis_aligned;  // off_axis is constant on it: quads stay planar even where u, v round
};
const Plane kPlanes[] = {{"facing", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, 2, true},
                         {"tilted", {1, 0, 0.25}, {0, 1, 0.125}, {0, 0, 1}, 2, false},
                         {"steep", {1, 0, 0}, {0, 0.125, 1}, {0, 1, 0}, 1, false},
                         {"edge-on", {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, 1, true}};

class Builder {
 public:
  Builder(Rng& rng, const Placement& placement, Vec3 signs, HardScene& scene, Vec3 eye, Vec3 look_at)
      : rng(rng), placement_(placement), signs_(signs), scene_(scene), eye_(eye), look_at_(look_at) {}

  Rng& rng;

  // Final doubles of a base point (exact).
  Vec3 place(const Vec3& base) const { return base * placement_.scale + signs_ * placement_.offset; }
  double scale() const { return placement_.scale; }

  // The current configuration's plane and origin.
  void set_plane(const Plane& plane, const Vec3& origin) {
    plane_ = plane;
    origin_ = origin;
  }
  const Plane& plane() const { return plane_; }
  Vec3 base(double u, double v, double w = 0) const { return origin_ + plane_.e1 * u + plane_.e2 * v + plane_.n * w; }
  Vec3 at(double u, double v, double w = 0) const { return place(base(u, v, w)); }
  Vec3 eye_base() const { return eye_; }
  Vec3 look_at_base() const { return look_at_; }

  void add(const std::string& what, std::vector<Polygon> polygons) {
    HardObject o;
    o.name = what + std::to_string(scene_.objects.size());
    o.polygons = std::move(polygons);
    o.culled = rng.percent(20);
    scene_.objects.push_back(std::move(o));
  }

  // A rectangle [u0, u1] x [v0, v1] of the plane at w, counter-clockwise.
  Polygon rect(double u0, double v0, double u1, double v1, double w = 0) const {
    return {at(u0, v0, w), at(u1, v0, w), at(u1, v1, w), at(u0, v1, w)};
  }

 private:
  Placement placement_;
  Vec3 signs_;
  HardScene& scene_;
  Vec3 eye_, look_at_;
  Plane plane_ = kPlanes[0];
  Vec3 origin_{0, 0, 0};
};

// The two triangles of a quad.
std::vector<Polygon> split(const Polygon& q) { return {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}; }

// A copy of `p` moved off its plane by `ulps` along `axis`, in each corner's
// own ulps: a quad stays one when that coordinate is the same at every
// corner (then it moves rigidly), otherwise it becomes two triangles.
std::vector<Polygon> lifted(const Polygon& p, int axis, int ulps) {
  bool constant = true;
  for (const Vec3& c : p) constant = constant && c[axis] == p[0][axis];
  Polygon moved;
  for (const Vec3& c : p) moved.push_back(nudge(c, axis, ulps));
  if (constant || moved.size() == 3) return {moved};
  return split(moved);
}

int random_ulps(Rng& rng) {
  const int magnitude[] = {1, 1, 2, 3, 4, 16};
  const int m = magnitude[rng.between(0, 5)];
  return rng.percent(50) ? m : -m;
}

// --- The configurations ------------------------------------------------------
// Each adds at most `budget` polygons (and at least one).

// Overlapping faces in one plane (exact coplanarity, an exact duplicate) and
// copies a few ulps off it.
void coplanar(Builder& b, int budget) {
  std::vector<Polygon> in_plane;
  const int n = b.rng.between(1, std::max(1, std::min(4, budget - 1)));
  for (int k = 0; k < n; ++k) {
    const double u0 = b.rng.binary(-12, 4, 3), v0 = b.rng.binary(-12, 4, 3);
    in_plane.push_back(b.rect(u0, v0, u0 + b.rng.binary(2, 12, 3), v0 + b.rng.binary(2, 12, 3)));
  }
  std::vector<Polygon> polygons = in_plane;
  int left = budget - n;
  if (left >= 1 && b.rng.percent(40)) {
    polygons.push_back(in_plane[b.rng.between(0, n - 1)]);
    --left;
  }
  while (left >= 2) {
    const Polygon& p = in_plane[b.rng.between(0, n - 1)];
    for (Polygon& q : lifted(p, b.plane().off_axis, random_ulps(b.rng))) polygons.push_back(q);
    left -= 2;
    if (b.rng.percent(50)) break;
  }
  b.add("coplanar", polygons);
}

// Projected edges exactly or nearly on one line: edges sharing a 3D line,
// edges in the sight plane of another edge (same projected line at another
// depth), nearly so by an ulp, and triangles sharing a vertex with edges
// an ulp apart in direction.
void collinear(Builder& b, int budget) {
  const double u0 = b.rng.binary(-12, 0, 3), v0 = b.rng.binary(-12, 0, 3);
  const double u1 = u0 + b.rng.binary(4, 12, 3), v1 = v0 + b.rng.binary(4, 12, 3);
  std::vector<Polygon> polygons = {b.rect(u0, v0, u1, v1)};
  // A neighbour on the line u = u1, its edge overlapping part of A's.
  if (budget >= 2) {
    const double w0 = v0 + b.rng.binary(-4, 4, 3), w1 = w0 + b.rng.binary(2, 10, 3);
    Polygon n = b.rect(u1, w0, u1 + b.rng.binary(2, 8, 3), w1);
    if (b.rng.percent(50)) {  // its corner an ulp off the line: a triangle
      polygons.push_back({nudge(n[0], 0, random_ulps(b.rng)), n[1], n[2]});
    } else {
      polygons.push_back(n);
    }
  }
  // A triangle behind or in front, with an edge in the sight plane of A's
  // bottom edge (the plane through it and the eye, or along the view
  // direction): exactly on A's projected edge line where the frame is exact.
  if (budget >= 3) {
    const Vec3 a = b.base(u0, v0), c = b.base(u1, v0);
    const bool ortho_like = b.rng.percent(50);
    const Vec3 d = ortho_like ? (b.look_at_base() - b.eye_base()) * 0.125 : (a - b.eye_base()) * 0.25;
    const double s0 = b.rng.binary(-2, 2, 2), s1 = b.rng.binary(3, 6, 2), t = b.rng.binary(-2, 2, 2);
    const Vec3 p = a + (c - a) * s0 + d * t, q = a + (c - a) * s1 + d * t;
    Polygon tri = {b.place(p), b.place(q), b.place(q + b.plane().e2 * b.rng.binary(-4, 4, 3) + d * 0.5)};
    if (tri[2] == tri[1]) tri[2] = b.place(q + b.plane().e2 * 0.5);
    if (b.rng.percent(50)) tri[1] = nudge(tri[1], b.rng.between(0, 2), random_ulps(b.rng));
    polygons.push_back(tri);
  }
  // Two triangles from one vertex whose edges differ in direction by ulps.
  if (budget >= 5) {
    const Vec3 apex = b.at(u0 - 1, v1);
    const Vec3 end = b.at(u0 - 0.25, v1);
    polygons.push_back({apex, end, b.at(u0 - 0.25, v1 + 0.25)});
    polygons.push_back({apex, b.at(u0 - 0.25, v1 - 0.25), nudge(end, b.plane().off_axis == 2 ? 1 : 2, random_ulps(b.rng))});
  }
  b.add("collinear", polygons);
}

// A mesh-like grid sharing edges and vertices exactly, a second grid of
// another subdivision on its top edge (T-junctions), and a few corners
// moved by an ulp in one of the faces sharing them (almost shared).
void shared(Builder& b, int budget) {
  const int cols = b.rng.between(1, 3), rows = b.rng.between(1, 2);
  // The top grid's vertices may round (a third of a cell): quads only where that keeps them planar.
  const bool triangles = !b.plane().axis_aligned || b.rng.percent(50);
  const double u0 = b.rng.binary(-12, 0, 3), v0 = b.rng.binary(-12, 0, 3), cell = b.rng.binary(2, 6, 3);
  std::vector<Polygon> polygons;
  auto add_cell = [&](double ua, double va, double ub, double vb) {
    const Polygon q = b.rect(ua, va, ub, vb);
    if (triangles) {
      for (const Polygon& t : split(q)) polygons.push_back(t);
    } else {
      polygons.push_back(q);
    }
  };
  const int per_cell = triangles ? 2 : 1;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols && int(polygons.size()) + per_cell <= budget; ++i)
      add_cell(u0 + i * cell, v0 + j * cell, u0 + (i + 1) * cell, v0 + (j + 1) * cell);
  // The top grid: cols + 1 cells over the same width, so its vertices fall
  // inside the edges below (exactly where the widths are binary).
  const int top = cols + 1;
  const double top_cell = cols * cell / top, v_top = v0 + rows * cell;
  for (int i = 0; i < top && int(polygons.size()) + per_cell <= budget; ++i)
    add_cell(u0 + i * top_cell, v_top, u0 + (i + 1) * top_cell, v_top + cell);
  if (polygons.empty()) polygons.push_back(split(b.rect(u0, v0, u0 + cell, v0 + cell))[0]);  // budget 1
  // Almost shared: only triangles may move a corner and stay planar.
  const int moves = triangles ? b.rng.between(0, 3) : 0;
  for (int m = 0; m < moves; ++m) {
    Polygon& t = polygons[b.rng.between(0, int(polygons.size()) - 1)];
    Vec3& c = t[b.rng.between(0, 2)];
    c = nudge(c, b.rng.between(0, 2), random_ulps(b.rng));
  }
  b.add("shared", polygons);
}

// Triangles around one vertex, the rim on a grid of 2^-7 (so neighbouring
// rim points may be nearly or exactly collinear with the centre), closed
// or open; maybe one triangle's copy of the centre an ulp away.
void fan(Builder& b, int budget) {
  const int n = b.rng.between(3, std::max(3, std::min(20, budget)));
  const double cu = b.rng.binary(-8, 8, 3), cv = b.rng.binary(-8, 8, 3), radius = b.rng.binary(2, 12, 3);
  const bool closed = b.rng.percent(60);
  const double sweep = closed ? 2 * M_PI : M_PI * b.rng.between(1, 6) / 4;
  std::vector<Vec3> rim;
  const int points = closed ? n : n + 1;
  for (int k = 0; k < points; ++k) {
    const double angle = sweep * k / n;
    rim.push_back(b.at(cu + std::round(radius * std::cos(angle) * 128) / 128,
                       cv + std::round(radius * std::sin(angle) * 128) / 128));
  }
  const Vec3 centre = b.at(cu, cv);
  std::vector<Polygon> polygons;
  for (int k = 0; k < n && int(polygons.size()) < budget; ++k)
    polygons.push_back({centre, rim[k], rim[(k + 1) % points]});
  if (b.rng.percent(40)) {
    Polygon& t = polygons[b.rng.between(0, int(polygons.size()) - 1)];
    t[0] = nudge(t[0], b.rng.between(0, 2), random_ulps(b.rng));
  }
  b.add("fan", polygons);
}

// Long thin triangles (width a few ulps up to 2^-20 of their length, in the
// final doubles) crossing each other and in front of or behind the plane.
void slivers(Builder& b, int budget) {
  const int n = b.rng.between(1, std::min(4, budget));
  std::vector<Polygon> polygons;
  for (int k = 0; k < n; ++k) {
    const double u0 = b.rng.binary(-12, 0, 3), v0 = b.rng.binary(-12, 12, 3), w = b.rng.binary(-2, 2, 3);
    const bool along_u = b.rng.percent(50);
    const double length = b.rng.binary(4, 16, 3);
    const Vec3 p = b.at(u0, v0, w), q = along_u ? b.at(u0 + length, v0, w) : b.at(u0, v0 + length, w);
    Vec3 apex = (p + q) * 0.5;  // exact: a binary midpoint
    const int axis = along_u ? (b.plane().off_axis == 1 ? 2 : 1) : 0;
    if (b.rng.percent(50)) {
      apex = nudge(apex, axis, b.rng.between(1, 8) * (b.rng.percent(50) ? 1 : -1));
    } else {  // 2^-20 .. 2^-36 of the length
      apex[axis] += std::ldexp(b.scale() * length, -b.rng.between(20, 36));
    }
    polygons.push_back({p, q, apex});
  }
  b.add("slivers", polygons);
}

// Sub-pixel triangles (2^-16 .. 2^-30 of the scene, on the corners and edges
// of a face or alone) and huge ones (2^10 .. 2^16 scene units, reaching far
// off screen and behind the eye).
void tiny_huge(Builder& b, int budget) {
  std::vector<Polygon> polygons;
  const double u0 = b.rng.binary(-8, 8, 3), v0 = b.rng.binary(-8, 8, 3);
  if (budget >= 3 && b.rng.percent(60)) polygons.push_back(b.rect(u0, v0, u0 + 0.5, v0 + 0.5));
  const int tiny = b.rng.between(1, std::max(1, std::min(3, budget - int(polygons.size()) - 1)));
  for (int k = 0; k < tiny; ++k) {
    const Vec3 corner = b.at(u0 + 0.5 * b.rng.between(0, 1), v0 + 0.25 * b.rng.between(0, 2), b.rng.binary(-1, 1, 3));
    const double d = std::ldexp(b.scale(), -b.rng.between(16, 30));
    Vec3 p = corner, q = corner;
    p[0] += d;
    q[1] += d;
    polygons.push_back({corner, p, q});
  }
  if (int(polygons.size()) < budget && b.rng.percent(50)) {  // huge ones hide much of the rest: not always
    const double big = std::ldexp(1.0, b.rng.between(10, 16));
    const double w = b.rng.binary(-8, 0, 2);
    polygons.push_back({b.at(-big, -big, w), b.at(big, -big / 2, w), b.at(b.rng.binary(-4, 4, 2), big, w)});
  }
  b.add("tiny_huge", polygons);
}

// Faces across the near plane and the plane of the eye: a floor reaching
// behind the eye, a face tilted through the near plane, a triangle with a
// corner exactly on the near plane (axis-aligned cameras), a face in a plane
// through the eye (seen edge-on) and one wholly behind the eye.
void near_plane(Builder& b, int budget, double near, bool axis_aligned) {
  const Vec3 eye = b.eye_base(), view = b.look_at_base() - eye;  // view: not unit
  std::vector<Polygon> all;
  {
    const double y = b.rng.binary(-12, -2, 3);
    all.push_back({b.place({-4, y, -6}), b.place({4, y, -6}), b.place(eye + Vec3(4, y - eye.y, 4)),
                   b.place(eye + Vec3(-4, y - eye.y, 4))});
  }
  {  // A triangle across the near plane: corners at depths near/2 and 3 near/2.
    const Vec3 unit = view / glm::length(view);  // exact only for axis-aligned cameras: a triangle stays planar
    const Vec3 c = eye + unit * near, side(near / 4, 0, 0), up(0, near / 4, 0);  // a fifth of the view or so
    all.push_back({b.place(c - side - up - unit * (near / 2)), b.place(c + side - up - unit * (near / 2)),
                   b.place(c + up + unit * (near / 2))});
  }
  if (axis_aligned) {  // view = (0, 0, -L): the near plane is z = eye.z - near
    const double z = eye.z - near;
    all.push_back({b.place({0.25, 0, z}), b.place({1, -0.5, z - 1}), b.place({1, 0.5, z - 1})});
  }
  {
    const Vec3 d1(b.rng.binary(-2, 2, 2), 0, -1), d2(0, 1, -b.rng.binary(1, 4, 2));
    all.push_back({b.place(eye + d1), b.place(eye + d1 + d2), b.place(eye + d1 * 2.0)});
  }
  all.push_back({b.place(eye - view * 0.5), b.place(eye - view * 0.5 + Vec3(1, 0, 0)),
                 b.place(eye - view * 0.5 + Vec3(0, 1, 0))});
  // Each with even odds, and at least one.
  const std::size_t chosen = std::size_t(b.rng.between(0, int(all.size()) - 1));
  std::vector<Polygon> polygons;
  for (std::size_t k = 0; k < all.size() && int(polygons.size()) < budget; ++k)
    if (k == chosen || b.rng.percent(50)) polygons.push_back(all[k]);
  b.add("near_plane", polygons);
}

// Faces piercing each other: a triangle through a quad, one touching it
// with a corner exactly in its plane, and two quads crossing in an X.
void interpenetrating(Builder& b, int budget) {
  const double u0 = b.rng.binary(-8, 0, 3), v0 = b.rng.binary(-8, 0, 3);
  std::vector<Polygon> polygons = {b.rect(u0, v0, u0 + 1, v0 + 1)};
  const double lo = -b.rng.binary(1, 4, 3), hi = b.rng.binary(0, 4, 3);  // hi = 0: touching
  if (budget >= 2)
    polygons.push_back({b.at(u0 + 0.25, v0 + 0.5, lo), b.at(u0 + 0.75, v0 + 0.25, hi), b.at(u0 + 0.75, v0 + 0.75, hi)});
  if (budget >= 4) {
    const double u = u0 + 1.5;
    polygons.push_back({b.at(u, v0, -0.25), b.at(u + 1, v0, 0.25), b.at(u + 1, v0 + 1, 0.25), b.at(u, v0 + 1, -0.25)});
    polygons.push_back({b.at(u, v0, 0.25), b.at(u + 1, v0, -0.25), b.at(u + 1, v0 + 1, -0.25), b.at(u, v0 + 1, 0.25)});
  }
  b.add("interpenetrating", polygons);
}

// Three bars each over the next at one end and under it at the other
// (the hard case's cycle, at a quarter of its size).
void cyclic(Builder& b, int budget) {
  const double q = 0.25, u0 = b.rng.binary(-8, 0, 3), v0 = b.rng.binary(-8, 0, 3);
  auto at = [&](double x, double y, double z) { return b.at(u0 + q * x, v0 + q * y, q * z); };
  b.add("cyclic", {{at(0, 0, 0), at(8, 0, 1), at(8, 1, 1), at(0, 1, 0)},
                   {at(6, 0, 0), at(7, 0, 0), at(7, 8, 1), at(6, 8, 1)},
                   {at(0, 0, 0.875), at(1, 0, 0.875), at(7, 7, 0), at(6, 7, 0)}});
}

// Concave faces, exactly planar at exact binary coordinates: arrowheads
// (quads with one reflex corner, the notch) and L-shaped hexagons, turned
// by quarter turns, stacked at heights w over one another (some at the
// same height, some a mirror image of the previous one across its edge,
// sharing it), maybe over a receiving rectangle: lit from the +w side,
// each shadows the ones under it, and they shadow and are shadowed by the
// other configurations.
void concave(Builder& b, int budget) {
  using Shape = std::vector<std::pair<double, double>>;  // (u, v) corners
  const int n = b.rng.between(2, std::max(2, std::min(5, budget - 1)));
  const double cu = b.rng.binary(-8, 8, 2), cv = b.rng.binary(-8, 8, 2);
  std::vector<Polygon> polygons;
  Shape previous;
  double w = 0;
  for (int k = 0; k < n; ++k) {
    Shape shape;
    if (k > 0 && b.rng.percent(25)) {  // the previous shape mirrored across its largest u: an edge or a tip shared
      double top = -HUGE_VAL;
      for (const auto& [u, v] : previous) top = std::max(top, u);
      for (auto it = previous.rbegin(); it != previous.rend(); ++it) shape.push_back({2 * top - it->first, it->second});
    } else {
      Shape local;
      if (b.rng.percent(50)) {  // tip (s, 0), wings (-s, +-h), the notch (d - s, 0) between
        const double s = b.rng.binary(8, 24, 3), half = b.rng.binary(4, 16, 3);
        const double d = b.rng.binary(1, int(2 * s * 8) - 1, 3);
        local = {{s, 0}, {-s, half}, {d - s, 0}, {-s, -half}};
      } else {  // an L: the rectangle a x c without its corner [inner_u, a] x [inner_v, c]
        const double a = b.rng.binary(8, 24, 3), c = b.rng.binary(8, 24, 3);
        const double inner_u = b.rng.binary(1, int(a * 8) - 1, 3), inner_v = b.rng.binary(1, int(c * 8) - 1, 3);
        local = {{0, 0}, {a, 0}, {a, inner_v}, {inner_u, inner_v}, {inner_u, c}, {0, c}};
        for (auto& [u, v] : local) u -= a / 2, v -= c / 2;
      }
      const int turn = b.rng.between(0, 3);
      const double ou = cu + b.rng.binary(-8, 8, 3), ov = cv + b.rng.binary(-8, 8, 3);
      for (auto [u, v] : local) {
        for (int t = 0; t < turn; ++t) std::tie(u, v) = std::make_pair(-v, u);
        shape.push_back({ou + u, ov + v});
      }
      if (b.rng.percent(50)) std::reverse(shape.begin(), shape.end());  // the other orientation (culled objects)
    }
    if (k > 0 && !b.rng.percent(25)) w += b.rng.binary(1, 8, 3);  // else the same height: coplanar
    Polygon p;
    for (const auto& [u, v] : shape) p.push_back(b.at(u, v, w));
    polygons.push_back(p);
    previous = shape;
  }
  if (int(polygons.size()) < budget && b.rng.percent(50)) {
    const double below = -b.rng.binary(2, 8, 3);
    polygons.push_back(b.rect(cu - 4, cv - 4, cu + 4, cv + 4, below));
  }
  b.add("concave", polygons);
}

// --- Lights --------------------------------------------------------------------

using IK = CGAL::Epick;  // exact predicates on double input
IK::Point_3 point3(const Vec3& p) { return {p.x, p.y, p.z}; }

// A point light for the scene so far, in final doubles: anywhere in front
// of the construction, or on an exact degeneracy of one of its faces,
// checked with exact predicates on the final doubles (a construction that
// rounded is tried again, up to a few times, then the light goes anywhere):
//  - "plane": in the plane of a face (maybe on the face itself);
//  - "edge": on the line of an edge (beyond an end, at its midpoint, or at
//    a corner);
//  - "above": exactly above a corner (the same two coordinates, the third,
//    the axis of the face's normal, moved towards the eye's side mostly).
std::pair<Vec3, const char*> light(Builder& b, const HardScene& h) {
  const char* const kinds[] = {"anywhere", "plane", "edge", "above"};
  const int kind = b.rng.percent(40) ? 0 : b.rng.between(1, 3);
  for (int attempt = 0; kind > 0 && attempt < 8; ++attempt) {
    const HardObject& o = h.objects[b.rng.between(0, int(h.objects.size()) - 1)];
    const Polygon& f = o.polygons[b.rng.between(0, int(o.polygons.size()) - 1)];
    const int i = b.rng.between(0, int(f.size()) - 1);
    const Vec3 a = f[i], c = f[(i + 1) % f.size()], d = f[(i + 2) % f.size()];
    if (kind == 1) {
      const double weights[] = {-1, -0.5, 0.25, 0.5, 1.5, 2};
      const Vec3 l = a + (c - a) * weights[b.rng.between(0, 5)] + (d - a) * weights[b.rng.between(0, 5)];
      if (!CGAL::collinear(point3(a), point3(c), point3(d)) &&
          CGAL::orientation(point3(a), point3(c), point3(d), point3(l)) == CGAL::COPLANAR)
        return {l, kinds[kind]};
    } else if (kind == 2) {
      const double along[] = {-1, -0.5, 0, 0.5, 1.5, 2};
      const Vec3 l = a + (c - a) * along[b.rng.between(0, 5)];
      if (a != c && CGAL::collinear(point3(a), point3(c), point3(l))) return {l, kinds[kind]};
    } else {
      const Vec3 n = glm::cross(c - a, d - a);
      if (n == Vec3(0, 0, 0)) continue;
      const int axis = std::abs(n.x) >= std::abs(n.y) && std::abs(n.x) >= std::abs(n.z) ? 0
                       : std::abs(n.y) >= std::abs(n.z)                                 ? 1
                                                                                        : 2;
      const double eye_side = h.eye[axis] >= a[axis] ? 1 : -1;
      Vec3 l = a;
      l[axis] += (b.rng.percent(75) ? eye_side : -eye_side) * b.rng.binary(2, 16, 2) * b.scale();
      if (l[axis] != a[axis]) return {l, kinds[kind]};
    }
  }
  return {b.place({b.rng.binary(-24, 24, 2), b.rng.binary(-24, 24, 2), b.rng.binary(2, 24, 2)}), kinds[0]};
}

}  // namespace

DegenerateScene degenerate_scene(std::uint64_t seed) {
  Rng rng(seed);
  DegenerateScene out;
  out.seed = seed;
  HardScene& h = out.scene;

  const int sizes[][2] = {{64, 48}, {80, 60}, {96, 72}, {128, 96}, {160, 120}};
  const int size = rng.between(0, 4);
  h.width = sizes[size][0];
  h.height = sizes[size][1];
  const Placement& placement = kPlacements[rng.percent(30) ? 0 : rng.between(1, 6)];
  const Vec3 signs(rng.percent(50) ? 1 : -1, rng.percent(50) ? 1 : -1, rng.percent(50) ? 1 : -1);

  h.ortho = rng.percent(35);
  const bool axis_aligned = rng.percent(50);
  const double distance = rng.between(2, 4) * 2.0;
  Vec3 eye(0, 0, distance), look_at(0, 0, 0);
  if (!axis_aligned) {
    eye.x = rng.binary(-8, 8, 2);
    eye.y = rng.binary(-8, 8, 2);
    look_at = {rng.binary(-2, 2, 2), rng.binary(-2, 2, 2), 0};
  }
  const double near_choices[] = {0x1p-6, 0x1p-3, 0.5, 1};
  const double near = near_choices[rng.between(0, 3)];
  const double fovs[] = {30, 45, 60, 90};
  h.fov = fovs[rng.between(0, 3)];
  h.view_height = rng.between(4, 8);

  Builder b(rng, placement, signs, h, eye, look_at);
  h.eye = b.place(eye);
  h.look_at = b.place(look_at);
  h.near = near * placement.scale;
  h.view_height *= placement.scale;

  out.name = std::string(h.ortho ? "orthographic" : "perspective") + (axis_aligned ? " axis-aligned " : " oblique ") +
             std::to_string(h.width) + "x" + std::to_string(h.height) + ", " + placement.name + ":";

  if (rng.percent(50)) {
    b.set_plane(kPlanes[0], {0, 0, -2.5});
    b.add("backdrop", {b.rect(-8, -8, 8, 8)});
    out.name += " backdrop";
  }
  using Configuration = std::function<void(Builder&, int)>;
  const std::pair<const char*, Configuration> configurations[] = {
      {"coplanar", coplanar},
      {"collinear", collinear},
      {"shared", shared},
      {"fan", fan},
      {"slivers", slivers},
      {"tiny_huge", tiny_huge},
      {"near_plane", [&](Builder& b, int budget) { near_plane(b, budget, near, axis_aligned); }},
      {"interpenetrating", interpenetrating},
      {"cyclic", cyclic}};
  const int target = rng.between(4, 40);
  while (int(h.polygon_count()) < target) {
    const int budget = target - int(h.polygon_count());
    const auto& [name, build] = configurations[rng.between(0, 8)];
    if (std::string(name) == "cyclic" && budget < 3) continue;
    const Plane& plane = kPlanes[rng.between(0, 3)];
    Vec3 origin(rng.binary(-6, 6, 2), rng.binary(-6, 6, 2), rng.binary(-6, 4, 2));
    if (std::string(plane.name) == "edge-on") origin.y = eye.y;  // through the eye
    b.set_plane(plane, origin);
    build(b, budget);
    out.name += std::string(" ") + name + "(" + plane.name + ")";
  }

  // The concave configuration and the lights draw from a stream of their
  // own: the configurations above, and a seed's scene without either, are
  // what they were before these existed.
  Rng more(seed ^ 0x9e3779b97f4a7c15u);
  Builder extra(more, placement, signs, h, eye, look_at);
  if (more.percent(50)) {
    const Plane& plane = kPlanes[more.between(0, 3)];
    Vec3 origin(more.binary(-6, 6, 2), more.binary(-6, 6, 2), more.binary(-6, 4, 2));
    if (std::string(plane.name) == "edge-on") origin.y = eye.y;
    extra.set_plane(plane, origin);
    concave(extra, kConcaveBudget);
    out.name += std::string(" concave(") + plane.name + ")";
  }
  if (has_lights(seed)) {
    const int lights = more.between(1, 2);
    out.name += " lights(";
    for (int k = 0; k < lights; ++k) {
      const auto [position, kind] = light(extra, h);
      h.lights.push_back(position);
      out.name += std::string(k ? ", " : "") + kind;
    }
    out.name += ")";
  }
  return out;
}

DegeneracyCount& DegeneracyCount::operator+=(const DegeneracyCount& o) {
  collinear += o.collinear;
  coplanar += o.coplanar;
  edge_on += o.edge_on;
  collinear_tested += o.collinear_tested;
  coplanar_tested += o.coplanar_tested;
  light_coplanar += o.light_coplanar;
  light_collinear += o.light_collinear;
  light_above += o.light_above;
  return *this;
}

DegeneracyCount count_degeneracies(const Scene& scene, const reference::ReferenceRayCast& ray) {
  using EK = CGAL::Epeck;
  using IK = CGAL::Epick;  // exact predicates on double input
  using reference::ET;
  DegeneracyCount count;

  // Distinct corners, and each face's corners as indices into them.
  std::map<std::tuple<double, double, double>, int> index_of;
  std::vector<Vec3> points;
  std::vector<std::vector<int>> faces;
  for (const Face& f : scene.faces) {
    std::vector<int> corners;
    for (std::uint32_t k = 0; k < f.corner_count; ++k) {
      const Vec3& p = scene.corner(f, k);
      const auto [it, fresh] = index_of.emplace(std::make_tuple(p.x, p.y, p.z), int(points.size()));
      if (fresh) points.push_back(p);
      corners.push_back(it->second);
    }
    faces.push_back(std::move(corners));
  }
  const ET near(scene.camera.near);
  std::vector<bool> projected(points.size());
  std::vector<EK::Point_2> screen(points.size());
  std::vector<IK::Point_3> space;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const reference::EV3 p = reference::exact3(points[i]);
    projected[i] = ray.depth(p) >= near;
    if (projected[i]) {
      const reference::ExactPoint s = ray.project(p);
      screen[i] = EK::Point_2(EK::FT(s.x), EK::FT(s.y));
    }
    space.emplace_back(points[i].x, points[i].y, points[i].z);
  }

  std::set<std::pair<int, int>> edges;
  for (const std::vector<int>& f : faces)
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int a = f[k], c = f[(k + 1) % f.size()];
      if (a != c && projected[a] && projected[c]) edges.insert(std::minmax(a, c));
    }
  for (const auto& [a, c] : edges) {
    if (screen[a] == screen[c]) continue;
    for (std::size_t v = 0; v < points.size(); ++v) {
      if (int(v) == a || int(v) == c || !projected[v]) continue;
      ++count.collinear_tested;
      if (CGAL::orientation(screen[a], screen[c], screen[v]) == CGAL::COLLINEAR) ++count.collinear;
    }
  }

  std::set<std::pair<int, int>> all_edges;  // with ends behind the near plane too
  for (const std::vector<int>& f : faces)
    for (std::size_t k = 0; k < f.size(); ++k)
      if (f[k] != f[(k + 1) % f.size()]) all_edges.insert(std::minmax(f[k], f[(k + 1) % f.size()]));
  for (const PointLight& light : scene.lights) {
    const IK::Point_3 l(light.position.x, light.position.y, light.position.z);
    for (const auto& [a, c] : all_edges)
      if (CGAL::collinear(space[a], space[c], l)) ++count.light_collinear;
    for (const Vec3& p : points) {
      const int same = (p.x == light.position.x) + (p.y == light.position.y) + (p.z == light.position.z);
      if (same == 2) ++count.light_above;
    }
  }

  const reference::ContractFrame& frame = ray.frame();
  const IK::Point_3 eye(frame.eye.x, frame.eye.y, frame.eye.z);
  for (const std::vector<int>& f : faces) {
    // The first three corners not on one line.
    int third = -1;
    for (std::size_t k = 2; k < f.size() && third < 0; ++k)
      if (!CGAL::collinear(space[f[0]], space[f[1]], space[f[k]])) third = f[k];
    if (third < 0) continue;
    const IK::Point_3 &A = space[f[0]], &B = space[f[1]], &C = space[third];
    for (const PointLight& light : scene.lights)
      if (CGAL::orientation(A, B, C, IK::Point_3(light.position.x, light.position.y, light.position.z)) ==
          CGAL::COPLANAR)
        ++count.light_coplanar;
    for (std::size_t v = 0; v < points.size(); ++v) {
      if (std::find(f.begin(), f.end(), int(v)) != f.end()) continue;
      ++count.coplanar_tested;
      if (CGAL::orientation(A, B, C, space[v]) == CGAL::COPLANAR) ++count.coplanar;
    }
    if (!frame.orthographic) {
      if (CGAL::orientation(A, B, C, eye) == CGAL::COPLANAR) ++count.edge_on;
    } else {
      // (B - A) x (C - A) . f == 0, exactly.
      const reference::EV3 a = reference::exact3(points[f[0]]);
      const reference::EV3 n = reference::cross(reference::exact3(points[f[1]]) - a, reference::exact3(points[third]) - a);
      if (reference::dot(n, reference::exact3(frame.f)) == 0) ++count.edge_on;
    }
  }
  return count;
}

}  // namespace faisceau::hard
