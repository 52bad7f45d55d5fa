// The image map under construction: a planar subdivision of the screen
// [0, W] x [0, H] in exact arithmetic whose faces carry a label (the scene
// face seen there, or kBackground), painted front to back.
//
// It offers the two operations of the thesis (§4.1):
// *cut* and *corefine*. `paint` corefines a projected face with the map:
// the face's boundary cuts the map, then each part of the map inside the
// face takes the face's label where the face is nearer, the nearer-ness
// being given by the caller as a comparison per existing label (an affine
// function on the screen: one exact line splits the part where the two
// faces cross). Edges that end up with the same label on both sides are
// removed, so faces stay maximal.
//
// Implemented with CGAL's Arrangement_2 over Epeck segments, kept out of
// this header (gmap/image_gmap.h carries the result into a CGAL 2-G-map).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "gmap/construction_grid.h"
#include "gmap/exact.h"

namespace faisceau {

class ImageMap {
 public:
  static constexpr int kBackground = -1;

  // The map starts as the screen, one background face.
  ImageMap(int width, int height);
  ~ImageMap();
  ImageMap(ImageMap&&) noexcept;
  ImageMap& operator=(ImageMap&&) noexcept;

  // How the face being painted compares with what a part of the map shows,
  // and the label that part takes where the new face wins (the new face's,
  // or, for a shadow, the existing label with one light turned off).
  struct Comparison {
    enum Kind { nearer, farther, crossing } kind = nearer;
    ScreenAffine nearer_where;  // crossing: > 0 where the new face is nearer
    int label = kBackground;
  };
  using Compare = std::function<Comparison(int existing_label)>;
  // The kind a convex polygon's comparison has when the new face is nearer
  // where `nearer_where` > 0: crossing if its sign changes over the
  // polygon's corners, else nearer where it is positive, farther.
  static Comparison::Kind kind_over(const std::vector<ExactPoint2>& polygon, const ScreenAffine& nearer_where);

  // Paints the convex polygon `polygon` (screen coordinates, either
  // orientation, at least 3 vertices, inside the screen, no three
  // consecutive vertices collinear): wherever `compare` says it is nearer,
  // the map takes the comparison's label. Returns true when some part of
  // the map changed label.
  bool paint(const std::vector<ExactPoint2>& polygon, const Compare& compare);

  // Paints many polygons (each as paint() takes it) with the result of
  // painting them one after the other in the order given, polygon k's
  // comparisons being compare(k, existing label): wherever polygons
  // overlap, each point ends with the label the comparisons of the
  // polygons over it reach in that order. Faster than one paint() per
  // polygon: their edges enter the map in one plane sweep, and each face
  // is relabelled once. Returns true when some part of the map changed
  // label.
  using BatchCompare = std::function<Comparison(std::size_t polygon, int existing_label)>;
  bool paint_batch(const std::vector<std::vector<ExactPoint2>>& polygons, const BatchCompare& compare);

  // Tiles: 4 x 4 quarters of quarters of the screen, tile n = 4 row +
  // column from the lower left. A fresh map (nothing painted, all
  // background) whose construction grid is at least two levels deep is
  // tileable: its grid's lines cut it along the tiles' sides, so that
  // each tile can be an arrangement of its own.
  static constexpr int kTileSide = 4, kTiles = kTileSide * kTileSide;
  ConstructionGrid::Cell tile(int n) const;
  bool tileable() const;
  // Paints a tileable map tile by tile, on set_threads() threads (`compare`
  // is then called from several at once), then joins the tiles: tile n
  // takes the parts inside it of the polygons tiles[n] lists, in that
  // order, as paint_batch would. The caller's comparisons must make the
  // result independent of the order (the nearest face wins at every
  // point), and list in each tile every polygon that shows there.
  bool paint_tiles(const std::vector<std::vector<ExactPoint2>>& polygons,
                   const std::vector<std::vector<std::size_t>>& tiles, const BatchCompare& compare);

  // A segment's supporting line as a map keeps it. Segments built on one
  // line object are collinear with no exact test, and their ends are known
  // to lie on it (a shadow's edge along the edge of the face it falls on).
  using Line = Exact::Line_2;
  // A ring with, for each edge k (point k to k + 1), the line it lies on
  // when the caller knows one (a line some map keeps), or none.
  struct Ring {
    std::vector<ExactPoint2> points;
    std::vector<std::optional<Line>> lines;  // empty, or one per edge
  };
  // The line of the segment a-b when the map has one between these very
  // point objects (read-only: safe beside other readers).
  std::optional<Line> line_of(const ExactPoint2& a, const ExactPoint2& b) const;

  // The same for shapes of any form: each a set of rings with the shape on
  // their left (outer rings counter-clockwise, holes clockwise; simple, and
  // disjoint but for shared points). Their verdicts never cross (no line
  // of equal depth is looked for).
  bool paint_shapes(const std::vector<std::vector<Ring>>& shapes, const BatchCompare& compare);

  // The boundary of the union of the faces whose labels `inside` holds for:
  // rings with the union on their left (as paint_shapes takes them), each
  // edge with its line, with no vertex between two pieces of one segment.
  std::vector<Ring> boundary_of(const std::function<bool(int)>& inside) const;

  // The union of convex polygons (either orientation) inside the screen
  // [0, width] x [0, height], as boundary_of gives it: painted in one batch
  // into a map of its own.
  static std::vector<Ring> union_of(const std::vector<Ring>& polygons, int width, int height);
  // The same by painting every polygon (counter-clockwise) into the map:
  // what union_of falls back on where its count of windings cannot be
  // trusted (segments on different line objects overlapping).
  static std::vector<Ring> painted_union(const std::vector<Ring>& polygons, int width, int height);

  // Called at the start of every paint(), on every ImageMap, while set
  // (bench/gmap_clip_* replays the calls): the polygon as passed (its
  // points shared, not copied) and the label it takes over background.
  using PaintRecorder = std::function<void(const std::vector<ExactPoint2>& polygon, int label)>;
  static void record_paints(PaintRecorder recorder);

  // Relabels whole faces (no geometry): label -> relabel(label).
  void relabel(const std::function<int(int)>& relabel);

  // The labels some face of the map carries (kOutside excluded).
  std::set<int> labels() const;

  // Each face's label and a box around its outer boundary (doubles,
  // rounded outwards): where a label may be, for culling.
  struct LabelBox {
    int label;
    double x0, y0, x1, y1;
  };
  std::vector<LabelBox> label_boxes() const;

  // Each face's label and area in px² (outer boundary less holes), from
  // the exact map's vertices (the shoelace sum of differences from each
  // boundary's first vertex, each rounded from its exact value): slivers
  // thinner than the written map's snap-rounding grid keep their area.
  std::vector<std::pair<int, double>> face_areas() const;

  // The construction grid (gmap/construction_grid.h): its lines become
  // fixed edges of the map, so that faces stay small where the picture is
  // dense. Set it before the first paint; it goes away in merge_equal(),
  // after which the map takes no more paint. Until then every face of the
  // map lies in one of its cells.
  void set_grid(ConstructionGrid grid);
  const ConstructionGrid& grid() const;

  // Threads for painting in tiles (paint_tiles); the map does not depend on it.
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }

  // Gives each face thinner than `width` on average (area below width x
  // perimeter, in doubles: a threshold, not a decision of visibility) the
  // label of the neighbour it shares the longest boundary with (never the
  // outside), so that merge_equal joins them: slivers the written map's
  // snap rounding would squash to zero area go to a neighbour first.
  // Returns the number of faces relabelled.
  std::size_t absorb_slivers(double width);

  // Removes the edges between faces whose labels have the same key (e.g.
  // the same visibility path), so that the final faces are maximal, and the
  // construction grid. Call once, after the last paint.
  void merge_equal(const std::function<long(int)>& key);

  struct Counters {
    std::size_t paints = 0;          // polygons painted (by paint() or in batches)
    std::size_t batches = 0;         // paint_batch() calls
    std::size_t cut_segments = 0;    // polygon edges inserted
    std::size_t depth_splits = 0;    // crossing lines inserted
    std::size_t faces_relabelled = 0;
    std::size_t edges_removed = 0;   // merged after painting
    // Point location (points not found by identity: where a segment starts
    // in no known vertex): points searched for, faces they visited, ring
    // edges tested. Per point they follow the map's local density.
    std::size_t located_points = 0, located_faces_visited = 0, located_edges_tested = 0;
  };
  Counters counters() const;
  // Pairs of labels (new, existing) split along their line of equal depth:
  // where two faces interpenetrate or overlap cyclically.
  const std::set<std::pair<int, int>>& crossings() const { return crossings_; }

  std::size_t face_count() const;
  std::size_t edge_count() const;
  std::size_t vertex_count() const;

  // Every edge of the map with the labels of the faces on its left and
  // right (looking from a to b, in the usual x-right y-up sense of "left";
  // kOutside beyond the screen border).
  struct Edge {
    ExactPoint2 a, b;
    int left, right;
  };
  std::vector<Edge> edges() const;
  static constexpr int kOutside = -2;

  // Checks the arrangement's own validity (CGAL is_valid) and that labels
  // are consistent: the region outside the screen is unlabelled, no edge
  // separates two faces of the same label.
  bool is_valid() const;

  struct Impl;

 private:
  struct Tiled;
  std::unique_ptr<Impl> impl_;
  int width_ = 1, height_ = 1, threads_ = 1;
  Counters counters_;
  std::set<std::pair<int, int>> crossings_;
};

}  // namespace faisceau
