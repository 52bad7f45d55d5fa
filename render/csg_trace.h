// Lines against CSG solids on their true surfaces (docs/scene-format.md,
// "CSG objects"): the standard CSG ray-interval method [ROTH 82]. Each primitive
// gives the spans of the line inside it, with the outward normal at both
// ends; each operation combines its operands' spans by its boolean; the
// solid's surface along the line is where its spans begin and end.
//
// Precision: double throughout. Spheres, cylinders and cones solve their
// quadratics in the primitive's own frame (relative to its centre, apex or
// axis end); boxes by slabs. Polyhedra use a watertight ray-triangle test
// [WOOP 13] whose zero edge values are decided by moving the line by an
// infinitesimal (ε, ε²) in the projection plane, so a line through an edge
// or a corner crosses exactly one of the triangles there and the winding
// count along the line stays right; their bounding-volume hierarchy's
// boxes are widened by 2^-30 of the mesh's extent so that no crossing is
// culled by rounding.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "gmap/csg.h"
#include "gmap/scene.h"

namespace faisceau {

// Where a line meets the solid's surface: its parameter, the solid's
// outward normal there (not unit length) and the leaf the point is on.
struct CsgBound {
  double t = 0;
  glm::dvec3 normal{0, 0, 0};
  int leaf = -1;
};

// A part of a line inside the solid: it enters at `in`, leaves at `out`.
struct CsgSpan {
  CsgBound in, out;
};

// One tree's line queries (its polyhedra's hierarchies built once).
class CsgLineTracer {
 public:
  explicit CsgLineTracer(const CsgTree& tree);
  ~CsgLineTracer();
  CsgLineTracer(CsgLineTracer&&) noexcept;
  CsgLineTracer& operator=(CsgLineTracer&&) noexcept;

  // The spans of the whole line origin + t·direction (t from -∞ to ∞, tree
  // coordinates) inside the solid: in order, disjoint, each of positive
  // length, touching ones merged.
  std::vector<CsgSpan> spans(const glm::dvec3& origin, const glm::dvec3& direction) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The scene's CSG objects in scene coordinates, as a ray tracer meets them.
class CsgSceneTracer {
 public:
  explicit CsgSceneTracer(const Scene& scene);

  bool empty() const { return solids_.empty(); }

  struct Hit {
    double t = INFINITY;
    int object = -1;             // the scene object
    glm::dvec3 normal{0, 0, 0};  // unit, outward
  };

  // The nearest point of a solid's surface on origin + t·direction with t
  // in [t_lo, t_hi]; `sight`: where an object's backfaces are culled, only
  // where the line enters it.
  Hit nearest(const glm::dvec3& origin, const glm::dvec3& direction, double t_lo, double t_hi, bool sight) const;

  // Whether a solid's surface meets origin + t·direction for t in [t_lo, t_hi].
  bool blocks(const glm::dvec3& origin, const glm::dvec3& direction, double t_lo, double t_hi) const;

 private:
  struct Solid {
    int object;
    bool culled;
    CsgLineTracer tracer;
    glm::dmat3 to_tree;       // the inverse of the placement's linear part
    glm::dvec3 translation;   // the placement's translation
  };
  // The line in a solid's tree coordinates (same parameter t).
  void to_tree(const Solid& s, const glm::dvec3& origin, const glm::dvec3& direction, glm::dvec3& o,
               glm::dvec3& d) const;
  std::vector<Solid> solids_;
};

}  // namespace faisceau
