// The CGAL arrangement behind ImageMap (internal to gmap/).
#pragma once

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include "gmap/exact.h"
#include "gmap/image_map.h"

namespace faisceau {

// CGAL's segment traits over Epeck, with shortcuts that keep every answer
// exact but spare exact evaluations. A mesh vertex shared by neighbouring
// faces is one point object per view (see `identity` in image_map.cpp), and
// Epeck's filters cannot certify that an object equals itself: without the
// shortcuts, each comparison of such a point with itself, and each segment
// meeting another at their common endpoint, is evaluated in GMP, the latter
// through a constructed line intersection whose exact value every later
// comparison with it needs again.
class SegmentTraits : public CGAL::Arr_segment_traits_2<Exact> {
 public:
  using Base = CGAL::Arr_segment_traits_2<Exact>;
  static bool same(const Point_2& p, const Point_2& q) { return p.rep().identical(q.rep()); }

  struct Compare_xy_2 {
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const {
      return same(p, q) ? CGAL::EQUAL : Exact().compare_xy_2_object()(p, q);
    }
  };
  Compare_xy_2 compare_xy_2_object() const { return {}; }

  struct Compare_x_2 {
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const {
      return same(p, q) ? CGAL::EQUAL : Exact().compare_x_2_object()(p, q);
    }
  };
  Compare_x_2 compare_x_2_object() const { return {}; }

  class Equal_2 {
   public:
    explicit Equal_2(const Base& base) : base_(base) {}
    bool operator()(const Point_2& p, const Point_2& q) const { return equal_points(p, q); }
    bool operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b) const {
      return (same(a.left(), b.left()) && same(a.right(), b.right())) || base_.equal_2_object()(a, b);
    }

   private:
    const Base& base_;
  };
  Equal_2 equal_2_object() const { return Equal_2(*this); }

  // A curve's own endpoint lies on it.
  class Compare_y_at_x_2 {
   public:
    explicit Compare_y_at_x_2(const Base& base) : base_(base) {}
    CGAL::Comparison_result operator()(const Point_2& p, const X_monotone_curve_2& cv) const {
      if (same(p, cv.left()) || same(p, cv.right())) return CGAL::EQUAL;
      return base_.compare_y_at_x_2_object()(p, cv);
    }

   private:
    const Base& base_;
  };
  Compare_y_at_x_2 compare_y_at_x_2_object() const { return Compare_y_at_x_2(*this); }

  // Two segments with one endpoint object in common and not collinear
  // meet only there: that very point is the answer. A point where a
  // segment crosses an axis-parallel one at a double coordinate (the
  // screen border, the construction grid) gets that coordinate as a double,
  // so that comparing it with the others on that line needs no exact
  // evaluation.
  class Intersect_2 {
   public:
    explicit Intersect_2(const Base& base) : base_(base) {}
    template <class OutputIterator>
    OutputIterator operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, OutputIterator oi) const {
      using Point_and_multiplicity = std::pair<Point_2, Multiplicity>;
      using Result = boost::variant<Point_and_multiplicity, X_monotone_curve_2>;
      const Point_2* a_end[2] = {&a.left(), &a.right()};
      const Point_2* b_end[2] = {&b.left(), &b.right()};
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          if (same(*a_end[i], *b_end[j]) && !CGAL::collinear(a.left(), a.right(), *b_end[1 - j])) {
            *oi++ = Result(Point_and_multiplicity(*a_end[i], 1));
            return oi;
          }
      double x = 0, y = 0;
      const bool vertical = double_line(a, 0, x) || double_line(b, 0, x);
      const bool horizontal = double_line(a, 1, y) || double_line(b, 1, y);
      if (!vertical && !horizontal) return base_.intersect_2_object()(a, b, oi);
      std::vector<Result> found;
      base_.intersect_2_object()(a, b, std::back_inserter(found));
      for (Result& r : found) {
        if (auto* p = boost::get<Point_and_multiplicity>(&r)) {
          if (vertical) p->first = Point_2(x, p->first.y());
          if (horizontal) p->first = Point_2(p->first.x(), y);
        }
        *oi++ = r;
      }
      return oi;
    }

   private:
    // Does the curve lie on the line {coordinate `axis` = v} for a double v?
    static bool double_line(const X_monotone_curve_2& c, int axis, double& v) {
      const auto l = CGAL::to_interval(axis == 0 ? c.left().x() : c.left().y());
      const auto r = CGAL::to_interval(axis == 0 ? c.right().x() : c.right().y());
      if (l.first != l.second || r.first != r.second || l.first != r.first) return false;
      v = l.first;
      return true;
    }
    const Base& base_;
  };
  Intersect_2 intersect_2_object() const { return Intersect_2(*this); }
};
using Segment = SegmentTraits::Curve_2;
// Face data: the label (ImageMap::kBackground, a scene face, or kOutside
// for the unbounded face around the screen). Halfedge data: see EdgeData.
// (Which inserted segment an edge lies on needs no data of its own: the
// pieces of one segment share its supporting line object, see
// ImageMap::Impl::segment.)
struct EdgeData {
  bool fixed = false;  // the screen border or the construction grid: painting never removes it
};
using Arrangement =
    CGAL::Arrangement_2<SegmentTraits, CGAL::Arr_extended_dcel<SegmentTraits, char, EdgeData, int>>;
using Vertex_handle = Arrangement::Vertex_handle;
using Vertex_const_handle = Arrangement::Vertex_const_handle;
using Halfedge_handle = Arrangement::Halfedge_handle;
using Halfedge_const_handle = Arrangement::Halfedge_const_handle;
using Face_const_handle = Arrangement::Face_const_handle;
using Face_handle = Arrangement::Face_handle;
using Ccb_halfedge_circulator = Arrangement::Ccb_halfedge_circulator;
using Ccb_halfedge_const_circulator = Arrangement::Ccb_halfedge_const_circulator;

constexpr int kOutside = ImageMap::kOutside;

}  // namespace faisceau
