// CSG solids (docs/scene-format.md, "CSG objects"): a tree of booleans over
// spheres, capped cylinders and cones, boxes and closed polyhedra, in the
// object's own coordinates, placed by the object's transform. Plain data
// and double-precision geometry, no CGAL: the scene holds these, the ray
// tracers follow the true surfaces, and the exact map uses their
// tessellation (tessellate_leaf here; the boolean is gmap/csg_boolean.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gmap/transform.h"

namespace faisceau {

// The scene's `"segments"` on a CSG object: how finely the exact map
// tessellates its curved primitives (docs/scene-format.md, "CSG objects").
constexpr int kCsgDefaultSegments = 64;
constexpr int kCsgMinSegments = 3;
constexpr int kCsgMaxSegments = 1024;  // a sphere of 1024 is 1 M triangles
// Operations nest at most this deep (the root operation is depth 1).
constexpr int kCsgMaxDepth = 16;

enum class CsgOp { unite, intersect, subtract };  // "union", "intersection", "difference"
enum class CsgShape { sphere, cylinder, cone, box, polyhedron };

// A closed triangle mesh, every triangle turned outwards (right-hand rule):
// a polyhedron leaf, or a primitive's tessellation.
struct SolidMesh {
  std::vector<glm::dvec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// One node of the tree: an operation on its children, or a leaf primitive.
struct CsgNode {
  CsgOp op = CsgOp::unite;
  std::vector<int> children;  // indices into CsgTree::nodes; empty for a leaf
  CsgShape shape = CsgShape::sphere;
  // sphere: centre a; cylinder: axis from a to b; cone: apex a, base
  // centre b; box: corners a (min) and b (max).
  glm::dvec3 a{0, 0, 0}, b{0, 0, 0};
  double radius = 0;
  int polyhedron = -1;  // index into CsgTree::polyhedra
  int leaf = -1;        // a leaf's number, in depth-first order from 0
  std::string where;    // its JSON pointer, for messages

  bool is_leaf() const { return children.empty(); }
};

struct CsgTree {
  std::vector<CsgNode> nodes;  // depth-first: nodes[0] is the root, a node precedes its operands
  std::vector<SolidMesh> polyhedra;
  int leaf_count = 0;
};

// A CSG object's solid: its tree and its placement in the scene,
// p_scene = 2^scale_exponent · transform(p_tree) (Scene::scale_exponent).
struct CsgSolid {
  CsgTree tree;
  Transform transform;
  int segments = kCsgDefaultSegments;
};

// Negative inside the solid, positive outside; its magnitude never exceeds
// the distance from `p` to the solid's surface (a lower bound: exact for a
// sphere, the nearest face's distance inside a box). In the tree's own
// coordinates. A polyhedron is judged by its winding number and the
// distance to its nearest triangle (linear in its triangles). In double
// precision: a classification for tests and sampling renderers, not an
// exact predicate (within rounding of the surface its sign may be either).
double signed_distance_bound(const CsgTree& tree, const glm::dvec3& p);

// The closed, outward tessellation of a leaf, in the tree's coordinates
// (docs/scene-format.md, "CSG objects"): a sphere's vertices on
// `segments` meridians and max(2, segments/2) - 1 parallels plus the
// poles; a cylinder's and a cone's on `segments` points around each rim,
// each cap a fan from its centre; a box's 8 corners, 2 triangles a side;
// a polyhedron as given.
// Every vertex lies on the true surface (sines and cosines by the
// circle's symmetries from [0°, 45°]: mirrored points are exact mirrors).
SolidMesh tessellate_leaf(const CsgTree& tree, const CsgNode& leaf, int segments);

}  // namespace faisceau
