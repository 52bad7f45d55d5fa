// Snap rounding of the exact image map to doubles (docs/map-format.md:
// "the written map, after rounding to doubles, must itself be valid").
//
// Rounding each vertex of the exact map to the nearest double breaks it
// where vertices are closer than a double's spacing or within an ulp of an
// edge: repeated vertices, zero-area or self-touching rings, inverted
// slivers. Snap rounding (Greene-Yao, Hobby, Guibas-Marimont) does not:
// on a uniform grid of spacing g, the pixels are the half-open squares
// [(i - 1/2) g, (i + 1/2) g) x [(j - 1/2) g, (j + 1/2) g) centred on the grid
// points (i g, j g); a pixel is *hot* when it holds a vertex of the map (so a
// vertex goes to its nearest grid point, a tie upwards). Every edge becomes
// the polyline through the centres of the hot pixels it meets, in order
// along the edge. The result is a planar map again (its segments meet only
// at grid points: they never cross, nor pass through a grid point in their
// interior) with the topology of the exact map, except that parts narrower
// than a pixel collapse; every point moves by less than a pixel.
//
// Orientation: points are (x, y) as given; "left" of a directed edge a -> b
// is the side where (b - a) x (p - a) > 0, i.e. CGAL's left (the face of a
// halfedge) and counter-clockwise with x right and y up. On a screen with y
// down this is the side seen on the right when looking from a to b (the map
// file's `right`, docs/map-format.md). Outer
// rings have positive shoelace area 0.5 sum(x_i y_{i+1} - x_{i+1} y_i), so
// the face is on the left of each ring edge, holes included.
//
// The method is in snap_rounding.cpp (CGAL stays there).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec2.hpp>

#include "gmap/exact.h"

namespace faisceau {

// An edge of the exact map with the labels of the faces on its left and
// right (see above).
struct ExactEdge {
  ExactPoint2 a, b;
  int left, right;
};

// A face of the rounded map: outer ring first (positive shoelace area), then
// holes (negative). Every ring is simple (a boundary passing a vertex twice
// is split there), without repeated vertices, of nonzero area; holes may
// touch the outer ring or each other at a point.
struct RoundedFace {
  int label;
  std::vector<std::vector<glm::dvec2>> rings;
};

// An edge of the rounded map, with the labels on its left and right.
struct RoundedEdge {
  glm::dvec2 a, b;
  int left, right;
};

struct SnapStats {
  std::size_t hot_pixels = 0;       // distinct rounded vertices
  std::size_t candidates = 0;       // (edge, hot pixel) pairs the interval filter could not reject
  std::size_t detours = 0;          // edges routed through a hot pixel besides their endpoints'
  std::size_t collapsed_edges = 0;  // edges whose two ends fall in one pixel
  std::size_t shared_segments = 0;  // rounded segments that several exact edges snapped onto
  std::size_t edges_merged = 0;     // rounded segments dropped: the same label on both sides
  // Both stay 0 (asserted in builds with assertions): faces whose sides
  // disagree on their label, components that are not planar.
  std::size_t label_conflicts = 0;
  std::size_t topology_errors = 0;
};

struct RoundedMap {
  std::vector<RoundedFace> faces;  // every face but the outside one
  std::vector<RoundedEdge> edges;  // every edge, screen border included
  SnapStats stats;
};

// Snap-rounds the exact planar subdivision given by its edges.
//
// Input: the edges of a planar subdivision of the screen [0, W] x [0, H]
// (edges meet only at shared endpoints, no overlaps; a vertex inside another
// edge is tolerated; zero-length edges are ignored), in any order and
// direction, each with the labels of its two sides; the border edges have
// `outside_label` on their outer side.
// `grid`: the spacing g, a power of two; coordinates divided by g must stay
// below 2^52 (the default 2^-32 allows screens up to 2^20 px; the rounded
// coordinates, multiples of g, are exact doubles).
//
// Output: the faces of the rounded map but the outside one, and its edges.
// Every rounded face has the label of the exact face it comes from; an
// exact face narrower than a pixel may vanish (collapse) or split where a
// neck collapses (its pieces keep its label). There is no edge with the
// same label on both sides: faces of equal label that touch along an edge
// merge (otherwise faces need not be maximal), and no vertex between two
// collinear edges only. The faces partition [0, W] x [0, H] exactly when
// the screen corners are grid points (integers W, H are); every edge of a
// face's rings is one of `edges`.
//
// Deterministic: the same input in the same order gives the same output.
// Throws std::invalid_argument when `grid` is not a positive power of two
// or a coordinate is too large for it.
RoundedMap snap_round(const std::vector<ExactEdge>& edges, int outside_label, double grid = 0x1p-32);

}  // namespace faisceau
