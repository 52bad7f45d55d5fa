// The scene grid (beams/scene_grid.h): building it, the conservative tests
// of a box against a segment or a beam, and the walks.
//
// Why no face and no cell is lost:
// - The walls are stored doubles, and a face is binned by comparing its
//   bounding box (exact: min and max of its corners) with those very walls,
//   so it is listed in every cell whose closed box meets its box. No margin
//   is needed there: nothing is rounded between the face's corners and the
//   comparison (a computed index is only a first guess, corrected against
//   the walls).
// - Segments and beams are tested against boxes with affine forms
//   F(x) = n·(x - O) and limits lower <= F <= upper that hold on the whole
//   segment or beam; the exact F (on the input doubles) is within the
//   computed one plus a slack proven from the rounding errors (make_form),
//   and a box is skipped only if F is certainly beyond a limit on all of
//   it. The normals and limits, the clipped extent of a segment and its
//   first point are computed in interval arithmetic (CGAL::Interval_nt),
//   so they enclose the exact values; the decision of which side of a
//   plane is inside is exact (det_sign: intervals, then Epeck). The forms
//   are the separating axes of the two convex shapes (the box's axes are
//   the bounds): the tests are exact but for that slack.
// - The segment walk visits, from the cells around the segment's first
//   point in the grid, the forward face neighbours (one step up on an axis
//   the segment moves up, down where it moves down) that pass the test.
//   Every cell C the exact segment touches is reached: at the first
//   parameter where the segment is in C, it is on a backward wall of C
//   (one it crosses inward), so the face neighbour across that wall
//   contains the same point and is touched no later; by induction, C has a
//   chain of forward steps from a first cell. Edges and corners need no
//   diagonal step: a segment through an edge touches the closed cells
//   around it, face neighbours included.
//   Order: by the (rounded) parameter where the line enters the cell, then
//   by the forward rank; a predecessor's key is never larger, because
//   rounding is monotone, so it comes first, and a cell is queued once.
#include "beams/scene_grid.h"

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <stdexcept>

#include "gmap/exact.h"

namespace faisceau {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The unit roundoff: a rounded operation errs by at most kUnit times its
// result, away from underflow.
constexpr double kUnit = 0x1p-53;
// Absolute slack for underflow: an operation that underflows errs by at
// most 2^-1075; a slack below sums far fewer than 2^15 of them.
constexpr double kUnderflow = 0x1p-1060;

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// ---- Conservative affine forms --------------------------------------------

// lower <= F(x) = n·(x - O) <= upper holds on all of a segment or a beam.
// O is the shape's origin, shared by its forms so that a box is made
// relative to it once; the exact normal n is known to within `error` per
// component (see make_form); lower and upper bound the exact limits (they
// may be infinite).
struct LinearForm {
  Vec3 normal{0, 0, 0}, error{0, 0, 0};
  double lower = -kInf, upper = kInf;
};

// The form whose exact normal is within [lo, hi] componentwise. Over a box,
// F is computed per axis at the end that minimises (maximises) n_c·w,
// w = x - O, and summed. For each term, |computed - exact| <=
// (|n - n_c| + 4u|n_c|)·|w|: the exact normal is within rad of the
// midpoint n_c used, fl(x - O) and the product round twice, and the two
// additions of the sum add at most 2u of each term. error_i takes 8u|n_c|
// and rad·(1 + 8u) so that the rounding of the slack sum itself, of rad,
// and of |w| against the exact |w|, are covered as well; the limits move
// out by 4u so that adding the slack to them cannot round inward. Every
// step only overestimates under upward rounding too, so it may run inside
// a Protect_FPU_rounding scope.
LinearForm make_form(const Vec3& lo, const Vec3& hi, double lower, double upper) {
  LinearForm f;
  f.lower = lower - 4 * kUnit * std::fabs(lower) - kUnderflow;
  f.upper = upper + 4 * kUnit * std::fabs(upper) + kUnderflow;
  for (int i = 0; i < 3; ++i) {
    const double mid = lo[i] / 2 + hi[i] / 2;
    const double rad = std::max(hi[i] - mid, mid - lo[i]);
    f.normal[i] = mid;
    f.error[i] = rad * (1 + 8 * kUnit) + 8 * kUnit * std::fabs(mid);
  }
  return f;
}

// A box as x - O at its two ends, and the larger |x - O| per axis.
struct RelativeBox {
  Vec3 lo, hi, magnitude;
};

RelativeBox relative(const GridBox& b, const Vec3& origin) {
  const Vec3 lo = b.lo - origin, hi = b.hi - origin;
  return {lo, hi, glm::max(glm::abs(lo), glm::abs(hi))};
}

// Certainly outside [lower, upper] on all of the box. (NaN from overflow: false.)
bool beyond(const LinearForm& f, const RelativeBox& b) {
  double low = 0, high = 0, slack = kUnderflow;
  for (int i = 0; i < 3; ++i) {
    const double pl = f.normal[i] * b.lo[i], ph = f.normal[i] * b.hi[i];
    low += std::min(pl, ph);
    high += std::max(pl, ph);
    slack += f.error[i] * b.magnitude[i];
  }
  return low > f.upper + slack || high < f.lower - slack;
}

bool boxes_meet(const GridBox& a, const GridBox& b) {
  for (int i = 0; i < 3; ++i)
    if (a.hi[i] < b.lo[i] || b.hi[i] < a.lo[i]) return false;
  return true;
}

// ---- Interval arithmetic and exact signs ----------------------------------

using Interval = CGAL::Interval_nt<false>;  // only inside a Protect_FPU_rounding<true> scope
using IVec = std::array<Interval, 3>;

IVec ivec(const Vec3& v) { return {Interval(v.x), Interval(v.y), Interval(v.z)}; }
IVec isub(const IVec& a, const IVec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
IVec icross(const IVec& a, const IVec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Interval idot(const IVec& a, const IVec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 lows(const IVec& v) { return {v[0].inf(), v[1].inf(), v[2].inf()}; }
Vec3 highs(const IVec& v) { return {v[0].sup(), v[1].sup(), v[2].sup()}; }

// head - tail, as the exact difference of two double vectors.
struct Diff {
  Vec3 head, tail;
};

IVec idiff(const Diff& d) { return isub(ivec(d.head), ivec(d.tail)); }

// The sign of det[u, v, w], exactly: intervals decide almost always, Epeck
// the rest (a zero, or a point within rounding of the plane).
int det_sign(const Diff& u, const Diff& v, const Diff& w) {
  {
    CGAL::Protect_FPU_rounding<true> upward;
    const Interval d = idot(icross(idiff(u), idiff(v)), idiff(w));
    if (d.inf() > 0) return 1;
    if (d.sup() < 0) return -1;
  }
  const auto exact = [](const Diff& d) {
    return ExactVector3(d.head.x, d.head.y, d.head.z) - ExactVector3(d.tail.x, d.tail.y, d.tail.z);
  };
  return int(CGAL::sign(CGAL::determinant(exact(u), exact(v), exact(w))));
}

// ---- Segments --------------------------------------------------------------

// The part inside the grid's box of {origin + t·D : t0 <= t <= t1}, D the
// exact direction `dir`, prepared for the walk.
struct SegmentShape {
  bool misses = false;
  Vec3 origin{0, 0, 0}, direction{0, 0, 0};  // direction: D rounded, for the walk order only
  GridBox extent;                            // contains the clipped exact segment
  GridBox start;                             // contains its first point
  std::array<LinearForm, 3> sides;           // F = 0 on the exact line, O = origin
};

SegmentShape prepare_segment(const Vec3& origin, const Diff& dir, double t0, double t1, const GridBox& grid) {
  SegmentShape s;
  s.origin = origin;
  s.direction = dir.head - dir.tail;  // its signs are exact: x - y rounds to 0 only if x == y
  if (!finite(origin) || !finite(dir.head) || !finite(dir.tail) || !std::isfinite(t0) || !(t0 <= t1)) {
    s.misses = true;
    return s;
  }
  {
    CGAL::Protect_FPU_rounding<true> upward;
    const IVec o = ivec(origin), d = idiff(dir);
    // Bounds of the parameters where the exact line enters and leaves the
    // grid's box, clipped to [t0, t1].
    double enter_lo = t0, enter_hi = t0, leave_hi = t1;
    bool moves = false;
    for (int i = 0; i < 3; ++i) {
      if (s.direction[i] == 0) {
        if (origin[i] < grid.lo[i] || origin[i] > grid.hi[i]) s.misses = true;
        continue;
      }
      moves = true;
      const bool up = s.direction[i] > 0;
      const Interval enter = (Interval(up ? grid.lo[i] : grid.hi[i]) - o[i]) / d[i];
      const Interval leave = (Interval(up ? grid.hi[i] : grid.lo[i]) - o[i]) / d[i];
      enter_lo = std::max(enter_lo, enter.inf());
      enter_hi = std::max(enter_hi, enter.sup());
      leave_hi = std::min(leave_hi, leave.sup());
    }
    if (!moves) enter_lo = enter_hi = leave_hi = t0;  // a point
    if (s.misses || enter_lo > leave_hi) {
      s.misses = true;
      return s;
    }
    // The first point's parameter is at most the exact exit, so below leave_hi.
    const Interval first(enter_lo, std::min(enter_hi, leave_hi)), all(enter_lo, leave_hi);
    for (int i = 0; i < 3; ++i) {
      const Interval p = o[i] + first * d[i], e = o[i] + all * d[i];
      s.start.lo[i] = p.inf();
      s.start.hi[i] = p.sup();
      s.extent.lo[i] = e.inf();
      s.extent.hi[i] = e.sup();
    }
    // Projected on the plane of axes i and j, the line is d_i (x_j - o_j) - d_j (x_i - o_i) = 0.
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      IVec n;
      n[i] = -d[j];
      n[j] = d[i];
      n[k] = Interval(0);
      s.sides[i] = make_form(lows(n), highs(n), 0, 0);
    }
  }
  return s;
}

// False only if the exact segment certainly misses the closed box (the
// separating axes of a segment and a box: the box's 3 axes, and the 3
// crosses of the segment with them, which are the projected lines).
bool may_touch(const SegmentShape& s, const GridBox& box) {
  if (!boxes_meet(s.extent, box)) return false;
  const RelativeBox b = relative(box, s.origin);
  for (const LinearForm& side : s.sides)
    if (beyond(side, b)) return false;
  return true;
}

bool walk_segment(const SceneGrid& grid, const SegmentShape& s, IndexVisitor visit) {
  if (s.misses || grid.cell_count() == 0) return true;
  std::array<int, 3> step;
  for (int i = 0; i < 3; ++i) step[i] = s.direction[i] > 0 ? 1 : s.direction[i] < 0 ? -1 : 0;
  struct Pending {
    double t;   // where the line (rounded) enters the cell
    long rank;  // sum of step_i · index_i: larger than any backward neighbour's
    std::uint32_t cell;
    std::array<int, 3> at;
  };
  const auto later = [](const Pending& a, const Pending& b) { return a.t > b.t || (a.t == b.t && a.rank > b.rank); };
  std::vector<Pending> heap;  // the frontier: at most a few cells
  const auto push = [&](const std::array<int, 3>& at) {
    const std::uint32_t id = grid.cell_id(at[0], at[1], at[2]);
    for (const Pending& p : heap)
      if (p.cell == id) return;
    if (!may_touch(s, grid.range_box({at[0], at[0], at[1], at[1], at[2], at[2]}))) return;
    Pending p{-kInf, 0, id, at};
    for (int i = 0; i < 3; ++i) {
      if (step[i] == 0) continue;
      const double wall = grid.wall(i, step[i] > 0 ? at[i] : at[i] + 1);
      p.t = std::max(p.t, (wall - s.origin[i]) / s.direction[i]);
      p.rank += long(step[i]) * at[i];
    }
    heap.push_back(p);
    std::push_heap(heap.begin(), heap.end(), later);
  };
  const std::array<int, 6> r = grid.cell_range(s.start);
  for (int z = r[4]; z <= r[5]; ++z)
    for (int y = r[2]; y <= r[3]; ++y)
      for (int x = r[0]; x <= r[1]; ++x) push({x, y, z});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const Pending c = heap.back();
    heap.pop_back();
    if (!visit(c.cell)) return false;
    for (int i = 0; i < 3; ++i) {
      std::array<int, 3> next = c.at;
      next[i] += step[i];
      if (step[i] != 0 && next[i] >= 0 && next[i] < grid.dim(i)) push(next);
    }
  }
  return true;
}

// ---- Beams -----------------------------------------------------------------

// A beam as forms and a box, all containing it: its faces' planes, and the
// separating axes of its edges with the box's edges (with the box's own
// axes, the bounds, that is the whole separating-axis test, exact up to
// the slack). The edge axes only thin the cells along the beam's edges, so
// they are tested on single cells and faces only.
struct BeamShape {
  Vec3 origin{0, 0, 0};  // O of every form: the apex, or the first corner
  std::vector<LinearForm> planes, edge_axes;
  GridBox bounds;
  int axis = 0;  // the slab axis
  // The beam as the hull of points and rays (from a point, to infinity),
  // and every segment between two points: its edges are among these.
  std::vector<Vec3> points;
  std::vector<std::pair<Vec3, Vec3>> segments, rays;  // (a, b); (origin, direction)
  // No direction the beam goes to infinity along is parallel to the slabs
  // (the rays' directions all go the same way along the slab axis, or
  // orthographic, d crosses the slabs): the part in a slab is bounded.
  bool slabs_bounded = true;
};

bool may_meet(const BeamShape& s, const GridBox& box, bool single) {
  if (!boxes_meet(s.bounds, box)) return false;
  const RelativeBox b = relative(box, s.origin);
  for (const LinearForm& plane : s.planes)
    if (beyond(plane, b)) return false;
  if (single)
    for (const LinearForm& axis : s.edge_axes)
      if (beyond(axis, b)) return false;
  return true;
}

// A box around the part of the beam between walls w0 <= w1 of the slab
// axis, or an empty box (lo > hi) if there is none: the bounding box of
// the vertices of that part, which are points of the beam inside the slab
// and crossings of its edges with the walls, if that part is bounded (else
// the whole slab). Which of those exist is decided exactly (comparisons of
// doubles, and signs of quotients); where they are is rounded, by at most
// 16u of the largest coordinate involved (a + t·(b - a) with t rounded
// twice), so the box is widened by 2^-40 of it.
GridBox slab_box(const BeamShape& s, double w0, double w1) {
  const int k = s.axis;
  GridBox b{Vec3(kInf), Vec3(-kInf)};
  double magnitude = std::max(std::fabs(w0), std::fabs(w1));
  const auto involve = [&](const Vec3& p) {
    magnitude = std::max({magnitude, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  };
  const auto add = [&](const Vec3& p) {
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
    involve(p);
  };
  if (!s.slabs_bounded) return {Vec3(-kInf), Vec3(kInf)};
  for (const Vec3& p : s.points)
    if (w0 <= p[k] && p[k] <= w1) add(p);
  for (const auto& [a, e] : s.segments)
    for (const double w : {w0, w1})
      if (a[k] != e[k] && std::min(a[k], e[k]) <= w && w <= std::max(a[k], e[k])) {
        involve(a);
        add(a + (w - a[k]) / (e[k] - a[k]) * (e - a));
      }
  for (const auto& [o, d] : s.rays)
    for (const double w : {w0, w1}) {
      const double t = (w - o[k]) / d[k];  // d[k] != 0: slabs_bounded
      if (!(t >= 0)) continue;
      const Vec3 p = o + t * d;
      if (!finite(p)) return {Vec3(-kInf), Vec3(kInf)};  // overflow: give up the bound
      involve(o);
      add(p);
    }
  if (b.lo.x > b.hi.x) return b;
  const double margin = 0x1p-40 * magnitude;
  b.lo -= margin;
  b.hi += margin;
  return b;
}

// The plane through `origin` spanned by u and v; F(x) = det[u, v, x - origin].
struct PlaneSpan {
  Vec3 origin;
  Diff u, v;
};

BeamShape prepare_beam(const ConvexBeam& beam) {
  const std::vector<Vec3>& c = beam.polygon;
  const std::size_t n = c.size();
  if (n < 3) throw std::invalid_argument("ConvexBeam: a polygon needs at least 3 corners");
  bool ok = finite(beam.apex) && finite(beam.direction);
  for (const Vec3& p : c) ok &= finite(p);
  if (!ok) throw std::invalid_argument("ConvexBeam: a coordinate is not finite");
  const bool ortho = beam.orthographic, front = beam.extent == BeamExtent::front;
  const Vec3& d = beam.direction;
  const Vec3 zero(0, 0, 0);
  BeamShape s;
  s.origin = ortho ? c[0] : beam.apex;

  // The beam's generators.
  if (ortho) {
    s.points = c;
    for (const Vec3& p : c) {
      s.rays.push_back({p, -d});
      if (!front) s.rays.push_back({p, d});
    }
  } else {
    s.points = {beam.apex};
    if (front)
      s.points.insert(s.points.end(), c.begin(), c.end());
    else
      for (const Vec3& p : c) s.rays.push_back({beam.apex, p - beam.apex});
  }
  for (std::size_t i = 0; i < s.points.size(); ++i)
    for (std::size_t j = i + 1; j < s.points.size(); ++j) s.segments.push_back({s.points[i], s.points[j]});

  // Side planes: through the apex and an edge, or through an edge along d.
  // Inside is the side of the other corners; an edge whose other corners
  // are on both sides (a polygon not convex) or all on its plane gives no
  // plane. Every plane kept has the whole beam inside: the apex (or d) on
  // it, every corner inside or on it, exactly.
  std::vector<std::pair<PlaneSpan, int>> sides;  // span, sign making inside F <= 0
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = c[k];
    const Vec3& q = c[(k + 1) % n];
    if (p == q) continue;
    const PlaneSpan span =
        ortho ? PlaneSpan{p, {q, p}, {d, zero}} : PlaneSpan{beam.apex, {p, beam.apex}, {q, beam.apex}};
    bool plus = false, minus = false;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == k || j == (k + 1) % n) continue;
      const int side = det_sign(span.u, span.v, {c[j], span.origin});
      plus |= side > 0;
      minus |= side < 0;
    }
    if (plus != minus) sides.push_back({span, plus ? -1 : 1});
  }
  // The polygon's normal, from the corners spanning the largest triangle
  // with corner 0 (doubles only choose).
  std::size_t b = 1, e = 2;
  double best = -1;
  for (std::size_t i = 1; i + 1 < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double area = glm::length(glm::cross(c[i] - c[0], c[j] - c[0]));
      if (area > best) best = area, b = i, e = j;
    }

  {
    CGAL::Protect_FPU_rounding<true> upward;
    const IVec o = ivec(s.origin);
    std::vector<IVec> rays;
    for (const auto& r : s.rays) rays.push_back(ivec(r.second));
    // The range of n·(x - O) over the beam's points, to infinity along its
    // rays but `skip` (one on which it is 0 exactly, which an interval
    // cannot show; `every`: all are).
    constexpr std::size_t every = std::numeric_limits<std::size_t>::max();
    const auto extent = [&](const IVec& nv, std::size_t skip, std::vector<LinearForm>& out) {
      if (lows(nv) == zero && highs(nv) == zero) return;
      double lo = kInf, hi = -kInf;
      for (const Vec3& p : s.points) {
        const Interval v = idot(nv, isub(ivec(p), o));
        lo = std::min(lo, v.inf());
        hi = std::max(hi, v.sup());
      }
      for (std::size_t r = 0; r < rays.size() && skip != every; ++r) {
        if (r == skip) continue;
        const Interval v = idot(nv, rays[r]);
        if (v.sup() > 0) hi = kInf;
        if (v.inf() < 0) lo = -kInf;
      }
      if (lo > -kInf || hi < kInf) out.push_back(make_form(lows(nv), highs(nv), lo, hi));
    };
    for (const auto& [span, sign] : sides) {
      // sign·n·(x - o) <= 0, so sign·n·(x - O) <= sign·n·(o - O).
      IVec nv = icross(idiff(span.u), idiff(span.v));
      if (sign < 0) nv = {-nv[0], -nv[1], -nv[2]};
      s.planes.push_back(make_form(lows(nv), highs(nv), -kInf, idot(nv, isub(ivec(span.origin), o)).sup()));
    }
    // Along the polygon's normal: the front part is between the apex (or
    // infinitely far) and the corners, even if they are not exactly in one
    // plane; a whole perspective beam is beyond the apex; a flat beam (the
    // apex in the plane) is within rounding of the plane.
    const std::size_t none = rays.size();
    extent(icross(isub(ivec(c[b]), ivec(c[0])), isub(ivec(c[e]), ivec(c[0]))), none, s.planes);
    // Edges: from the apex through each corner (orthographic: along d, on
    // which every ray is), and the polygon's own edges when the beam stops
    // at it; each crossed with the three axes.
    for (int i = 0; i < 3; ++i) {
      IVec axis{Interval(0), Interval(0), Interval(0)};
      axis[i] = Interval(1);
      if (ortho)
        extent(icross(ivec(d), axis), every, s.edge_axes);
      else
        for (std::size_t j = 0; j < n; ++j)
          extent(icross(isub(ivec(c[j]), ivec(beam.apex)), axis), front ? none : j, s.edge_axes);
      if (front)
        for (std::size_t k = 0; k < n; ++k)
          extent(icross(isub(ivec(c[(k + 1) % n]), ivec(c[k])), axis), none, s.edge_axes);
    }
  }

  // Bounds, exact: what the apex, the corners and the directions the beam
  // extends to infinity allow on each axis.
  for (int i = 0; i < 3; ++i) {
    double lo = kInf, hi = -kInf;
    for (const Vec3& p : c) lo = std::min(lo, p[i]), hi = std::max(hi, p[i]);
    if (ortho) {
      if (d[i] > 0 || (!front && d[i] < 0)) lo = -kInf;
      if (d[i] < 0 || (!front && d[i] > 0)) hi = kInf;
    } else if (front) {
      lo = std::min(lo, beam.apex[i]);
      hi = std::max(hi, beam.apex[i]);
    } else {
      lo = lo >= beam.apex[i] ? beam.apex[i] : -kInf;
      hi = hi <= beam.apex[i] ? beam.apex[i] : kInf;
    }
    s.bounds.lo[i] = lo;
    s.bounds.hi[i] = hi;
  }
  Vec3 along = d;
  if (!ortho) {
    Vec3 centroid(0, 0, 0);
    for (const Vec3& p : c) centroid += p / double(n);
    along = centroid - beam.apex;
  }
  s.axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(along[i]) > std::fabs(along[s.axis])) s.axis = i;
  bool up = false, down = false;
  for (const auto& r : s.rays) up |= r.second[s.axis] >= 0, down |= r.second[s.axis] <= 0;
  s.slabs_bounded = ortho ? d[s.axis] != 0 : !(up && down);
  return s;
}

// Collects the cells of block r (one slab thick) that may meet the beam,
// splitting the longer side in two and taking the half nearer the apex (or
// the side the sight lines come from) first.
void collect_cells(const SceneGrid& grid, const BeamShape& s, const ConvexBeam& beam, std::array<int, 6> r,
                   std::vector<std::uint32_t>& out) {
  int axis = -1, longest = 1;
  for (int i = 0; i < 3; ++i)
    if (r[2 * i + 1] - r[2 * i] + 1 > longest) longest = r[2 * i + 1] - r[2 * i] + 1, axis = i;
  if (!may_meet(s, grid.range_box(r), axis < 0)) return;
  if (axis < 0) {
    out.push_back(grid.cell_id(r[0], r[2], r[4]));
    return;
  }
  const int mid = (r[2 * axis] + r[2 * axis + 1]) / 2;
  std::array<int, 6> low = r, high = r;
  low[2 * axis + 1] = mid;
  high[2 * axis] = mid + 1;
  const bool low_first = beam.orthographic ? beam.direction[axis] >= 0 : beam.apex[axis] <= grid.wall(axis, mid + 1);
  collect_cells(grid, s, beam, low_first ? low : high, out);
  collect_cells(grid, s, beam, low_first ? high : low, out);
}

bool walk_beam(const SceneGrid& grid, const ConvexBeam& beam, const BeamShape& s, IndexVisitor visit) {
  if (grid.cell_count() == 0) return true;
  const std::array<int, 6> r = grid.cell_range(s.bounds);
  for (int i = 0; i < 3; ++i)
    if (r[2 * i] > r[2 * i + 1]) return true;
  const int k = s.axis, lo = r[2 * k], hi = r[2 * k + 1];
  // Slabs by increasing distance from the apex's slab (orthographic: from the near end).
  const int first =
      beam.orthographic ? (beam.direction[k] >= 0 ? lo : hi) : std::clamp(grid.last_cell(k, beam.apex[k]), lo, hi);
  std::vector<std::uint32_t> cells;
  for (int dist = 0; first - dist >= lo || first + dist <= hi; ++dist)
    for (int side = 0; side < (dist == 0 ? 1 : 2); ++side) {
      const int slab = side == 0 ? first + dist : first - dist;
      if (slab < lo || slab > hi) continue;
      std::array<int, 6> block = grid.cell_range(slab_box(s, grid.wall(k, slab), grid.wall(k, slab + 1)));
      for (int i = 0; i < 3; ++i)
        block[2 * i] = std::max(block[2 * i], r[2 * i]), block[2 * i + 1] = std::min(block[2 * i + 1], r[2 * i + 1]);
      block[2 * k] = block[2 * k + 1] = slab;
      if (block[0] > block[1] || block[2] > block[3] || block[4] > block[5]) continue;
      cells.clear();
      collect_cells(grid, s, beam, block, cells);
      for (const std::uint32_t cell : cells)
        if (!visit(cell)) return false;
    }
  return true;
}

}  // namespace

// ---- ConvexBeam, FaceMailbox -----------------------------------------------

ConvexBeam ConvexBeam::from_apex(const Vec3& apex, std::vector<Vec3> polygon, BeamExtent extent) {
  ConvexBeam b;
  b.apex = apex;
  b.polygon = std::move(polygon);
  b.extent = extent;
  return b;
}

ConvexBeam ConvexBeam::along(const Vec3& direction, std::vector<Vec3> polygon, BeamExtent extent) {
  ConvexBeam b;
  b.orthographic = true;
  b.direction = direction;
  b.polygon = std::move(polygon);
  b.extent = extent;
  return b;
}

void FaceMailbox::clear() {
  if (++walk_ == 0) {  // wrapped: forget every stamp
    std::fill(stamps_.begin(), stamps_.end(), 0);
    walk_ = 1;
  }
}

bool FaceMailbox::first_offer(std::uint32_t face) {
  if (stamps_[face] == walk_) return false;
  stamps_[face] = walk_;
  return true;
}

// ---- The grid ----------------------------------------------------------------

namespace {

// Cells per axis: about `target` in all, cells as near cubes as the counts
// allow; an axis thinner than a cell (or flat) gets one cell and the others
// share the target. Computed in logarithms so huge or tiny boxes do not
// overflow. Each axis keeps cells wider than 2^-40 of its coordinates'
// magnitude, so that the walls stay distinct doubles.
std::array<int, 3> grid_dims(const GridBox& box, double target, std::uint32_t max_cells) {
  std::array<int, 3> dims{1, 1, 1};
  std::array<bool, 3> active;
  for (int i = 0; i < 3; ++i) active[i] = box.hi[i] > box.lo[i];
  for (;;) {
    int axes = 0;
    double log_volume = 0;
    for (int i = 0; i < 3; ++i)
      if (active[i]) ++axes, log_volume += std::log(box.hi[i] - box.lo[i]);
    if (axes == 0) break;
    const double log_side = (log_volume - std::log(target)) / axes;
    bool dropped = false;
    for (int i = 0; i < 3; ++i)
      if (active[i] && std::log(box.hi[i] - box.lo[i]) < log_side) active[i] = false, dropped = true;
    if (dropped) continue;
    for (int i = 0; i < 3; ++i) {
      if (!active[i]) continue;
      const double extent = box.hi[i] - box.lo[i];
      const double magnitude = std::max(std::fabs(box.lo[i]), std::fabs(box.hi[i]));
      const double cells = std::min({std::exp(std::log(extent) - log_side), extent / (0x1p-40 * magnitude), 0x1p20});
      dims[i] = std::max(1, int(std::lround(cells)));
    }
    break;
  }
  while (std::uint64_t(dims[0]) * dims[1] * dims[2] > max_cells) {
    int* largest = &*std::max_element(dims.begin(), dims.end());
    *largest = std::max(1, *largest - std::max(1, *largest / 16));
  }
  return dims;
}

}  // namespace

SceneGrid::SceneGrid(const Scene& scene, const GridOptions& options) : scene_(&scene) {
  const std::size_t face_count = scene.faces.size();
  if (face_count == 0) return;  // no cells: every walk visits nothing
  if (face_count > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("SceneGrid: too many faces");
  std::vector<GridBox> boxes(face_count);
  GridBox all{Vec3(kInf), Vec3(-kInf)};
  for (std::size_t f = 0; f < face_count; ++f) {
    for (std::uint32_t k = 0; k < scene.faces[f].corner_count; ++k)
      if (!finite(scene.corner(scene.faces[f], k)))
        throw std::invalid_argument("SceneGrid: face " + std::to_string(f) + " has a coordinate that is not finite");
    boxes[f] = face_box(std::uint32_t(f));
    all.lo = glm::min(all.lo, boxes[f].lo);
    all.hi = glm::max(all.hi, boxes[f].hi);
  }
  const std::uint64_t max_entries =
      std::min<std::uint64_t>(options.max_entries, std::numeric_limits<std::uint32_t>::max());
  double target = std::clamp(options.cells_per_face * double(face_count), 1.0, double(std::max(options.max_cells, 1u)));
  for (;;) {
    dims_ = grid_dims(all, target, std::max(options.max_cells, 1u));
    cell_count_ = std::uint32_t(dims_[0]) * dims_[1] * dims_[2];
    for (int i = 0; i < 3; ++i) {
      const int n = dims_[i];
      const double lo = all.lo[i], hi = all.hi[i], extent = hi - lo;
      std::vector<double>& w = walls_[i];
      w.assign(n + 1, lo);
      for (int k = 1; k < n; ++k) w[k] = std::max(w[k - 1], std::min(hi, lo + extent * (double(k) / n)));
      w[n] = hi;
      cells_per_unit_[i] = extent > 0 ? n / extent : 0;
    }
    std::uint64_t total = 0;
    for (const GridBox& box : boxes) {
      const std::array<int, 6> r = cell_range(box);
      total += std::uint64_t(r[1] - r[0] + 1) * (r[3] - r[2] + 1) * (r[5] - r[4] + 1);
    }
    if (total <= max_entries) break;
    if (cell_count_ == 1) throw std::length_error("SceneGrid: more faces than GridOptions::max_entries");
    target = std::max(1.0, target / 2);
  }
  // Compressed rows: count, prefix sums, fill (faces ascending per cell).
  cell_start_.assign(cell_count_ + 1, 0);
  const auto for_cells = [&](const GridBox& box, auto&& f) {
    const std::array<int, 6> r = cell_range(box);
    for (int z = r[4]; z <= r[5]; ++z)
      for (int y = r[2]; y <= r[3]; ++y)
        for (int x = r[0]; x <= r[1]; ++x) f(cell_id(x, y, z));
  };
  for (const GridBox& box : boxes) for_cells(box, [&](std::uint32_t c) { ++cell_start_[c + 1]; });
  for (std::uint32_t c = 0; c < cell_count_; ++c) cell_start_[c + 1] += cell_start_[c];
  entries_.resize(cell_start_[cell_count_]);
  std::vector<std::uint32_t> cursor(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t f = 0; f < face_count; ++f)
    for_cells(boxes[f], [&](std::uint32_t c) { entries_[cursor[c]++] = std::uint32_t(f); });
}

GridBox SceneGrid::bounds() const {
  if (cell_count_ == 0) return {Vec3(0), Vec3(0)};
  return {{walls_[0].front(), walls_[1].front(), walls_[2].front()},
          {walls_[0].back(), walls_[1].back(), walls_[2].back()}};
}

std::array<int, 3> SceneGrid::cell_coords(std::uint32_t cell) const {
  const std::uint32_t nx = dims_[0], ny = dims_[1];
  return {int(cell % nx), int(cell / nx % ny), int(cell / nx / ny)};
}

GridBox SceneGrid::cell_box(std::uint32_t cell) const {
  const std::array<int, 3> a = cell_coords(cell);
  return range_box({a[0], a[0], a[1], a[1], a[2], a[2]});
}

GridBox SceneGrid::range_box(const std::array<int, 6>& r) const {
  return {{walls_[0][r[0]], walls_[1][r[2]], walls_[2][r[4]]},
          {walls_[0][r[1] + 1], walls_[1][r[3] + 1], walls_[2][r[5] + 1]}};
}

SceneGrid::FaceList SceneGrid::faces(std::uint32_t cell) const {
  return {entries_.data() + cell_start_[cell], entries_.data() + cell_start_[cell + 1]};
}

GridBox SceneGrid::face_box(std::uint32_t face) const {
  const Face& f = scene_->faces[face];
  GridBox b{scene_->corner(f, 0), scene_->corner(f, 0)};
  for (std::uint32_t k = 1; k < f.corner_count; ++k) {
    b.lo = glm::min(b.lo, scene_->corner(f, k));
    b.hi = glm::max(b.hi, scene_->corner(f, k));
  }
  return b;
}

int SceneGrid::guess_cell(int axis, double x) const {
  const double g = (x - walls_[axis][0]) * cells_per_unit_[axis];
  if (!(g >= 0)) return 0;
  return g >= dims_[axis] - 1 ? dims_[axis] - 1 : int(g);
}

int SceneGrid::first_cell(int axis, double x) const {
  const std::vector<double>& w = walls_[axis];
  int k = guess_cell(axis, x);
  while (k > 0 && w[k] >= x) --k;
  while (k < dims_[axis] - 1 && w[k + 1] < x) ++k;
  return k;
}

int SceneGrid::last_cell(int axis, double x) const {
  const std::vector<double>& w = walls_[axis];
  int k = guess_cell(axis, x);
  while (k < dims_[axis] - 1 && w[k + 1] <= x) ++k;
  while (k > 0 && w[k] > x) --k;
  return k;
}

std::array<int, 6> SceneGrid::cell_range(const GridBox& box) const {
  std::array<int, 6> r{0, -1, 0, -1, 0, -1};
  if (cell_count_ == 0) return r;
  for (int i = 0; i < 3; ++i)
    if (box.hi[i] < walls_[i].front() || box.lo[i] > walls_[i].back() || box.lo[i] > box.hi[i]) return r;
  for (int i = 0; i < 3; ++i) {
    r[2 * i] = first_cell(i, box.lo[i]);
    r[2 * i + 1] = last_cell(i, box.hi[i]);
  }
  return r;
}

// ---- Walks and candidates ----------------------------------------------------

bool SceneGrid::for_each_cell(const Vec3& origin, const Vec3& direction, double t_min, double t_max,
                              IndexVisitor visit) const {
  return walk_segment(*this, prepare_segment(origin, {direction, Vec3(0)}, t_min, t_max, bounds()), visit);
}

bool SceneGrid::for_each_cell_on_segment(const Vec3& p, const Vec3& q, IndexVisitor visit) const {
  return walk_segment(*this, prepare_segment(p, {q, p}, 0, 1, bounds()), visit);
}

bool SceneGrid::for_each_cell(const ConvexBeam& beam, IndexVisitor visit) const {
  return walk_beam(*this, beam, prepare_beam(beam), visit);
}

bool SceneGrid::offer_faces(std::uint32_t cell, FaceMailbox& mailbox, IndexVisitor visit) const {
  for (const std::uint32_t f : faces(cell))
    if (mailbox.first_offer(f) && !visit(f)) return false;
  return true;
}

namespace {

// The faces of the cells `walk` visits, ascending and unique, that `keep` allows.
template <class Walk, class Keep>
std::vector<std::uint32_t> candidates(const SceneGrid& grid, Walk walk, Keep keep) {
  std::vector<std::uint32_t> out;
  walk([&](std::uint32_t cell) {
    const SceneGrid::FaceList list = grid.faces(cell);
    out.insert(out.end(), list.begin(), list.end());
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  out.erase(std::remove_if(out.begin(), out.end(), [&](std::uint32_t f) { return !keep(grid.face_box(f)); }),
            out.end());
  return out;
}

}  // namespace

std::vector<std::uint32_t> SceneGrid::faces_in_segment(const Vec3& p, const Vec3& q) const {
  const SegmentShape s = prepare_segment(p, {q, p}, 0, 1, bounds());
  return candidates(
      *this, [&](IndexVisitor visit) { walk_segment(*this, s, visit); },
      [&](const GridBox& box) { return may_touch(s, box); });
}

std::vector<std::uint32_t> SceneGrid::faces_in_beam(const ConvexBeam& beam) const {
  const BeamShape s = prepare_beam(beam);
  return candidates(
      *this, [&](IndexVisitor visit) { walk_beam(*this, beam, s, visit); },
      [&](const GridBox& box) { return may_meet(s, box, true); });
}

}  // namespace faisceau
