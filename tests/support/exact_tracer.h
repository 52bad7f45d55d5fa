// An exact tracer of shadows and mirrors (Algorithm 4-1's answer, written
// for the tests only): at interior points of every region of a map, the
// sight line is followed in exact rationals (Epeck) from the eye through
// each `reflect` element, and at each face met a shadow segment toward
// every light is tested against every face (docs/scene-format.md,
// "Light"). Sight lines do not see a `backfaces: culled` face from behind;
// every face blocks light. `refract` elements follow the program's
// approximation and are not followed (docs/map-format.md). Used by the
// effects tests (visibility/test_effects.cpp) and the stability suite
// (hard/seed_check.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <glm/vec2.hpp>

#include "beams/scene_grid.h"
#include "gmap/map_data.h"
#include "gmap/scene.h"
#include "support/reference_ray_cast.h"

namespace faisceau::reference {

// A scene face as the tracer sees it: its corners and the plane through
// corner 0 and the two corners spanning the largest triangle with it (the
// reference ray cast's choice for faces planar only within the contract's
// tolerance); a point of that plane is on the face when it is inside the
// polygon of the corners seen along the plane's dominant axis (exact:
// crossing number, edges included), so concave faces are what they are.
struct TracedFace {
  using P3 = CGAL::Epeck::Point_3;
  using V3 = CGAL::Epeck::Vector_3;

  int source;
  std::vector<P3> corners;
  P3 at;
  V3 normal;
  int drop;  // the dominant axis of the normal
  // `backfaces: culled`: seen only by sight lines against `fan` (the exact
  // sum of the fan's cross products, the orientation the contract means).
  bool culled = false;
  V3 fan;

  // Is p (on the plane) inside or on the polygon?
  bool holds(const P3& p) const;
};

class ExactTracer {
 public:
  ExactTracer(const Scene& scene, int width, int height);

  struct Element {
    int face;
    std::vector<double> lit;
  };

  // The path through screen point (x, y), as far as `reflect` goes (at most
  // `elements` faces).
  std::vector<Element> trace(double x, double y, std::size_t elements) const;

 private:
  using P3 = TracedFace::P3;
  using V3 = TracedFace::V3;
  using FT = CGAL::Epeck::FT;

  struct Hit {
    int source;
    P3 point;
    V3 normal;
    FT t;
  };

  const Material& material(int source) const;
  std::vector<const TracedFace*> along(const P3& from, const Vec3& to) const;
  std::optional<Hit> nearest(const P3& origin, const V3& dir, bool primary) const;
  bool lit(const Hit& hit, const V3& dir, const Vec3& light) const;

  // Scenes of at most this many faces find candidates without the grid
  // (along(): exact whatever the rounding).
  static constexpr std::size_t kEveryFace = 256;

  const Scene& scene_;
  ContractFrame frame_;
  SceneGrid grid_;
  std::vector<TracedFace> faces_;  // per scene face
  std::vector<GridBox> boxes_;     // their corners' bounding boxes
  double far_ = 1;
  double magnitude_ = 0;  // of every corner coordinate, and far_
};

// Up to `per_region` points well inside each region (1e-6 px from its
// rings), by rejection in its bounding box: (region id, point).
std::vector<std::pair<int, glm::dvec2>> interior_points(const MapData& map, int per_region);

struct Agreement {
  std::size_t points = 0, mismatches = 0, reflected = 0, shadowed = 0;
  std::string first;  // the first mismatch: region, point, the map's path and the traced one
};

// Every region's path against the exact tracer at its interior points:
// the faces met, and every light's `lit` at each.
Agreement check_effects(const Scene& scene, const MapData& map, int per_region = 12);

}  // namespace faisceau::reference
