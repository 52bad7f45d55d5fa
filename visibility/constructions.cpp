#include "visibility/constructions.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <CGAL/convex_hull_2.h>

namespace faisceau {
namespace {

// The double nearest the middle of x's interval approximation, computed
// without ever evaluating x exactly (the point of the fast kernel); not
// finite when the interval overflows.
double rounded(const ExactFT& x) {
  const auto i = CGAL::to_interval(x);
  return i.first == i.second ? i.first : i.first / 2 + i.second / 2;
}

bool is_double(const ExactFT& x) {
  const auto i = CGAL::to_interval(x);
  return i.first == i.second;
}

}  // namespace

ExactPoint2 Constructions::point(const ExactPoint2& p) const {
  if (!fast_ || (is_double(p.x()) && is_double(p.y()))) return p;
  const double x = rounded(p.x()), y = rounded(p.y());
  if (!std::isfinite(x) || !std::isfinite(y)) return p;
  return ExactPoint2(x, y);
}

std::vector<ExactPoint2> Constructions::polygon(std::vector<ExactPoint2> polygon) const {
  if (!fast_ || polygon.empty()) return polygon;
  for (ExactPoint2& p : polygon) {
    p = point(p);
    // Rounding may move a point on the screen's border an ulp past it.
    const double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y());
    if (x < 0 || x > width_ || y < 0 || y > height_)
      p = ExactPoint2(std::clamp(x, 0.0, double(width_)), std::clamp(y, 0.0, double(height_)));
  }
  std::vector<ExactPoint2> hull;
  CGAL::convex_hull_2(polygon.begin(), polygon.end(), std::back_inserter(hull), Exact());
  if (hull.size() < 3) hull.clear();
  return hull;
}

ScreenAffine Constructions::affine(const ScreenAffine& f) const {
  if (!fast_) return f;
  const double a = rounded(f.a), b = rounded(f.b), c = rounded(f.c);
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c)) return f;
  return {a, b, c};
}

}  // namespace faisceau
