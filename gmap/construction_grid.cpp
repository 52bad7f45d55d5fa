#include "gmap/construction_grid.h"

#include <algorithm>
#include <cmath>

namespace faisceau {

ConstructionGrid::ConstructionGrid(double width, double height) : width_(width), height_(height) {
  nodes_.push_back({0, 0, width, height, -1, 0});
  cells_.push_back({0, 0, width, height});
}

ConstructionGrid::ConstructionGrid(double width, double height, std::vector<glm::dvec2> points,
                                   std::size_t max_points, int min_depth, int max_depth)
    : width_(width), height_(height) {
  points.erase(std::remove_if(points.begin(), points.end(),
                              [&](const glm::dvec2& p) {
                                return !(p.x >= 0 && p.x <= width && p.y >= 0 && p.y <= height);
                              }),
               points.end());
  std::sort(points.begin(), points.end(),
            [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  nodes_.push_back({0, 0, width, height});
  max_depth = std::clamp(max_depth, 0, 40);
  min_depth_ = std::clamp(min_depth, 0, max_depth);
  split(0, points, 0, points.size(), std::max<std::size_t>(max_points, 1), min_depth_, max_depth);
  // A node too small to halve stops short (a screen narrower than 2^-depth px).
  for (const Cell& c : cells_)
    while (min_depth_ > 0 && (c.x1 - c.x0 > width / std::ldexp(1.0, min_depth_) ||
                              c.y1 - c.y0 > height / std::ldexp(1.0, min_depth_)))
      --min_depth_;
}

void ConstructionGrid::split(std::size_t node, std::vector<glm::dvec2>& points, std::size_t begin, std::size_t end,
                             std::size_t max_points, int min_depth, int depth) {
  const Node n = nodes_[node];
  if ((end - begin <= max_points && min_depth <= 0) || depth == 0) {
    nodes_[node].cell = std::int32_t(cells_.size());
    cells_.push_back({n.x0, n.y0, n.x1, n.y1});
    return;
  }
  // Midpoints of doubles, exact at any depth a screen reaches.
  const double xm = n.x0 + (n.x1 - n.x0) / 2, ym = n.y0 + (n.y1 - n.y0) / 2;
  if (!(n.x0 < xm && xm < n.x1 && n.y0 < ym && ym < n.y1)) {  // too small to halve
    nodes_[node].cell = std::int32_t(cells_.size());
    cells_.push_back({n.x0, n.y0, n.x1, n.y1});
    return;
  }
  lines_.push_back({xm, n.y0, xm, n.y1});
  lines_.push_back({n.x0, ym, n.x1, ym});
  const std::int32_t child = std::int32_t(nodes_.size());
  nodes_[node].child = child;
  nodes_.push_back({n.x0, n.y0, xm, ym});
  nodes_.push_back({xm, n.y0, n.x1, ym});
  nodes_.push_back({n.x0, ym, xm, n.y1});
  nodes_.push_back({xm, ym, n.x1, n.y1});
  // Points on a split line go to the right or lower child, as cell_at does.
  const auto lower = std::partition(points.begin() + long(begin), points.begin() + long(end),
                                    [&](const glm::dvec2& p) { return p.y < ym; });
  const std::size_t mid = std::size_t(lower - points.begin());
  const std::size_t lower_left = std::size_t(std::partition(points.begin() + long(begin), lower,
                                                            [&](const glm::dvec2& p) { return p.x < xm; }) -
                                             points.begin());
  const std::size_t upper_left = std::size_t(std::partition(lower, points.begin() + long(end),
                                                            [&](const glm::dvec2& p) { return p.x < xm; }) -
                                             points.begin());
  split(std::size_t(child), points, begin, lower_left, max_points, min_depth - 1, depth - 1);
  split(std::size_t(child) + 1, points, lower_left, mid, max_points, min_depth - 1, depth - 1);
  split(std::size_t(child) + 2, points, mid, upper_left, max_points, min_depth - 1, depth - 1);
  split(std::size_t(child) + 3, points, upper_left, end, max_points, min_depth - 1, depth - 1);
}

std::size_t ConstructionGrid::cell_at(double x, double y) const {
  std::size_t node = 0;
  while (nodes_[node].child >= 0) {
    const Node& n = nodes_[node];
    const double xm = n.x0 + (n.x1 - n.x0) / 2, ym = n.y0 + (n.y1 - n.y0) / 2;
    node = std::size_t(n.child) + (y < ym ? 0 : 2) + (x < xm ? 0 : 1);
  }
  return std::size_t(nodes_[node].cell);
}

}  // namespace faisceau
