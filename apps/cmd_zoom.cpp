// faisceau zoom MAP.json --window X0,Y0,X1,Y1 -o OUT.svg|.pdf|.png|.pfm
// [--size WxH] [--shading flat|lit]: any window of a saved map at any
// resolution, from the map file alone (docs/cli.md).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "apps/command.h"
#include "apps/picture_output.h"
#include "gmap/map_file.h"

namespace faisceau::app {
namespace {

// "X0,Y0,X1,Y1": four finite numbers, X1 > X0 and Y1 > Y0.
glm::dvec4 window_of(const std::string& text) {
  glm::dvec4 w;
  const char* p = text.c_str();
  for (int k = 0; k < 4; ++k) {
    char* end = nullptr;
    errno = 0;
    w[k] = std::strtod(p, &end);
    const char expected = k < 3 ? ',' : '\0';
    if (end == p || *end != expected || errno != 0 || !std::isfinite(w[k]) || std::isspace((unsigned char)*p))
      throw InputError("--window", "expected X0,Y0,X1,Y1 (four numbers), got '" + text + "'");
    p = end + (k < 3);
  }
  if (!(w.z > w.x && w.w > w.y))
    throw InputError("--window", "expected X1 > X0 and Y1 > Y0, got '" + text + "'");
  return w;
}

int run_zoom(const Args& args) {
  std::set<std::string> valued = kPictureOptions, flags = kPictureFlags;
  valued.insert({"--window", "--size"});
  flags.insert("--help");
  const Options options(args, valued, flags);
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau zoom MAP.json --window X0,Y0,X1,Y1 -o OUT.svg|.pdf|.png|.pfm\n"
        "                     [--size WxH] [--shading flat|lit] [--edges] [--edge-kinds LIST]\n"
        "                     [--edge-style KIND:...] [--no-data-path] [--linear] [--quiet]\n"
        "Draws the window [X0, X1] x [Y0, Y1] of a map written by `faisceau map` (screen\n"
        "pixels, (X0, Y0) the top-left corner) onto W x H output pixels (default: the\n"
        "map's size), each output pixel its cell of the window. Reads nothing but the\n"
        "map: lit shading uses the camera, lights and faces the map carries; nothing\n"
        "is recomputed.\n%s",
        kPictureHelp);
    return 0;
  }
  options.expect_positional(1, "MAP");
  const auto window_text = options.value("--window");
  if (!window_text) throw InputError("--window", "required (X0,Y0,X1,Y1 in the map's screen pixels)");
  RasterView view;
  view.window = window_of(*window_text);
  const PictureOutput output = picture_output(options);
  const MapData map = read_map_file(options.positional()[0], print_warning);
  view.width = map.width;
  view.height = map.height;
  image_size(options, view.width, view.height);
  try {
    raster_frame(map, view);
  } catch (const std::invalid_argument&) {
    throw InputError("--window", "too small for this --size (its pixels underflow a double)");
  }
  write_picture(map, output, view);
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(zoom, "zoom", "draw any window of a saved map at any size, from the map alone", run_zoom);

}  // namespace faisceau::app
