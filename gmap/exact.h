// The exact number type of the image map. Scene coordinates are doubles;
// projecting them (a division), clipping them by the near plane and cutting
// edges by edges build rationals, so the image map is computed in CGAL's
// Epeck: lazy exact rationals behind an interval filter, so that the
// common, well-separated case costs little more than doubles while every
// predicate (orientation, comparison) is exact.
//
// Only the kernel header: cheap next to CGAL's map and arrangement headers.
#pragma once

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

}  // namespace faisceau
