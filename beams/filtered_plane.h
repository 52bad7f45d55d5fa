// The side of a point against a plane through scene points, in doubles
// with a proven error bound: a semi-static filter in front of the exact
// orientation predicate, which it leaves the undecided cases to.
//
// The plane is {x : (x - o) · (e1 × e2) = 0}, o, e1, e2 differences of
// scene doubles as given. For a point q the filter computes
// v = fl((q - o) · fl(e1 × e2)). Every difference, product and sum rounds
// once (unit roundoff u = 2^-53), and each term of v is a product of three
// differences, so that |v - exact| <= ~9u · B with B = sum |q - o|_i m_i,
// m the cross product's terms taken in absolute value (forward error
// analysis, Higham §3.1; the computed B errs by a few u more). The filter
// decides when |v| > 1e-14 · B (about 45u, five times the bound). Guards
// keep the analysis free of underflow and overflow: every nonzero
// difference between 1e-100 and 1e100 in magnitude, or no decision.
#pragma once

#include <cmath>

#include "gmap/scene.h"

namespace faisceau {

class FilteredPlane {
 public:
  FilteredPlane() = default;
  // The plane through o spanned by e1 = a - o and e2 = b - o (a, b, o doubles).
  FilteredPlane(const Vec3& o, const Vec3& a, const Vec3& b) : FilteredPlane(spanned(o, a - o, b - o)) {}
  // The plane through o spanned by the doubles e1 and e2 themselves (fewer
  // roundings than differences: the same bound holds).
  static FilteredPlane spanned(const Vec3& o, const Vec3& e1, const Vec3& e2) {
    FilteredPlane p;
    p.origin_ = o;
    p.usable_ = in_range(e1) && in_range(e2);
    p.normal_ = {e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x};
    p.terms_ = {std::fabs(e1.y * e2.z) + std::fabs(e1.z * e2.y), std::fabs(e1.z * e2.x) + std::fabs(e1.x * e2.z),
                std::fabs(e1.x * e2.y) + std::fabs(e1.y * e2.x)};
    return p;
  }

  // The sign of (q - o) · (e1 × e2) (exact), or 0 when the filter cannot tell.
  int sign(const Vec3& q) const { return direction_sign(q - origin_); }
  // The sign of d · (e1 × e2) for a double vector d (a point's q - o above,
  // or a direction itself), or 0 when the filter cannot tell.
  int direction_sign(const Vec3& d) const {
    if (!usable_) return 0;
    if (!in_range(d)) return 0;
    const double v = d.x * normal_.x + d.y * normal_.y + d.z * normal_.z;
    const double bound = 1e-14 * (std::fabs(d.x) * terms_.x + std::fabs(d.y) * terms_.y + std::fabs(d.z) * terms_.z);
    return v > bound ? 1 : v < -bound ? -1 : 0;
  }

 private:
  static bool in_range(const Vec3& v) {
    for (int i = 0; i < 3; ++i) {
      const double a = std::fabs(v[i]);
      if (a != 0 && !(a >= 1e-100 && a <= 1e100)) return false;
    }
    return true;
  }

  Vec3 origin_{0, 0, 0}, normal_{0, 0, 0}, terms_{0, 0, 0};
  bool usable_ = false;
};

}  // namespace faisceau
