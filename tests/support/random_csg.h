// Random CSG trees for the tests, and a brute-force membership test
// written from the primitives' definitions (docs/scene-format.md), apart
// from gmap/csg.cpp's distance bound and render/csg_trace.cpp's spans.
#pragma once

#include <random>

#include <glm/geometric.hpp>

#include "gmap/csg.h"

namespace faisceau::test {

// The regular octahedron |x - c|_1 <= size as a closed outward mesh.
inline SolidMesh octahedron(const glm::dvec3& c, double size) {
  SolidMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (const double s : {1.0, -1.0}) {
      glm::dvec3 v = c;
      v[axis] += s * size;
      m.vertices.push_back(v);
    }
  // Vertices 0/1: +x/-x, 2/3: +y/-y, 4/5: +z/-z; one face per octant.
  for (const std::uint32_t x : {0u, 1u})
    for (const std::uint32_t y : {2u, 3u})
      for (const std::uint32_t z : {4u, 5u}) {
        // (+x, +y, +z) turns outwards; each negative axis mirrors the order.
        const bool mirrored = ((x == 1) + (y == 3) + (z == 5)) % 2 == 1;
        m.triangles.push_back(mirrored ? std::array<std::uint32_t, 3>{x, z, y} : std::array<std::uint32_t, 3>{x, y, z});
      }
  return m;
}

// Inside the leaf by its definition (open set: strict inequalities).
inline bool brute_inside_leaf(const CsgTree& tree, const CsgNode& n, const glm::dvec3& p) {
  switch (n.shape) {
    case CsgShape::sphere: return glm::dot(p - n.a, p - n.a) < n.radius * n.radius;
    case CsgShape::box: return p.x > n.a.x && p.x < n.b.x && p.y > n.a.y && p.y < n.b.y && p.z > n.a.z && p.z < n.b.z;
    case CsgShape::cylinder:
    case CsgShape::cone: {
      const glm::dvec3 axis = n.b - n.a;
      const double length = glm::length(axis);
      const double h = glm::dot(p - n.a, axis) / length;
      const double rho = glm::length(glm::cross(p - n.a, axis)) / length;
      const double r = n.shape == CsgShape::cylinder ? n.radius : n.radius * h / length;
      return h > 0 && h < length && rho < r;
    }
    case CsgShape::polyhedron: {  // the tests' polyhedra are octahedra: centre = mean of the vertices
      const SolidMesh& m = tree.polyhedra[std::size_t(n.polyhedron)];
      glm::dvec3 c(0);
      for (const auto& v : m.vertices) c += v;
      c /= double(m.vertices.size());
      const glm::dvec3 d = glm::abs(p - c);
      return d.x + d.y + d.z < glm::length(m.vertices[0] - c);
    }
  }
  return false;
}

inline bool brute_inside(const CsgTree& tree, int index, const glm::dvec3& p) {
  const CsgNode& n = tree.nodes[std::size_t(index)];
  if (n.is_leaf()) return brute_inside_leaf(tree, n, p);
  bool in = brute_inside(tree, n.children[0], p);
  for (std::size_t k = 1; k < n.children.size(); ++k) {
    const bool other = brute_inside(tree, n.children[k], p);
    in = n.op == CsgOp::unite ? in || other : n.op == CsgOp::intersect ? in && other : in && !other;
  }
  return in;
}

// A random tree in [-1, 1]^3: operations of 2-3 operands down to `depth`,
// leaves of every shape (polyhedra are octahedra).
class RandomCsg {
 public:
  explicit RandomCsg(std::uint64_t seed) : rng_(seed) {}

  CsgTree tree(int depth) {
    CsgTree t;
    add(t, depth);
    return t;
  }

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  glm::dvec3 point(double r = 1) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }
  glm::dvec3 direction() {
    for (;;) {
      const glm::dvec3 d = point();
      const double l = glm::length(d);
      if (l > 0.1 && l <= 1) return d / l;
    }
  }

 private:
  int add(CsgTree& t, int depth) {
    const int index = int(t.nodes.size());
    t.nodes.emplace_back();
    if (depth > 0 && uniform(0, 1) < 0.75) {
      t.nodes[std::size_t(index)].op = CsgOp(int(uniform(0, 3)));
      const int operands = uniform(0, 1) < 0.5 ? 2 : 3;
      for (int k = 0; k < operands; ++k) {
        const int child = add(t, depth - 1);
        t.nodes[std::size_t(index)].children.push_back(child);
      }
      return index;
    }
    CsgNode& n = t.nodes[std::size_t(index)];
    n.leaf = t.leaf_count++;
    n.shape = CsgShape(int(uniform(0, 5)));
    n.a = point(0.6);
    n.radius = uniform(0.15, 0.6);
    switch (n.shape) {
      case CsgShape::sphere: break;
      case CsgShape::cylinder:
      case CsgShape::cone: n.b = n.a + uniform(0.3, 1.2) * direction(); break;
      case CsgShape::box: {
        const glm::dvec3 half(uniform(0.1, 0.6), uniform(0.1, 0.6), uniform(0.1, 0.6));
        n.b = n.a + half;
        n.a -= half;
        break;
      }
      case CsgShape::polyhedron:
        n.polyhedron = int(t.polyhedra.size());
        t.polyhedra.push_back(octahedron(n.a, n.radius));
        break;
    }
    return index;
  }

  std::mt19937_64 rng_;
};

}  // namespace faisceau::test
