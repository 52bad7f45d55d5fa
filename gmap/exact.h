// The exact number type of the image map. Scene coordinates are doubles;
// projecting them (a division), clipping them by the near plane and cutting
// edges by edges build rationals, so the image map is computed in CGAL's
// Epeck: lazy exact rationals behind an interval filter, so that the
// common, well-separated case costs little more than doubles while every
// predicate (orientation, comparison) is exact.
//
// Only the kernel header: cheap next to CGAL's map and arrangement headers.
#pragma once

#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

namespace faisceau {

using Exact = CGAL::Epeck;
using ExactFT = Exact::FT;
using ExactPoint2 = Exact::Point_2;
using ExactPoint3 = Exact::Point_3;
using ExactVector3 = Exact::Vector_3;

// a·x + b·y + c on the screen.
struct ScreenAffine {
  ExactFT a, b, c;
  ExactFT operator()(const ExactPoint2& p) const { return a * p.x() + b * p.y() + c; }
};

// The sign of f(p), from the interval approximation when it decides, else
// exactly (a zero is always exact: no filter can certify it).
inline CGAL::Sign sign_at(const ScreenAffine& f, const ExactPoint2& p) {
  const ExactFT v = f(p);
  const auto i = CGAL::to_interval(v);
  if (i.first > 0) return CGAL::POSITIVE;
  if (i.second < 0) return CGAL::NEGATIVE;
  return CGAL::sign(v);
}

// a == b, exact, sparing the exact evaluation Epeck's own test needs when
// one coordinate is equal (it compares x, then y, each certain only if the
// intervals differ): the same object is equal, and disjoint intervals in
// either coordinate show a difference.
inline bool equal_points(const ExactPoint2& a, const ExactPoint2& b) {
  if (a.rep().identical(b.rep())) return true;
  const auto ax = CGAL::to_interval(a.x()), bx = CGAL::to_interval(b.x());
  const auto ay = CGAL::to_interval(a.y()), by = CGAL::to_interval(b.y());
  if (ax.second < bx.first || bx.second < ax.first || ay.second < by.first || by.second < ay.first) return false;
  return a == b;
}

// Keeps the part of a convex polygon where value(p) >= 0, for a `value`
// affine along edges (Sutherland-Hodgman, exact). `lerp(a, b, t)` is the
// point a + t (b - a).
template <class P, class Value, class Lerp>
std::vector<P> clip_polygon(const std::vector<P>& polygon, const Value& value, const Lerp& lerp) {
  std::vector<P> out;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const P& a = polygon[k];
    const P& b = polygon[(k + 1) % n];
    const ExactFT va = value(a), vb = value(b);
    if (va >= 0) out.push_back(a);
    if ((va > 0 && vb < 0) || (va < 0 && vb > 0)) out.push_back(lerp(a, b, va / (va - vb)));
  }
  return out;
}

inline ExactPoint2 lerp2(const ExactPoint2& a, const ExactPoint2& b, const ExactFT& t) { return a + (b - a) * t; }

// Where convex polygons sharing edges are cut by one box, one point object
// for each cut, whichever polygon (and in whichever direction) cuts it
// first: a cut is keyed by the box side and the identities of the edge's
// ends, which the cache keeps alive so that no identity is reused.
class BoxCuts {
 public:
  template <class Make>
  const ExactPoint2& get(int side, const ExactPoint2& a, const ExactPoint2& b, const Make& make) {
    std::ptrdiff_t i = a.rep().id(), j = b.rep().id();
    if (i > j) std::swap(i, j);
    auto it = cuts_.find({side, i, j});
    if (it == cuts_.end()) it = cuts_.emplace(std::make_tuple(side, i, j), Cut{a, b, make()}).first;
    return it->second.point;
  }

 private:
  struct Cut {
    ExactPoint2 a, b, point;
  };
  std::map<std::tuple<int, std::ptrdiff_t, std::ptrdiff_t>, Cut> cuts_;
};

// The part of a convex polygon inside the box [x0, x1] x [y0, y1] (doubles).
// A cut point gets the box side's coordinate itself, exact and a double, so
// that points on one side of the box compare without exact evaluation;
// with `cuts`, polygons sharing an edge share its cut points.
inline std::vector<ExactPoint2> clip_to_box(std::vector<ExactPoint2> polygon, double x0, double y0, double x1,
                                            double y1, BoxCuts* cuts = nullptr) {
  auto onto = [&](int side, double v) {
    return [cuts, side, v](const ExactPoint2& a, const ExactPoint2& b, const ExactFT& t) {
      auto make = [&] {
        const ExactPoint2 p = lerp2(a, b, t);
        return side < 2 ? ExactPoint2(v, p.y()) : ExactPoint2(p.x(), v);
      };
      return cuts ? cuts->get(side, a, b, make) : make();
    };
  };
  polygon = clip_polygon(polygon, [&](const ExactPoint2& p) { return p.x() - x0; }, onto(0, x0));
  polygon = clip_polygon(polygon, [&](const ExactPoint2& p) { return x1 - p.x(); }, onto(1, x1));
  polygon = clip_polygon(polygon, [&](const ExactPoint2& p) { return p.y() - y0; }, onto(2, y0));
  polygon = clip_polygon(polygon, [&](const ExactPoint2& p) { return y1 - p.y(); }, onto(3, y1));
  return polygon;
}

}  // namespace faisceau
