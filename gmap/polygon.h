// Input polygons in 3D: the contract's planarity and degeneracy rules
// (docs/scene-format.md) and the split of non-planar polygons.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace faisceau {

enum class PolygonKind { planar, non_planar, degenerate };

struct PolygonShape {
  PolygonKind kind = PolygonKind::degenerate;
  glm::dvec3 normal{0, 0, 0};  // unit Newell normal (right-hand rule)
  double offset = 0;           // dot(normal, centroid)
};

// Newell normal, not normalised: twice the vector area. Computed relative
// to the first vertex so that far-from-origin polygons keep their digits.
glm::dvec3 newell_vector(const std::vector<glm::dvec3>& points);

// Removes consecutive (cyclically) repeated vertices, corners indexing
// `points` at equal points whatever their index: zero-length edges.
void remove_repeated_vertices(std::vector<std::uint32_t>& corners, const std::vector<glm::dvec3>& points);

// Planar: every vertex within 1e-7 x bbox diagonal of the plane through the
// centroid with the Newell normal. Degenerate: fewer than 3 distinct
// vertices, or area below 1e-12 x diagonal squared.
PolygonShape classify_polygon(const std::vector<glm::dvec3>& points);

// Splits a polygon into triangles (ear clipping in its Newell plane); used
// for non-planar polygons, whose pieces are then planar. Triangles of zero
// area are left out.
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<glm::dvec3>& points,
                                                    const glm::dvec3& normal);

}  // namespace faisceau
