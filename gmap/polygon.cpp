#include "gmap/polygon.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace faisceau {

glm::dvec3 newell_vector(const std::vector<glm::dvec3>& points) {
  glm::dvec3 n(0.0);
  const glm::dvec3 o = points.front();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::dvec3 a = points[i] - o, b = points[(i + 1) % points.size()] - o;
    n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  return n;
}

void remove_repeated_vertices(std::vector<std::uint32_t>& corners, const std::vector<glm::dvec3>& points) {
  const auto same = [&](std::uint32_t a, std::uint32_t b) { return points[a] == points[b]; };
  corners.erase(std::unique(corners.begin(), corners.end(), same), corners.end());
  while (corners.size() > 1 && same(corners.front(), corners.back())) corners.pop_back();
}

namespace {

// The points' bounding box.
void bounds(const std::vector<glm::dvec3>& points, glm::dvec3& lo, glm::dvec3& hi) {
  lo = hi = points.front();
  for (const auto& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
}

// The exponent e of the box's largest side (in [2^(e-1), 2^e)):
// differences of corners times 2^-e fit in a unit box.
int unit_exponent(const glm::dvec3& extent) {
  int e = 0;
  std::frexp(std::max({extent.x, extent.y, extent.z}), &e);
  return e;
}

}  // namespace

PolygonShape classify_polygon(const std::vector<glm::dvec3>& points) {
  PolygonShape shape;
  if (points.size() < 3) return shape;
  glm::dvec3 lo, hi;
  bounds(points, lo, hi);
  // The tests on differences of corners scaled by a power of two to a unit
  // box: exact, and the same for the polygon at any scale (squares of
  // 1e-160 underflow, of 1e160 overflow).
  const glm::dvec3 extent = hi - lo;
  const int e = unit_exponent(extent);
  // (Differences are taken first, then scaled: at ordinary scales the very
  // numbers of the unscaled formulas, times a power of two.)
  const auto scaled = [e](const glm::dvec3& v) {
    return glm::dvec3(std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e));
  };
  std::vector<glm::dvec3> from_first, from_lo;  // newell_vector's differences, and the centroid's
  from_first.reserve(points.size());
  from_lo.reserve(points.size());
  glm::dvec3 centroid(0.0);
  for (const auto& p : points) {
    from_first.push_back(scaled(p - points.front()));
    from_lo.push_back(scaled(p - lo));
    centroid += from_lo.back();
  }
  centroid /= double(points.size());
  const double diagonal = glm::length(scaled(extent));
  const glm::dvec3 n = newell_vector(from_first);
  const double area = 0.5 * glm::length(n);
  if (!(area >= 1e-12 * diagonal * diagonal) || area == 0) return shape;
  shape.normal = n / glm::length(n);
  double deviation = 0;
  for (const auto& p : from_lo) deviation = std::max(deviation, std::fabs(glm::dot(shape.normal, p - centroid)));
  shape.kind = deviation <= 1e-7 * diagonal ? PolygonKind::planar : PolygonKind::non_planar;
  shape.offset = glm::dot(shape.normal, lo + glm::dvec3(std::ldexp(centroid.x, e), std::ldexp(centroid.y, e),
                                                        std::ldexp(centroid.z, e)));
  return shape;
}

namespace {

// Twice the signed area of (a, b, c) in the projection.
double orient(const std::array<double, 2>& a, const std::array<double, 2>& b,
              const std::array<double, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

}  // namespace

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<glm::dvec3>& points,
                                                    const glm::dvec3& normal) {
  // Project along the dominant axis of the normal, keeping the winding
  // counter-clockwise (positive area).
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::fabs(normal[k]) > std::fabs(normal[axis])) axis = k;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const bool flip = normal[axis] < 0;
  // Differences scaled by a power of two to a unit box, as in
  // classify_polygon: the same triangles at any scale.
  glm::dvec3 lo, hi;
  bounds(points, lo, hi);
  const int e = unit_exponent(hi - lo);
  const auto scaled = [e](double x) { return std::ldexp(x, -e); };
  std::vector<std::array<double, 2>> q;
  for (const auto& p : points)
    q.push_back({scaled(p[u] - points[0][u]), scaled(flip ? -(p[v] - points[0][v]) : p[v] - points[0][v])});

  std::vector<int> ring(points.size());
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = int(i);
  std::vector<std::array<int, 3>> triangles;
  auto emit = [&](int a, int b, int c) {
    const auto d = [&](int from, int to) {
      const glm::dvec3 v = points[to] - points[from];
      return glm::dvec3(scaled(v.x), scaled(v.y), scaled(v.z));
    };
    const double area2 = glm::length(glm::cross(d(a, b), d(a, c)));
    if (area2 > 0) triangles.push_back({a, b, c});
  };
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    std::size_t ear = n, best = 0;
    double best_orient = -INFINITY;
    for (std::size_t i = 0; i < n && ear == n; ++i) {
      const int a = ring[(i + n - 1) % n], b = ring[i], c = ring[(i + 1) % n];
      const double o = orient(q[a], q[b], q[c]);
      if (o > best_orient) {
        best_orient = o;
        best = i;
      }
      if (o <= 0) continue;
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j) {
        const int p = ring[j];
        if (p == a || p == b || p == c) continue;
        empty = !(orient(q[a], q[b], q[p]) >= 0 && orient(q[b], q[c], q[p]) >= 0 &&
                  orient(q[c], q[a], q[p]) >= 0);
      }
      if (empty) ear = i;
    }
    // No clean ear only happens with rounding on near-degenerate input:
    // cut the most convex corner, which keeps the pieces covering the polygon.
    if (ear == n) ear = best;
    emit(ring[(ear + n - 1) % n], ring[ear], ring[(ear + 1) % n]);
    ring.erase(ring.begin() + long(ear));
  }
  emit(ring[0], ring[1], ring[2]);
  return triangles;
}

}  // namespace faisceau
