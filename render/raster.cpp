// Signed-area accumulation (render/raster.h). Each boundary edge, oriented
// as its ring, is cut at every row and column line into pieces inside one
// pixel. For a piece from (u0, v0) to (u1, v1) in its pixel's local
// coordinates, with cover c = v_start - v_end (positive going up: the
// contract's outer rings have the region on the right of an upward edge,
// y down), Green's theorem gives the region's area and first moments in
// the pixel as sums over pieces of the trapezoid between the piece and the
// pixel's right side,
//   area += c (1 - (u0 + u1)/2)
//   ∫u   += c (1 - (u0² + u0 u1 + u1²)/3) / 2
//   ∫v   += c ((v0 + v1)/2 - (2 u0 v0 + u0 v1 + u1 v0 + 2 u1 v1)/6)
// and every pixel further right in the row gets the whole strip,
//   area += c,  ∫u += c/2,  ∫v += c (v0 + v1)/2.
// Sorting the pieces row by row and sweeping each row left to right turns
// the strips into running sums: pixels with pieces are the cells, runs
// between them the spans, whose cover (an integer in exact arithmetic: the
// winding number) is rounded to that integer.
//
// Outside the output: an edge's parts above and below are dropped (they
// cover no output row), parts to the right too (they only cover pixels
// further right), and parts to the left are moved onto x = 0, vertically
// (the strips they give to the row are what the whole part gave). Every
// piece is computed from its edge's endpoints taken top first whatever the
// ring's direction, so the two regions along a shared edge accumulate the
// same pieces with opposite signs.
#include "render/raster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/common.hpp>

#include "gmap/progress.h"

namespace faisceau {

void RegionCoverage::add_piece(int column, int row, glm::dvec2 a, glm::dvec2 b, double sign) {
  const double u0 = a.x - column, v0 = a.y - row, u1 = b.x - column, v1 = b.y - row;
  if (a == b) return;  // a point: no boundary inside the pixel
  // A piece with no cover (horizontal) still makes its pixel a cell: the
  // runs between cells must have no boundary inside.
  const double c = sign * std::abs(v1 - v0);
  pieces_.push_back({std::uint64_t(row) << 32 | std::uint32_t(column), c * (1 - (u0 + u1) / 2), c,
                     c * (1 - (u0 * u0 + u0 * u1 + u1 * u1) / 3) / 2,
                     c * ((v0 + v1) / 2 - (2 * u0 * v0 + u0 * v1 + u1 * v0 + 2 * u1 * v1) / 6), c * (v0 + v1) / 2});
}

// A piece of an edge inside one row; the order of a and b does not matter
// (`sign` carries the direction).
void RegionCoverage::add_row_piece(int row, glm::dvec2 a, glm::dvec2 b, double sign, int width) {
  if (a.x > b.x) std::swap(a, b);
  if (b.x <= 0) return add_piece(0, row, {0, a.y}, {0, b.y}, sign);
  if (a.x >= width) return;
  if (a.x >= 0 && b.x <= std::floor(a.x) + 1 && b.x <= width)  // within one column (most pieces)
    return add_piece(int(a.x), row, a, b, sign);
  // y where the piece crosses x, within the piece's y range.
  const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
  const double dydx = (b.y - a.y) / (b.x - a.x);
  const auto y_at = [&](double x) {
    return x == a.x ? a.y : x == b.x ? b.y : std::clamp(a.y + (x - a.x) * dydx, lo, hi);
  };
  glm::dvec2 from = a;
  if (a.x < 0) {
    from = {0, y_at(0)};
    add_piece(0, row, {0, a.y}, from, sign);
  }
  const double end = std::min(b.x, double(width));
  for (int column = int(std::floor(from.x)); from.x < end; ++column) {
    const double x = std::min(end, double(column + 1));
    const glm::dvec2 to{x, y_at(x)};
    add_piece(column, row, from, to, sign);
    from = to;
  }
}

// The edge's part between the lines y = top and y = bottom (whole rows).
void RegionCoverage::add_edge(glm::dvec2 p, glm::dvec2 q, int width, double top, double bottom) {
  if (p.y == q.y) {  // no cover, but it marks the pixels it crosses
    if (p.y >= top && p.y < bottom) add_row_piece(int(p.y), p, q, 0, width);
    return;
  }
  double sign = -1;  // going down
  if (p.y > q.y) std::swap(p, q), sign = 1;
  top = std::max(p.y, top), bottom = std::min(q.y, bottom);
  if (!(top < bottom)) return;
  const double dxdy = (q.x - p.x) / (q.y - p.y);
  const auto x_at = [&](double y) {
    if (y == p.y) return p.x;
    if (y == q.y) return q.x;
    return std::clamp(p.x + (y - p.y) * dxdy, std::min(p.x, q.x), std::max(p.x, q.x));
  };
  glm::dvec2 from{x_at(top), top};
  for (int row = int(std::floor(top)); from.y < bottom; ++row) {
    const double y = std::min(bottom, double(row + 1));
    const glm::dvec2 to{x_at(y), y};
    add_row_piece(row, from, to, sign, width);
    from = to;
  }
}

void OutputRegion::assign(const Region& region, const RasterFrame& frame) {
  points.clear();
  rings.clear();
  for (const Ring& ring : region.rings) {
    glm::dvec2 lo(INFINITY), hi(-INFINITY);
    const std::size_t begin = points.size();
    for (const glm::dvec2& p : ring) {
      points.push_back(frame.to_output(p));
      lo = glm::min(lo, points.back()), hi = glm::max(hi, points.back());
    }
    rings.push_back({begin, points.size(), glm::dvec4(lo.x, lo.y, hi.x, hi.y)});
  }
}

void RegionCoverage::cover(const Region& region, const RasterFrame& frame) {
  output_.assign(region, frame);
  cover(output_, frame.width, 0, frame.height);
}

// Pieces row by row (a counting sort: rows are few), each row left to right.
void RegionCoverage::sort_pieces() {
  if (pieces_.empty()) return;
  std::uint32_t lo = UINT32_MAX, hi = 0;
  for (const Piece& p : pieces_) {
    const auto row = std::uint32_t(p.key >> 32);
    lo = std::min(lo, row), hi = std::max(hi, row);
  }
  row_starts_.assign(std::size_t(hi - lo) + 2, 0);
  for (const Piece& p : pieces_) ++row_starts_[std::size_t(std::uint32_t(p.key >> 32) - lo) + 1];
  for (std::size_t r = 1; r < row_starts_.size(); ++r) row_starts_[r] += row_starts_[r - 1];
  sorted_.resize(pieces_.size());
  for (const Piece& p : pieces_) sorted_[row_starts_[std::size_t(std::uint32_t(p.key >> 32) - lo)]++] = p;
  pieces_.swap(sorted_);
  const auto by_key = [](const Piece& a, const Piece& b) { return a.key < b.key; };
  for (std::size_t r = 0, begin = 0; r + 1 < row_starts_.size(); begin = row_starts_[r++]) {
    const auto first = pieces_.begin() + std::ptrdiff_t(begin), last = pieces_.begin() + std::ptrdiff_t(row_starts_[r]);
    if (last - first > 16) {
      std::sort(first, last, by_key);
    } else {
      for (auto i = first + (first != last); i < last; ++i)  // insertion sort: a few pieces
        for (auto j = i; j != first && by_key(*j, *(j - 1)); --j) std::iter_swap(j, j - 1);
    }
  }
}

void RegionCoverage::cover(const OutputRegion& region, int width, int first_row, int end_row) {
  pieces_.clear();
  cells_.clear();
  spans_.clear();
  const double top = first_row, bottom = end_row;
  for (const OutputRegion::RingSpan& ring : region.rings) {
    const glm::dvec4& box = ring.box;
    // A ring entirely above, below, left or right of the rows covers none
    // of them (left: its edges, moved onto x = 0, cancel).
    if (box.w <= top || box.y >= bottom || box.z <= 0 || box.x >= width) continue;
    for (std::size_t i = ring.begin; i < ring.end; ++i)
      add_edge(region.points[i], region.points[i + 1 < ring.end ? i + 1 : ring.begin], width, top, bottom);
  }
  sort_pieces();
  for (std::size_t i = 0; i < pieces_.size();) {
    const int row = int(pieces_[i].key >> 32);
    double cover = 0, cover_y = 0;  // the strips of the pieces to the left
    int after = 0;                  // the first column not yet emitted
    while (i < pieces_.size() && int(pieces_[i].key >> 32) == row) {
      const std::uint64_t key = pieces_[i].key;
      const int column = int(std::uint32_t(key));
      const double strip = std::round(cover);
      if (column > after && strip != 0) spans_.push_back({row, after, column, strip});
      double area = cover, mx = cover / 2, my = cover_y;
      for (; i < pieces_.size() && pieces_[i].key == key; ++i) {
        const Piece& p = pieces_[i];
        area += p.area, mx += p.mx, my += p.my;
        cover += p.cover, cover_y += p.cover_y;
      }
      const glm::dvec2 local = area > 0 ? glm::clamp(glm::dvec2(mx, my) / area, 0.0, 1.0) : glm::dvec2(0.5);
      if (area != 0) cells_.push_back({column, row, area, glm::dvec2(column, row) + local});
      after = column + 1;
    }
    const double strip = std::round(cover);
    if (after < width && strip != 0) spans_.push_back({row, after, width, strip});
  }
}

namespace {

// rasterize with the colour of the regions that have a path at each pixel
// part's centroid from `varying`, or flat (each region's `color`) without.
Image raster_of(const MapData& map, const RasterFrame& frame, const RegionColorAt* varying, Progress* progress) {
  // The output is made in bands of rows small enough to stay in cache
  // (about 2 MiB): the image grows by a band of zeros, every region adds to
  // it, and it goes to memory once.
  const int band_rows = std::clamp(int((std::size_t(1) << 21) / (sizeof(glm::dvec3) * std::size_t(frame.width))), 1,
                                   frame.height);
  struct Extent {
    int top, bottom;  // output rows the region's outer ring spans
    const Region* region;
    std::size_t output;  // its OutputRegion in `outputs` while it meets the band
  };
  std::vector<Extent> extents;
  for (const Region& region : map.regions) {
    if (region.rings.empty()) continue;
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& p : region.rings.front()) {
      const double y = frame.to_output(p).y;
      lo = std::min(lo, y), hi = std::max(hi, y);
    }
    if (hi <= 0 || lo >= frame.height) continue;
    extents.push_back({int(std::max(0.0, std::floor(lo))), int(std::min(double(frame.height), std::ceil(hi))), &region,
                       0});
  }
  std::sort(extents.begin(), extents.end(), [](const Extent& a, const Extent& b) { return a.top < b.top; });

  Image image;
  image.width = frame.width, image.height = frame.height;
  image.pixels.reserve(std::size_t(frame.width) * std::size_t(frame.height));
  std::vector<Extent*> active;
  std::vector<OutputRegion> outputs;  // as many as regions are ever active at once
  std::vector<std::size_t> free_outputs;
  std::size_t next = 0;
  RegionCoverage coverage;
  for (int first = 0; first < frame.height; first += band_rows) {
    const int end = std::min(frame.height, first + band_rows);
    const auto done = [&](Extent* e) {
      if (e->bottom > first) return false;
      free_outputs.push_back(e->output);
      return true;
    };
    active.erase(std::remove_if(active.begin(), active.end(), done), active.end());
    for (; next < extents.size() && extents[next].top < end; ++next) {
      Extent& e = extents[next];
      if (free_outputs.empty()) {
        e.output = outputs.size();
        outputs.emplace_back();
      } else {
        e.output = free_outputs.back();
        free_outputs.pop_back();
      }
      outputs[e.output].assign(*e.region, frame);
      active.push_back(&e);
    }
    image.pixels.resize(std::size_t(end) * std::size_t(frame.width));  // within the capacity reserved
    const auto pixel = [&](int x, int y) -> glm::dvec3& { return image.at(x, y); };
    for (const Extent* e : active) {
      const Region& region = *e->region;
      coverage.cover(outputs[e->output], frame.width, first, end);
      if (!varying || region.path.empty()) {
        for (const auto& c : coverage.cells()) pixel(c.x, c.y) += c.area * region.color;
        for (const auto& s : coverage.spans()) {
          const glm::dvec3 add = s.area * region.color;
          for (glm::dvec3 *p = &pixel(s.x0, s.y), *stop = p + (s.x1 - s.x0); p != stop; ++p) *p += add;
        }
      } else {
        const auto color_at = [&](const glm::dvec2& output) { return (*varying)(region, frame.to_screen(output)); };
        for (const auto& c : coverage.cells()) pixel(c.x, c.y) += c.area * color_at(c.centroid);
        for (const auto& s : coverage.spans())
          for (int x = s.x0; x < s.x1; ++x) pixel(x, s.y) += s.area * color_at({x + 0.5, s.y + 0.5});
      }
    }
    if (progress) progress->advance(std::size_t(end - first));
  }
  return image;
}

}  // namespace

Image rasterize(const MapData& map, ShadingMode mode, const RasterView& view, const WarningSink& warn,
                Progress* progress) {
  const RasterFrame frame = raster_frame(map, view);  // a bad view fails before any warning
  if (usable_shading(map, mode, warn) != ShadingMode::lit) return raster_of(map, frame, nullptr, progress);
  const RegionColorAt lit = [&](const Region& region, const glm::dvec2& screen) {
    return path_color(*map.shading, map.width, map.height, region.path, screen, map.background);
  };
  return raster_of(map, frame, &lit, progress);
}

Image rasterize(const MapData& map, const RegionColorAt& color_at, const RasterView& view, Progress* progress) {
  return raster_of(map, raster_frame(map, view), &color_at, progress);
}

}  // namespace faisceau
