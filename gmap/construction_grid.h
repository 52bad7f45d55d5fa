// The construction grid of the image map: a quadtree of the screen whose
// leaves (cells) hold at most a bounded number of the picture's vertices.
// Its lines are fixed edges of the map while it is painted: they keep every
// face small where the picture is dense (CGAL's walks scan whole face
// boundaries), and its corners are where point location starts. A leaf
// splits in four at its midpoints while it holds more than `max_points`
// distinct points (and until it is at most 1/2^min_depth of the screen,
// so that sparse parts still have cells for later paints, shadows and
// mirrors, to walk in), so cells follow the picture's density, not the pixels:
// the same picture at twice the size gives the same grid at twice the
// size (halving is exact in doubles). No CGAL here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

namespace faisceau {

class ConstructionGrid {
 public:
  struct Cell {
    double x0, y0, x1, y1;
  };
  struct Line {
    double x0, y0, x1, y1;  // horizontal or vertical, inside the screen
  };

  // The screen alone, one cell.
  ConstructionGrid(double width, double height);
  // `points`: where the picture's vertices will be (screen coordinates;
  // those off the screen are ignored, repeated ones count once).
  // Every cell is at most 1 / 2^min_depth of the screen's width and
  // height, at least 1 / 2^max_depth.
  ConstructionGrid(double width, double height, std::vector<glm::dvec2> points, std::size_t max_points = 64,
                   int min_depth = 5, int max_depth = 14);

  double width() const { return width_; }
  // Every leaf is at least this deep: the lines at x = k·width / 2^d and
  // y = k·height / 2^d for d up to it cross the whole screen.
  int min_depth() const { return min_depth_; }
  double height() const { return height_; }
  const std::vector<Cell>& cells() const { return cells_; }
  // The split lines, every one from side to side of the node it splits.
  const std::vector<Line>& lines() const { return lines_; }
  // The cell holding p (clamped to the screen; on a split line, the cell
  // on its right or lower side).
  std::size_t cell_at(double x, double y) const;
  // Calls visit(cell) for every cell meeting the closed box while it
  // returns true; false if some call did.
  template <class Visit>
  bool for_cells(double x0, double y0, double x1, double y1, const Visit& visit) const;

 private:
  struct Node {
    double x0, y0, x1, y1;
    std::int32_t child = -1;  // first of four (children ordered: lower-left, lower-right, upper-left, upper-right), or -1
    std::int32_t cell = -1;   // the leaf's cell
  };
  void split(std::size_t node, std::vector<glm::dvec2>& points, std::size_t begin, std::size_t end,
             std::size_t max_points, int min_depth, int depth);
  double width_, height_;
  int min_depth_ = 0;
  std::vector<Node> nodes_;
  std::vector<Cell> cells_;
  std::vector<Line> lines_;
};

template <class Visit>
bool ConstructionGrid::for_cells(double x0, double y0, double x1, double y1, const Visit& visit) const {
  std::int32_t stack[64 * 4];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[std::size_t(stack[--top])];
    if (n.x1 < x0 || n.x0 > x1 || n.y1 < y0 || n.y0 > y1) continue;
    if (n.child < 0) {
      if (!visit(std::size_t(n.cell))) return false;
      continue;
    }
    for (int k = 3; k >= 0; --k) stack[top++] = n.child + k;
  }
  return true;
}

}  // namespace faisceau
