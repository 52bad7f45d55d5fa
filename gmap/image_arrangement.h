// The CGAL arrangement behind ImageMap (internal to gmap/).
#pragma once

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/FPU.h>

#include <unordered_set>
#include <utility>
#include <vector>

#include "gmap/exact.h"
#include "gmap/image_map.h"

namespace faisceau {

// Points known to lie on lines, by the identities of their objects: where
// a caller built a segment on the line of another (a shadow's edge along
// the edge of the face it falls on), it says so, and the traits below
// answer "on it" without the exact evaluation that no filter can spare
// (a point exactly on a line is what intervals cannot certify).
class LineFacts {
 public:
  using Line_2 = Exact::Line_2;
  // The objects are kept alive: a dead one's identity can be taken over by
  // a new point or line, which the fact would then wrongly put on the line.
  void add(const ExactPoint2& p, const Line_2& l) {
    if (facts_.insert({p.rep().id(), l.rep().id()}).second) kept_.emplace_back(p, l);
  }
  void merge(const LineFacts& other) {
    for (const auto& [p, l] : other.kept_) add(p, l);
  }
  bool on(const ExactPoint2& p, const Line_2& l) const {
    return !facts_.empty() && facts_.count({p.rep().id(), l.rep().id()}) > 0;
  }

 private:
  struct Hash {
    std::size_t operator()(const std::pair<std::ptrdiff_t, std::ptrdiff_t>& k) const {
      return std::hash<std::ptrdiff_t>()(k.first) * 0x9E3779B97F4A7C15ull ^ std::hash<std::ptrdiff_t>()(k.second);
    }
  };
  std::unordered_set<std::pair<std::ptrdiff_t, std::ptrdiff_t>, Hash> facts_;
  std::vector<std::pair<ExactPoint2, Line_2>> kept_;
};

// CGAL's segment traits over Epeck, with shortcuts that keep every answer
// exact but spare exact evaluations. A mesh vertex shared by neighbouring
// faces is one point object per view (see `identity` in image_map.cpp), and
// Epeck's filters cannot certify that an object equals itself: without the
// shortcuts, each comparison of such a point with itself, and each segment
// meeting another at their common endpoint, is evaluated in GMP, the latter
// through a constructed line intersection whose exact value every later
// comparison with it needs again. Likewise the pieces of one segment keep
// its supporting line object, and segments built on one line share it:
// curves with one line object are collinear, and a point the facts put on
// a curve's line is on it.
class SegmentTraits : public CGAL::Arr_segment_traits_2<Exact> {
 public:
  using Base = CGAL::Arr_segment_traits_2<Exact>;
  explicit SegmentTraits(const LineFacts* facts = nullptr) : facts_(facts) {}
  static bool same(const Point_2& p, const Point_2& q) { return p.rep().identical(q.rep()); }
  static bool same_line(const X_monotone_curve_2& a, const X_monotone_curve_2& b) {
    return a.line().rep().identical(b.line().rep());
  }
  // Is p on cv's line, by identity or by the facts?
  bool known_on(const Point_2& p, const X_monotone_curve_2& cv) const {
    return same(p, cv.left()) || same(p, cv.right()) || (facts_ && facts_->on(p, cv.line()));
  }
  // Known to lie on one line: one line object, or one's ends known on the other's.
  bool known_collinear(const X_monotone_curve_2& a, const X_monotone_curve_2& b) const {
    return same_line(a, b) || (known_on(a.left(), b) && known_on(a.right(), b)) ||
           (known_on(b.left(), a) && known_on(b.right(), a));
  }
  // Do intervals show p off the line through a and b?
  static bool surely_off(const Point_2& a, const Point_2& b, const Point_2& p) {
    CGAL::Protect_FPU_rounding<true> upward;
    const CGAL::Uncertain<CGAL::Orientation> o = CGAL::orientation(CGAL::approx(a), CGAL::approx(b), CGAL::approx(p));
    return CGAL::is_certain(o) && CGAL::get_certain(o) != CGAL::COLLINEAR;
  }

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

  // A curve's own endpoint lies on it, and so does a point known on its line.
  class Compare_y_at_x_2 {
   public:
    explicit Compare_y_at_x_2(const SegmentTraits& traits) : traits_(traits) {}
    CGAL::Comparison_result operator()(const Point_2& p, const X_monotone_curve_2& cv) const {
      if (traits_.known_on(p, cv)) return CGAL::EQUAL;
      return static_cast<const Base&>(traits_).compare_y_at_x_2_object()(p, cv);
    }

   private:
    const SegmentTraits& traits_;
  };
  Compare_y_at_x_2 compare_y_at_x_2_object() const { return Compare_y_at_x_2(*this); }

  // Curves known on one line leave a common point together.
  class Compare_y_at_x_right_2 {
   public:
    explicit Compare_y_at_x_right_2(const SegmentTraits& traits) : traits_(traits) {}
    CGAL::Comparison_result operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b,
                                       const Point_2& p) const {
      if (traits_.known_collinear(a, b)) return CGAL::EQUAL;
      return static_cast<const Base&>(traits_).compare_y_at_x_right_2_object()(a, b, p);
    }

   private:
    const SegmentTraits& traits_;
  };
  Compare_y_at_x_right_2 compare_y_at_x_right_2_object() const { return Compare_y_at_x_right_2(*this); }
  class Compare_y_at_x_left_2 {
   public:
    explicit Compare_y_at_x_left_2(const SegmentTraits& traits) : traits_(traits) {}
    CGAL::Comparison_result operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b,
                                       const Point_2& p) const {
      if (traits_.known_collinear(a, b)) return CGAL::EQUAL;
      return static_cast<const Base&>(traits_).compare_y_at_x_left_2_object()(a, b, p);
    }

   private:
    const SegmentTraits& traits_;
  };
  Compare_y_at_x_left_2 compare_y_at_x_left_2_object() const { return Compare_y_at_x_left_2(*this); }

  // Two segments with one endpoint object in common and not collinear
  // meet only there: that very point is the answer; so is an endpoint of
  // one known on the other's line and inside its range. Segments on one
  // line object overlap where their ranges do. A point where a segment
  // crosses an axis-parallel one at a double coordinate (the screen
  // border, the construction grid) gets that coordinate as a double, so
  // that comparing it with the others on that line needs no exact
  // evaluation.
  class Intersect_2 {
   public:
    explicit Intersect_2(const SegmentTraits& traits) : traits_(traits) {}
    template <class OutputIterator>
    OutputIterator operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, OutputIterator oi) const {
      using Point_and_multiplicity = std::pair<Point_2, Multiplicity>;
      using Result = boost::variant<Point_and_multiplicity, X_monotone_curve_2>;
      const Compare_xy_2 compare_xy;
      if (traits_.known_collinear(a, b)) {
        const Point_2& l = compare_xy(a.left(), b.left()) == CGAL::SMALLER ? b.left() : a.left();
        const Point_2& r = compare_xy(a.right(), b.right()) == CGAL::SMALLER ? a.right() : b.right();
        const CGAL::Comparison_result c = compare_xy(l, r);
        if (c == CGAL::LARGER) return oi;
        if (c == CGAL::EQUAL) {
          *oi++ = Result(Point_and_multiplicity(r, 0));
          return oi;
        }
        // Directed as CGAL's own overlap: as both when they agree, else left to right.
        const bool right = a.is_directed_right() != b.is_directed_right() || a.is_directed_right();
        // On the line both are known on (a's when one object), so that
        // later pieces keep one line object.
        const auto& line = same_line(a, b) || traits_.known_on(b.left(), a) ? a.line() : b.line();
        *oi++ = Result(right ? X_monotone_curve_2(line, l, r, true, a.is_vertical(), false)
                             : X_monotone_curve_2(line, r, l, false, a.is_vertical(), false));
        return oi;
      }
      const Point_2* a_end[2] = {&a.left(), &a.right()};
      const Point_2* b_end[2] = {&b.left(), &b.right()};
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          if (same(*a_end[i], *b_end[j]) && !CGAL::collinear(a.left(), a.right(), *b_end[1 - j])) {
            *oi++ = Result(Point_and_multiplicity(*a_end[i], 1));
            return oi;
          }
      // An endpoint of one strictly inside the other, known on its line,
      // the first's other end surely off that line (else they may overlap).
      for (const auto& [c, d] : {std::make_pair(&a, &b), std::make_pair(&b, &a)})
        for (int end = 0; end < 2; ++end) {
          const Point_2& p = end == 0 ? c->left() : c->right();
          const Point_2& q = end == 0 ? c->right() : c->left();
          if (traits_.facts_ && traits_.facts_->on(p, d->line()) && compare_xy(d->left(), p) == CGAL::SMALLER &&
              compare_xy(p, d->right()) == CGAL::SMALLER && surely_off(d->left(), d->right(), q)) {
            *oi++ = Result(Point_and_multiplicity(p, 1));
            return oi;
          }
        }
      const Base& base = traits_;
      double x = 0, y = 0;
      const bool vertical = double_line(a, 0, x) || double_line(b, 0, x);
      const bool horizontal = double_line(a, 1, y) || double_line(b, 1, y);
      if (!vertical && !horizontal) return base.intersect_2_object()(a, b, oi);
      std::vector<Result> found;
      base.intersect_2_object()(a, b, std::back_inserter(found));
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
    const SegmentTraits& traits_;
  };
  Intersect_2 intersect_2_object() const { return Intersect_2(*this); }

 private:
  const LineFacts* facts_;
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
