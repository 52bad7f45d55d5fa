// The image as a CGAL 2-dimensional generalized map
// (Linear_cell_complex_for_generalized_map<2,2>): the product of the
// visibility pipeline, built from the rounded (snapped) planar map.
//
// Darts: two per side of every edge; alpha0 joins the two ends of an edge
// side, alpha1 the two edges of a face at a vertex, alpha2 the two sides of
// an edge (free on the screen border). 2-cells are the regions, each with a
// label attribute; 0-cells carry the points.
//
// Holes, the G-map way: a 2-cell is one connected ring of darts, so every
// hole of a region is joined to the region's outer boundary by a *fictive*
// edge (a bridge between two vertices, crossing nothing), marked on its
// darts and left out of everything drawn or written. With the bridges the
// counts mean what they should: one 2-cell per region, and Euler's formula
// for the screen disc, V - E + F = 1, holds.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace faisceau {

// A region of the rounded map: label, outer ring (positive shoelace area)
// then holes (negative), all simple, coordinates exact doubles.
struct PlanarFace {
  int label = 0;
  std::vector<std::vector<glm::dvec2>> rings;
};

struct ImageGMapStats {
  std::size_t darts = 0, vertices = 0, edges = 0, fictive_edges = 0, faces = 0;
  long euler() const { return long(vertices) - long(edges) + long(faces); }
};

class ImageGMap {
 public:
  // `faces` must partition the screen (as snap rounding guarantees).
  explicit ImageGMap(const std::vector<PlanarFace>& faces);
  ~ImageGMap();

  ImageGMapStats stats() const;
  // CGAL's is_valid(), one attribute per 2-cell and per 0-cell, alpha2 free
  // only on the screen border, Euler's formula for the disc.
  bool is_valid(std::vector<std::string>* problems = nullptr) const;

  // The regions read back from the 2-cells, fictive edges left out: one
  // entry per 2-cell, rings split at vertices a boundary passes twice.
  std::vector<PlanarFace> faces() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace faisceau
