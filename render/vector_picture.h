// Resolution-independent pictures of an image map (docs/cli.md, "Images"):
// SVG and PDF written by our own code, so that coordinates keep at least
// 1e-6 px (Cairo's vector backends round them to 1/256 px). The writers only
// draw: the caller chooses the colours (e.g. from a shading model).
#pragma once

#include <array>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "gmap/map_data.h"
#include "render/color_encoding.h"

namespace faisceau {

// How the edges of one kind are stroked. The colour is a display value,
// written as it is (never encoded): the edges keep their look whatever
// --linear says of the fills.
struct EdgeStroke {
  glm::dvec3 color{0, 0, 0};
  double width = 1;          // output pixels
  double dash = 0, gap = 0;  // output pixels; dash 0: a solid line
};

// Which edge kinds are stroked, by EdgeKind.
using EdgeKindSet = std::array<bool, kEdgeKindCount>;

// silhouette, boundary and crease: what `--edges` draws.
EdgeKindSet default_edge_kinds();

// The default look of each kind: silhouettes black 1.5 px, boundaries blue
// 1.25 px, intersections red 1 px, creases grey 0.75 px, shadows purple
// 0.75 px dashed 3/2, reflections green, refractions cyan (0.75 px), the
// screen border orange 1 px.
EdgeStroke default_edge_stroke(EdgeKind kind);
std::array<EdgeStroke, kEdgeKindCount> default_edge_strokes();  // by EdgeKind

struct VectorStyle {
  // One colour per region (same order as MapData::regions), linear [0, 1],
  // clamped and encoded when written. Empty: each region's flat `color`.
  std::vector<glm::dvec3> fill;
  ColorEncoding encoding = ColorEncoding::srgb;  // of the fills; edge kinds keep their display colours
  // The kinds of MapData::edges (if present) stroked, each kind's edges
  // chained (edge_chains) and drawn over the fills in a fixed order,
  // silhouettes last; none by default.
  EdgeKindSet edge_kinds{};
  std::array<EdgeStroke, kEdgeKindCount> edge_strokes = default_edge_strokes();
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
  // SVG only: `data-path` (compact_path) on each region's fill path.
  bool data_path = true;
  // SVG only: ids the picture must not take (those of a page it is inlined in).
  std::set<std::string> reserved_ids;
};

// A polyline of edges: `points` in order (at least two); closed: the last
// point joins the first (not repeated).
struct EdgeChain {
  std::vector<glm::dvec2> points;
  bool closed = false;
};

// The segments chained into maximal polylines meeting end to end: a chain
// goes on through every point where exactly two segments end (exact
// equality of the doubles) and ends where one, or three or more, do; a
// loop of such points is one closed chain. Zero-length segments are
// dropped. The same segments in the same order give the same chains.
std::vector<EdgeChain> edge_chains(const std::vector<std::array<glm::dvec2, 2>>& segments);

// A region's path as compact text (the SVG's `data-path`): one item per
// element, from the eye outwards, separated by spaces: the event's letter
// (e eye, r reflect, t refract) and the face, then `:` and the `lit`
// values separated by commas if there are any, `!` if truncated, and the
// transmitted branch in parentheses. The background's empty path: "".
// Example: "e12:1,0 r40:0!".
std::string compact_path(const std::vector<PathElement>& path);

// SVG 1.1: 1 px = 1 user unit; numbers are the shortest decimal strings
// that round-trip the doubles after the window transform. Structured: the
// underlay, then the regions, in one group per object (in the order of
// their first region; `id` the object's name made a valid XML name, unique;
// class "object", or "background" for the background's regions), each
// region a path with `data-face`, `data-object` and `data-path`; then one
// group per edge kind stroked (class "edges KIND"), one path per chain,
// styled by presentation attributes and by one rule per kind in a <style>
// block (which wins, so that it is the place to restyle them).
void write_svg(const MapData& map, const VectorStyle& style, std::ostream& out);

// PDF 1.5, one page, 1 px = 1 pt, uncompressed content stream in units of
// 1/1000 px with at most 5 fractional digits (resolution 1e-8 px). Optional
// content groups (layers): one per object (its underlay and fills) and one
// per edge kind stroked, listed under "Objects" and "Edges", all on.
void write_pdf(const MapData& map, const VectorStyle& style, std::ostream& out);

// Both throw std::invalid_argument for a bad style (fill count differing
// from the region count, empty window, page size <= 0, width < 0).

}  // namespace faisceau
