// Exact rasters of an image map (docs/cli.md, "Images"): every output pixel
// is the box filter of the map's picture over its cell, i.e.
//   pixel = Σ_regions area(region ∩ cell) / area(cell) · colour,
// with the areas computed exactly (up to double rounding) by signed-area
// accumulation along the region boundaries (the technique of FreeType's
// ftgrays and font-rs, in double precision instead of 1/256 px fixed point
// or single floats). Regions are covered one at a time, never composited
// over each other, so there is no conflation: inside a pixel the regions'
// coverages sum to 1 and adjacent regions leave no seam.
//
// `lit` shading varies inside a region. Each pixel part region ∩ cell is
// shaded at its own centroid (from the first moments accumulated in the same
// pass, Green's theorem), weighted by its exact area: exact for a colour
// affine across the part. Otherwise the error is the second-order Taylor
// term, ½ ∫ (x - x̄)ᵀ H (x - x̄) over each part; since a centroid minimises
// the second moment, the parts of one pixel together have at most the
// cell's own polar moment about its centre, 1/6, so a pixel is off by at
// most max |H| / 12 (H the colour's Hessian in output pixels, spectral
// norm) plus third-order terms: second order in the cell size (README,
// "Raster").
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "gmap/diagnostics.h"
#include "gmap/map_data.h"
#include "render/view_frame.h"
#include "render/image.h"
#include "render/shading.h"

namespace faisceau {

class Progress;

// What to rasterize: `window` X0, Y0, X1, Y1 in map screen coordinates,
// (X0, Y0) the top-left corner (default: the whole screen [0, W] x [0, H]),
// onto `width` x `height` output pixels (0: the map's size).
struct RasterView {
  std::optional<glm::dvec4> window;
  int width = 0, height = 0;
};

// A view resolved (render/view_frame.h).
using RasterFrame = ViewFrame;
inline RasterFrame raster_frame(const MapData& map, const RasterView& view) {
  return view_frame(map, view.window, view.width, view.height);
}

// A region's rings in output pixel coordinates, each with its bounding
// box: made once, covered band after band (and reused for the next
// region: assign keeps the memory).
struct OutputRegion {
  struct RingSpan {
    std::size_t begin, end;  // in `points`
    glm::dvec4 box;          // x_lo, y_lo, x_hi, y_hi
  };
  std::vector<glm::dvec2> points;  // ring after ring
  std::vector<RingSpan> rings;
  void assign(const Region& region, const RasterFrame& frame);
};

// One region's exact coverage of the output pixels.
class RegionCoverage {
 public:
  // A pixel the region's boundary crosses: `area` = area(region ∩ cell) in
  // output pixels (a fraction of the cell) and `centroid` that part's
  // centroid in output pixel coordinates (the cell's centre if area <= 0).
  struct Cell {
    int x, y;
    double area;
    glm::dvec2 centroid;
  };
  // Pixels [x0, x1) of row y that no boundary enters: each covered `area`
  // times, the winding number (1 inside a valid region; spans of 0 are
  // not listed).
  struct Span {
    int y, x0, x1;
    double area;
  };

  // Replaces cells() and spans() by the coverage of `region` in `frame`.
  void cover(const Region& region, const RasterFrame& frame);
  // The same in output rows [first_row, end_row) of an output `width` wide.
  void cover(const OutputRegion& region, int width, int first_row, int end_row);
  const std::vector<Cell>& cells() const { return cells_; }
  const std::vector<Span>& spans() const { return spans_; }

 private:
  // A boundary piece inside one pixel, in the pixel's local coordinates:
  // its signed area, cover and moments toward the pixel's right side.
  struct Piece {
    std::uint64_t key;  // row << 32 | column: sorts row by row, left to right
    double area, cover, mx, my, cover_y;
  };
  void add_edge(glm::dvec2 p, glm::dvec2 q, int width, double top, double bottom);
  void add_row_piece(int row, glm::dvec2 a, glm::dvec2 b, double sign, int width);
  void add_piece(int column, int row, glm::dvec2 a, glm::dvec2 b, double sign);
  void sort_pieces();

  OutputRegion output_;  // for cover(Region, RasterFrame)
  std::vector<Piece> pieces_, sorted_;
  std::vector<std::uint32_t> row_starts_;
  std::vector<Cell> cells_;
  std::vector<Span> spans_;
};

// The exact raster of `map` through `view`. `lit` needs map.shading (else
// flat, with a warning, as region_colors). Output rows are counted on
// `progress` if given. Throws std::invalid_argument for a bad view.
Image rasterize(const MapData& map, ShadingMode mode, const RasterView& view, const WarningSink& warn,
                Progress* progress = nullptr);

// A colour varying inside a region: at screen point `screen` (map px).
using RegionColorAt = std::function<glm::dvec3(const Region& region, const glm::dvec2& screen)>;

// The exact raster of `map` with the regions that have a path coloured by
// `color_at` at each pixel part's centroid, as lit shading is (the
// background keeps its flat colour); e.g. radiosity per patch.
Image rasterize(const MapData& map, const RegionColorAt& color_at, const RasterView& view,
                Progress* progress = nullptr);

}  // namespace faisceau
