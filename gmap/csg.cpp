#include "gmap/csg.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace faisceau {
namespace {

// cos and sin of the angle k/n of a turn, from [0, 45°] by the circle's
// symmetries: points that mirror each other across an axis or a diagonal
// do so exactly (at 45° both are sqrt(1/2)), so a rim vertex that should
// lie on a box's diagonal or side plane does, and no corefinement sliver
// of an ulp's width appears there.
void turn_point(int k, int n, double& c, double& s) {
  const long eighths = 8L * n;  // the angle in units of 1/(8n) turn
  long a = (8L * k) % eighths;
  if (a < 0) a += eighths;
  const long quadrant = a / (2L * n), r = a % (2L * n);  // r in [0, 90°)
  const long folded = std::min(r, 2L * n - r);              // in [0, 45°]
  double x = folded == n ? std::sqrt(0.5) : std::cos(M_PI / 4 * double(folded) / double(n));
  double y = folded == n ? std::sqrt(0.5) : std::sin(M_PI / 4 * double(folded) / double(n));
  if (folded != r) std::swap(x, y);
  for (long q = 0; q < quadrant; ++q) {  // a quarter turn: (x, y) -> (-y, x)
    const double t = x;
    x = -y;
    y = t;
  }
  c = x, s = y;
}

// Two unit vectors u, v completing the unit axis w to a right-handed frame,
// chosen from the coordinate axis least aligned with w (deterministic).
void axis_frame(const glm::dvec3& w, glm::dvec3& u, glm::dvec3& v) {
  const glm::dvec3 m = glm::abs(w);
  const glm::dvec3 e = m.x <= m.y && m.x <= m.z ? glm::dvec3(1, 0, 0)
                       : m.y <= m.z             ? glm::dvec3(0, 1, 0)
                                                : glm::dvec3(0, 0, 1);
  u = glm::normalize(glm::cross(w, e));
  v = glm::cross(w, u);
}

// The distance from p to the segment [a, b] in the plane.
double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  const double s = len2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - ax - s * dx, py - ay - s * dy);
}

// Signed distance from a slab-and-radius pair: d_radial and d_axial are the
// signed distances to the side and to the nearer cap plane.
double capped_distance(double d_radial, double d_axial) {
  if (d_radial <= 0 && d_axial <= 0) return std::max(d_radial, d_axial);
  return std::hypot(std::max(d_radial, 0.0), std::max(d_axial, 0.0));
}

// The closest point to p on triangle abc (Ericson, Real-Time Collision
// Detection, 5.1.5).
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// A polyhedron: inside where its winding number (the sum of its triangles'
// signed solid angles, Van Oosterom and Strackee 1983, over 4 pi) is near
// 1; the distance is to its nearest triangle.
double polyhedron_distance(const SolidMesh& mesh, const glm::dvec3& p) {
  double solid_angle = 0, nearest = INFINITY;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    nearest = std::min(nearest, glm::length(p - closest_on_triangle(p, a, b, c)));
    const glm::dvec3 x = a - p, y = b - p, z = c - p;
    const double lx = glm::length(x), ly = glm::length(y), lz = glm::length(z);
    const double numerator = glm::dot(x, glm::cross(y, z));
    const double denominator = lx * ly * lz + glm::dot(x, y) * lz + glm::dot(y, z) * lx + glm::dot(z, x) * ly;
    solid_angle += 2 * std::atan2(numerator, denominator);
  }
  const bool inside = std::fabs(solid_angle) > 2 * M_PI;
  return inside ? -nearest : nearest;
}

double leaf_distance(const CsgTree& tree, const CsgNode& n, const glm::dvec3& p) {
  switch (n.shape) {
    case CsgShape::sphere: return glm::length(p - n.a) - n.radius;
    case CsgShape::box: {
      const glm::dvec3 q = glm::max(n.a - p, p - n.b);  // per axis: positive outside its slab
      const double deepest = std::max({q.x, q.y, q.z});
      return deepest <= 0 ? deepest : glm::length(glm::max(q, glm::dvec3(0)));
    }
    case CsgShape::cylinder: {
      const double length = glm::length(n.b - n.a);
      const glm::dvec3 w = (n.b - n.a) / length;
      const double h = glm::dot(p - n.a, w);
      const double rho = glm::length(p - n.a - h * w);
      return capped_distance(rho - n.radius, std::max(-h, h - length));
    }
    case CsgShape::cone: {
      // In the meridian half-plane (h along the axis, rho from it) the cone
      // is the triangle apex (0, 0), base centre (H, 0), rim (H, R); its
      // surface is the slanted side and the base, not the axis.
      const double height = glm::length(n.b - n.a);
      const glm::dvec3 w = (n.b - n.a) / height;
      const double h = glm::dot(p - n.a, w);
      const double rho = glm::length(p - n.a - h * w);
      const double d = std::min(segment_distance(h, rho, 0, 0, height, n.radius),
                                segment_distance(h, rho, height, 0, height, n.radius));
      const bool inside = h >= 0 && h <= height && rho * height <= n.radius * h;
      return inside ? -d : d;
    }
    case CsgShape::polyhedron: return polyhedron_distance(tree.polyhedra[std::size_t(n.polyhedron)], p);
  }
  return INFINITY;
}

double node_distance(const CsgTree& tree, int index, const glm::dvec3& p) {
  const CsgNode& n = tree.nodes[std::size_t(index)];
  if (n.is_leaf()) return leaf_distance(tree, n, p);
  double d = node_distance(tree, n.children[0], p);
  for (std::size_t k = 1; k < n.children.size(); ++k) {
    const double e = node_distance(tree, n.children[k], p);
    d = n.op == CsgOp::unite ? std::min(d, e) : n.op == CsgOp::intersect ? std::max(d, e) : std::max(d, -e);
  }
  return d;
}

// Turns every triangle away from `inside`, a point strictly inside the
// convex primitive: every face plane then has it on its inner side.
SolidMesh outward(SolidMesh mesh, const glm::dvec3& inside) {
  for (auto& t : mesh.triangles) {
    const glm::dvec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    if (glm::dot(glm::cross(b - a, c - a), a - inside) < 0) std::swap(t[1], t[2]);
  }
  return mesh;
}

// A ring of `segments` points at `radius` around `centre`, in the plane
// normal to the unit vector w, appended to mesh.vertices; returns the first.
std::uint32_t add_rim(SolidMesh& mesh, const glm::dvec3& centre, const glm::dvec3& w, double radius, int segments) {
  glm::dvec3 u, v;
  axis_frame(w, u, v);
  const auto first = std::uint32_t(mesh.vertices.size());
  for (int i = 0; i < segments; ++i) {
    double c, s;
    turn_point(i, segments, c, s);
    mesh.vertices.push_back(centre + radius * (c * u + s * v));
  }
  return first;
}

// A fan from a new vertex at `centre` to the rim starting at `rim`.
void add_fan(SolidMesh& mesh, const glm::dvec3& centre, std::uint32_t rim, int segments) {
  const auto c = std::uint32_t(mesh.vertices.size());
  mesh.vertices.push_back(centre);
  for (int i = 0; i < segments; ++i)
    mesh.triangles.push_back({c, rim + std::uint32_t(i), rim + std::uint32_t((i + 1) % segments)});
}

// Quads between two rims of `segments` points, two triangles each.
void add_band(SolidMesh& mesh, std::uint32_t lower, std::uint32_t upper, int segments) {
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t j = std::uint32_t((i + 1) % segments);
    mesh.triangles.push_back({lower + std::uint32_t(i), lower + j, upper + j});
    mesh.triangles.push_back({lower + std::uint32_t(i), upper + j, upper + std::uint32_t(i)});
  }
}

}  // namespace

double signed_distance_bound(const CsgTree& tree, const glm::dvec3& p) { return node_distance(tree, 0, p); }

SolidMesh tessellate_leaf(const CsgTree& tree, const CsgNode& n, int segments) {
  SolidMesh mesh;
  switch (n.shape) {
    case CsgShape::sphere: {
      // Poles on the y axis; parallels at the polar angles 180° k / bands
      // (by turn_point: the equator is at the centre's height exactly when
      // bands is even, parallels mirror each other exactly).
      const int bands = std::max(2, segments / 2);
      const glm::dvec3 y(0, 1, 0);
      mesh.vertices.push_back(n.a + n.radius * y);
      std::uint32_t previous = 0;
      for (int k = 1; k < bands; ++k) {
        double c, s;
        turn_point(k, 2 * bands, c, s);
        const std::uint32_t rim = add_rim(mesh, n.a + n.radius * c * y, y, n.radius * s, segments);
        if (k == 1)
          for (int i = 0; i < segments; ++i)
            mesh.triangles.push_back({0, rim + std::uint32_t(i), rim + std::uint32_t((i + 1) % segments)});
        else
          add_band(mesh, previous, rim, segments);
        previous = rim;
      }
      const auto south = std::uint32_t(mesh.vertices.size());
      mesh.vertices.push_back(n.a - n.radius * y);
      for (int i = 0; i < segments; ++i)
        mesh.triangles.push_back({south, previous + std::uint32_t(i), previous + std::uint32_t((i + 1) % segments)});
      return outward(std::move(mesh), n.a);
    }
    case CsgShape::cylinder: {
      const glm::dvec3 w = glm::normalize(n.b - n.a);
      const std::uint32_t bottom = add_rim(mesh, n.a, w, n.radius, segments);
      const std::uint32_t top = add_rim(mesh, n.b, w, n.radius, segments);
      add_band(mesh, bottom, top, segments);
      add_fan(mesh, n.a, bottom, segments);
      add_fan(mesh, n.b, top, segments);
      return outward(std::move(mesh), (n.a + n.b) / 2.0);
    }
    case CsgShape::cone: {
      const std::uint32_t rim = add_rim(mesh, n.b, glm::normalize(n.b - n.a), n.radius, segments);
      add_fan(mesh, n.a, rim, segments);  // the side: a fan from the apex
      add_fan(mesh, n.b, rim, segments);  // the base
      return outward(std::move(mesh), (n.a + 3.0 * n.b) / 4.0);
    }
    case CsgShape::box: {
      for (int k = 0; k < 8; ++k)
        mesh.vertices.push_back({k & 1 ? n.b.x : n.a.x, k & 2 ? n.b.y : n.a.y, k & 4 ? n.b.z : n.a.z});
      // Each side: the corners with one coordinate bit fixed, as a quad.
      for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
          const std::uint32_t bit = 1u << axis, s = side ? bit : 0;
          const std::uint32_t p = 1u << ((axis + 1) % 3), q = 1u << ((axis + 2) % 3);
          mesh.triangles.push_back({s, s | p, s | p | q});
          mesh.triangles.push_back({s, s | p | q, s | q});
        }
      return outward(std::move(mesh), (n.a + n.b) / 2.0);
    }
    case CsgShape::polyhedron: return tree.polyhedra[std::size_t(n.polyhedron)];
  }
  return mesh;
}

}  // namespace faisceau
