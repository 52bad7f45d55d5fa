// How the pipeline makes its constructions, by kernel (visibility/kernel.h):
// the one place the fast kernel's rounding happens. Each constructed screen
// point and each depth comparison's coefficients are rounded to doubles
// where the pipeline makes them, so positions carry floating-point error
// and thin features may take the wrong label; the image map itself stays
// exact (its predicates and segment intersections), so the map is always a
// valid planar subdivision.
#pragma once

#include <vector>

#include "gmap/exact.h"
#include "visibility/kernel.h"

namespace faisceau {

// The one place the pipeline's constructions go through: the identity for
// the exact kernel (the exact map is unchanged), rounding for the fast one.
class Constructions {
 public:
  Constructions(Kernel kernel, int width, int height) : fast_(kernel == Kernel::fast), width_(width), height_(height) {}
  bool fast() const { return fast_; }

  // A constructed screen point: itself, or (fast) its doubles. A point
  // already made of doubles, or one whose doubles overflow, is returned as
  // is, so that copies of one point stay one object (the image map finds
  // them by identity).
  ExactPoint2 point(const ExactPoint2& p) const;

  // A convex polygon cut to the screen [0, W] x [0, H], ready to paint:
  // itself, or (fast) its points rounded and clamped to the screen (a
  // rounded point may leave it) and, since rounding may break strict
  // convexity, the convex hull of those (no repeated or collinear
  // vertices), empty when it has no area left.
  std::vector<ExactPoint2> polygon(std::vector<ExactPoint2> polygon) const;

  // A depth comparison or plane on the screen: itself, or (fast) with its
  // coefficients rounded to doubles.
  ScreenAffine affine(const ScreenAffine& f) const;

 private:
  bool fast_;
  int width_, height_;
};

}  // namespace faisceau
