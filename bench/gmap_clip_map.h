// A prototype, not product code: the image map's paint-over-background
// done on a CGAL 2-G-map itself (Linear_cell_complex_for_generalized_map
// <2,2> over Epeck), the thesis's Weiler–Atherton-style clip, to measure
// against ImageMap's Arrangement_2 (issue 3, item 3; bench/gmap_clip_bench).
//
// paint(polygon, label): the polygon's edges walk the map from vertex to
// vertex, cutting the edges they cross (insert_point_in_cell_1) and adding
// their pieces inside faces (insert_cell_1_in_cell_2, or a dangling edge
// to a vertex inside a face); the faces inside it that showed background
// take the label; edges with the same label on two different faces go
// (remove_cell<1>). Holes stay the G-map way: an edge with one face on both
// sides is never removed (it is the fictive edge joining a hole), and a
// polygon inside a face without touching it is joined to the face's
// boundary by a horizontal bridge.
//
// The 2-G-map is unoriented; each dart carries an orientation bit (darts
// alpha_i-linked have opposite bits) so that a "positive" dart is a
// halfedge leaving its vertex with its face on the left, which tells the
// inside of a polygon from its outside and orders the edges around a vertex.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <vector>

#include "gmap/exact.h"

namespace faisceau {

class GMapClip {
 public:
  static constexpr int kBackground = -1;

  // The screen [0, W] x [0, H], cut by a fixed construction grid of `cell`
  // pixels (as ImageMap's: it keeps faces small, since a walk scans whole
  // faces) or, with cell = 0, not cut at all.
  GMapClip(int width, int height, double cell);
  ~GMapClip();

  // Paints the convex polygon (either orientation, at least 3 vertices,
  // inside the screen, no three consecutive vertices collinear) with
  // `label` where the map shows background. Returns true when a face
  // changed label.
  bool paint(const std::vector<ExactPoint2>& polygon, int label);

  // Removes the construction grid where it separates equal labels (as
  // ImageMap::merge_equal with the label as key). Call after the last paint.
  void merge_grid();

  struct Counters {
    std::size_t paints = 0;
    std::size_t located = 0;          // polygon vertices found by a point-in-face search
    std::size_t faces_walked = 0;     // faces whose boundary a walk scanned
    std::size_t edges_scanned = 0;    // edges tested against a polygon edge in those scans
    std::size_t edges_cut = 0;        // map edges split (insert_point_in_cell_1)
    std::size_t edges_inserted = 0;   // polygon edge pieces added (incl. dangling)
    std::size_t edges_followed = 0;   // polygon edge pieces already in the map
    std::size_t bridges = 0;          // fictive edges to polygons inside a face
    std::size_t faces_relabelled = 0;
    std::size_t edges_removed = 0;    // remove_cell<1>
    std::size_t vertices_removed = 0; // remove_cell<0>
    std::size_t exact_orientations = 0;  // orientation tests the interval filter left undecided
  };
  const Counters& counters() const;

  // Per label (kBackground included): the exact area, and the number of
  // 2-cells (one per connected region once merged).
  std::map<int, ExactFT> areas() const;
  std::map<int, std::size_t> regions() const;
  std::size_t darts() const;
  std::size_t faces() const;

  // CGAL's is_valid(), the orientation bits alternating, one label per
  // 2-cell, and no removable edge left (two faces, one label, not fixed).
  bool is_valid() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace faisceau
