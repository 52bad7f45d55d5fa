// The regular grid of a scene (thesis §4.2.1.1, step 3 of the direct
// algorithm): nx × ny × nz cells over the bounding box of the scene's
// faces, each cell listing the faces whose bounding box meets it, and the
// walks of the cells a segment, a ray or a convex beam meets, front to back.
//
// Conservative, on the exact double coordinates of the input: a cell the
// exact segment or beam touches, even only at an edge or a corner of the
// cell, is visited, and a face is listed in every cell its bounding box
// touches. A cell is skipped only when a test in doubles with a proven
// error bound (scene_grid.cpp) shows it strictly apart; the tests are the
// complete separating-axis tests, so the extra cells are those within a
// few ulps of the segment or beam. No CGAL here.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "gmap/scene.h"

namespace faisceau {

// A non-owning reference to a callable taking an index (a cell or a face),
// valid during the call it is passed to. The callable returns bool (false
// stops the walk) or nothing (never stops). Cheaper than std::function:
// walks call it once per cell.
class IndexVisitor {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, IndexVisitor>>>
  IndexVisitor(F&& f)  // implicit, so that a lambda can be passed as it is
      : object_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
        call_([](void* object, std::uint32_t index) {
          auto& g = *static_cast<std::remove_reference_t<F>*>(object);
          if constexpr (std::is_void_v<decltype(g(index))>) {
            g(index);
            return true;
          } else {
            return bool(g(index));
          }
        }) {}

  bool operator()(std::uint32_t index) const { return call_(object_, index); }

 private:
  void* object_;
  bool (*call_)(void*, std::uint32_t);
};

// How far a ConvexBeam goes along its sight lines.
enum class BeamExtent {
  front,  // from the apex to the polygon's plane (orthographic: from infinitely far before it)
  whole,  // from the apex through the polygon to infinity (orthographic: the whole prism)
};

// A convex beam without a camera (beams/beam.h builds one from a camera):
// the sight lines from an apex, or along a direction, through a convex
// polygon; for a light beam, the apex is the light and the polygon a face.
// The polygon has at least 3 corners, in order around it (one that is not
// convex is walked conservatively, as a shape containing its hull).
struct ConvexBeam {
  bool orthographic = false;
  Vec3 apex{0, 0, 0};       // perspective
  Vec3 direction{0, 0, 1};  // orthographic: the direction the sight lines go
  std::vector<Vec3> polygon;
  BeamExtent extent = BeamExtent::front;

  static ConvexBeam from_apex(const Vec3& apex, std::vector<Vec3> polygon, BeamExtent extent);
  static ConvexBeam along(const Vec3& direction, std::vector<Vec3> polygon, BeamExtent extent);
};

// How fine the grid is.
struct GridOptions {
  // λ: the grid has about λ·N cells for N faces, split across the axes in
  // proportion to the box (cells as close to cubes as the counts allow; an
  // axis along which the scene is thinner than a cell gets one cell).
  // bench/grid_bench.cpp measured 2 as a good value for shadow segments
  // and light beams, each face then in 2 or 3 cells (BENCHMARKS.md, "Scene
  // grid").
  double cells_per_face = 2;
  std::uint32_t max_cells = 1u << 22;      // 16 MiB of cell offsets
  std::uint64_t max_entries = 1ull << 27;  // face references (512 MiB); the grid coarsens to fit
};

// An axis-aligned box, closed; sides may be infinite where a walk needs it.
struct GridBox {
  Vec3 lo, hi;
};

// Remembers which faces a walk has already offered (SceneGrid::offer_faces),
// so that a face listed in several cells is offered once per walk.
class FaceMailbox {
 public:
  explicit FaceMailbox(std::size_t face_count) : stamps_(face_count, 0) {}
  void clear();                          // a new walk: O(1)
  bool first_offer(std::uint32_t face);  // true the first time since clear()

 private:
  std::vector<std::uint32_t> stamps_;
  std::uint32_t walk_ = 1;
};

class SceneGrid {
 public:
  // Keeps a reference to `scene` (the faces' corners), which must outlive
  // the grid. Throws std::invalid_argument on a non-finite coordinate, and
  // std::length_error if even one cell holds more than max_entries faces.
  explicit SceneGrid(const Scene& scene, const GridOptions& options = {});

  const Scene& scene() const { return *scene_; }
  int dim(int axis) const { return dims_[axis]; }
  std::uint32_t cell_count() const { return cell_count_; }
  std::size_t entry_count() const { return entries_.size(); }
  // Wall k of an axis, k in [0, dim]: cell i spans [wall(i), wall(i + 1)].
  // Walls are non-decreasing doubles, the first and last the bounds of the
  // faces' corners; every test uses these very doubles.
  double wall(int axis, int k) const { return walls_[axis][k]; }
  GridBox bounds() const;

  std::uint32_t cell_id(int x, int y, int z) const {
    return std::uint32_t(x) + std::uint32_t(dims_[0]) * (std::uint32_t(y) + std::uint32_t(dims_[1]) * std::uint32_t(z));
  }
  std::array<int, 3> cell_coords(std::uint32_t cell) const;
  GridBox cell_box(std::uint32_t cell) const;

  // The faces listed in a cell, ascending.
  struct FaceList {
    const std::uint32_t* first;
    const std::uint32_t* last;
    const std::uint32_t* begin() const { return first; }
    const std::uint32_t* end() const { return last; }
    std::size_t size() const { return std::size_t(last - first); }
  };
  FaceList faces(std::uint32_t cell) const;
  // The bounding box of a face's corners.
  GridBox face_box(std::uint32_t face) const;

  // The cells the segment {origin + t·direction : t_min <= t <= t_max}
  // touches, in order of the parameter where it enters them (t_max may be
  // +infinity: a ray). Returns false if the visitor stopped the walk.
  bool for_each_cell(const Vec3& origin, const Vec3& direction, double t_min, double t_max, IndexVisitor visit) const;
  // The same for the segment from p to q exactly (no rounded direction).
  bool for_each_cell_on_segment(const Vec3& p, const Vec3& q, IndexVisitor visit) const;
  // The cells the beam touches, slab by slab along the axis its sight lines
  // follow most (the largest coordinate of the polygon's centroid minus the
  // apex, or of the direction): the slab holding the apex first, then
  // slabs by increasing distance from it (orthographic: from the side the
  // sight lines come from). Within a slab, halves nearer the apex first.
  // A degenerate beam (apex in the polygon's plane, or direction parallel
  // to it) is flat, and walked conservatively like the others. Throws
  // std::invalid_argument for fewer than 3 corners or a non-finite one.
  bool for_each_cell(const ConvexBeam& beam, IndexVisitor visit) const;

  // The cells whose closed box meets a closed box: x0, x1, y0, y1, z0, z1
  // (empty when some first > last), and the box of such a block of cells.
  std::array<int, 6> cell_range(const GridBox& box) const;
  GridBox range_box(const std::array<int, 6>& range) const;

  // The first cell whose upper wall is >= x, the last whose lower wall is
  // <= x (clamped to the grid): the cells of an axis holding x are between.
  int first_cell(int axis, double x) const;
  int last_cell(int axis, double x) const;

  // Offers to `visit` the faces of `cell` that `mailbox` has not seen since
  // its last clear(). Returns false if the visitor stopped.
  bool offer_faces(std::uint32_t cell, FaceMailbox& mailbox, IndexVisitor visit) const;

  // Candidates, ascending and unique: a superset of the faces meeting the
  // closed segment [p, q] (what may block it) or the beam. Faces of the
  // visited cells whose own bounding box is shown apart are left out.
  std::vector<std::uint32_t> faces_in_segment(const Vec3& p, const Vec3& q) const;
  std::vector<std::uint32_t> faces_in_beam(const ConvexBeam& beam) const;

 private:
  int guess_cell(int axis, double x) const;

  const Scene* scene_;
  std::array<int, 3> dims_{0, 0, 0};
  std::uint32_t cell_count_ = 0;
  std::array<std::vector<double>, 3> walls_;
  std::array<double, 3> cells_per_unit_{0, 0, 0};  // dims / extent, to guess a cell
  std::vector<std::uint32_t> cell_start_;  // CSR: faces of cell c at entries_[cell_start_[c] .. cell_start_[c + 1])
  std::vector<std::uint32_t> entries_;
};

}  // namespace faisceau
