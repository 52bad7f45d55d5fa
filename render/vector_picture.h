// Resolution-independent pictures of an image map (docs/cli.md, "Images"):
// SVG and PDF written by our own code, so that coordinates keep at least
// 1e-6 px (Cairo's vector backends round them to 1/256 px). The writers only
// draw: the caller chooses the colours (e.g. from a shading model).
#pragma once

#include <optional>
#include <ostream>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "gmap/map_data.h"
#include "render/color_encoding.h"

namespace faisceau {

struct VectorStyle {
  // One colour per region (same order as MapData::regions), linear [0, 1],
  // clamped and encoded when written. Empty: each region's flat `color`.
  std::vector<glm::dvec3> fill;
  ColorEncoding encoding = ColorEncoding::srgb;  // of the fills; edge kinds keep their display colours
  bool edges = false;       // stroke MapData::edges (if present) by kind
  double edge_width = 1.0;  // output pixels
  // Seam underlay (see vector_writers.cpp): each region is first stroked in
  // its own colour, `underlay_width` output pixels wide, under all fills.
  bool underlay = true;
  double underlay_width = 1.5;
  // X0, Y0, X1, Y1 in map screen coordinates, (X0, Y0) the top-left corner,
  // mapped onto the whole page. Default: the whole screen [0, W] x [0, H].
  std::optional<glm::dvec4> window;
  int width = 0, height = 0;  // page size in pixels; 0: the map's
  // SVG only, for inlining in HTML (render/inspector.h): `data-region="i"`
  // on each region's fill path, i its index in MapData::regions; and
  // whether to start with the XML declaration.
  bool region_indices = false;
  bool xml_declaration = true;
};

// Fixed stroke colour of an edge kind (linear [0, 1]).
glm::dvec3 edge_kind_color(EdgeKind kind);

// SVG 1.1: 1 px = 1 user unit; numbers are the shortest decimal strings
// that round-trip the doubles after the window transform.
void write_svg(const MapData& map, const VectorStyle& style, std::ostream& out);

// PDF 1.4, one page, 1 px = 1 pt, uncompressed content stream in units of
// 1/1000 px with at most 5 fractional digits (resolution 1e-8 px).
void write_pdf(const MapData& map, const VectorStyle& style, std::ostream& out);

// Both throw std::invalid_argument for a bad style (fill count differing
// from the region count, empty window, page size <= 0, width < 0).

}  // namespace faisceau
