// The inspector page (`faisceau inspect`): one self-contained HTML file
// (no network, no other files) showing an image map as inline SVG, with pan
// and zoom, and on hover the region's outline and its table entry (id,
// path with faces, objects, events, lit, truncated, transmitted; colour;
// area). Written from the map alone: it never needs the scene.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gmap/map_data.h"
#include "render/color_encoding.h"

namespace faisceau {

struct InspectorOptions {
  // One colour per region (same order as MapData::regions), linear [0, 1];
  // empty: each region's flat `color`. The caller picks the shading.
  std::vector<glm::dvec3> fill;
  bool edges = false;  // stroke MapData::edges (if present) by kind
  std::string title;   // shown as the page's title and heading (any text)
  ColorEncoding encoding = ColorEncoding::srgb;  // of the fills (VectorStyle)
};

// The page: the SVG of write_svg with `data-region="i"` on each region's
// fill path (i: its index in MapData::regions, also its index in the
// embedded table), the table as JSON in a <script type="application/json"
// id="regions">, and the script that handles hover, pan and zoom through
// one set of listeners on the picture (no per-region listeners, so that maps
// of tens of thousands of regions stay usable). Throws
// std::invalid_argument as write_svg does (e.g. a fill count that differs
// from the region count).
void write_inspector(const MapData& map, const InspectorOptions& options, std::ostream& out);

}  // namespace faisceau
