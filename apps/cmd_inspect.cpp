// faisceau inspect MAP -o VIEW.html [--shading lit|flat] [--edges]: an
// interactive HTML page of a map file (render/inspector.h), from the map
// alone.
#include <cstdio>

#include "apps/command.h"
#include "apps/options.h"
#include "apps/picture_output.h"
#include "gmap/atomic_file.h"
#include "gmap/map_file.h"
#include "render/inspector.h"
#include "render/shading.h"

namespace faisceau::app {
namespace {

int run_inspect(const Args& args) {
  const Options options(args, {"--shading"}, {"--help", "--edges", "--linear", "--srgb"});
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau inspect MAP.json -o VIEW.html [--shading flat|lit] [--edges] [--linear]\n"
        "Writes one self-contained HTML page (no network, no other files) showing the\n"
        "map as SVG. Drag to pan, wheel to zoom about the pointer, the key 0 or the\n"
        "button to reset the view. Hovering a region outlines it and shows its id,\n"
        "area, colour and path (face, object, event, lit, truncated, transmitted);\n"
        "the panel also shows the cursor's map coordinates in px. The zoom stops at\n"
        "x10^4 (the browser draws in single precision; `zoom` renders windows exactly).\n"
        "--shading lit (the default, as for render): the shading model at one point per\n"
        "region, from the map's own shading data (flat, with a warning, if it has none);\n"
        "--shading flat: each region's colour. --edges strokes the map's visible edges\n"
        "by kind. Colours are sRGB-encoded for viewing (--linear: linear values). Reads\n"
        "the map alone, never the scene.\n");
    return 0;
  }
  options.expect_positional(1, "MAP");
  const std::string output = options.output();
  const std::string path = options.positional()[0];
  const MapData map = read_map_file(path, print_warning);
  InspectorOptions inspector;
  inspector.fill = region_colors(map, shading_option(options), print_warning);
  inspector.edges = options.flag("--edges");
  inspector.encoding = color_encoding(options, ".html");
  if (inspector.edges && !map.edges) print_warning("--edges", "the map has no edges");
  inspector.title = path;
  write_file_atomically(output, [&](std::ostream& out) { write_inspector(map, inspector, out); });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(inspect, "inspect", "an interactive HTML page of a map file (pan, zoom, hover)",
                 run_inspect);

}  // namespace faisceau::app
