// faisceau render SCENE -o OUT.svg|.pdf [--shading flat|lit] [--edges]
#include <cstdio>

#include "apps/command.h"
#include "apps/scene_map_job.h"
#include "gmap/atomic_file.h"
#include "render/shading.h"
#include "render/vector_picture.h"

namespace faisceau::app {
namespace {

int run_render(const Args& args) {
  std::set<std::string> valued = kSceneOptions;
  valued.insert("--shading");
  const Options options(args, valued, {"--help", "--edges"});
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau render SCENE.json -o OUT.svg|OUT.pdf [--shading flat|lit] [--edges]\n"
        "                      [--size WxH] [--max-depth N]\n"
        "Draws the exact image map: one filled path per region, coordinates kept to\n"
        "better than 1e-6 px. --shading lit (default): ambient + Lambert from the point\n"
        "lights, evaluated at one point inside each region; flat: the material colours.\n"
        "--edges strokes the map's visible edges by kind.\n");
    return 0;
  }
  const std::string output = options.output();
  const std::string ext = extension_of(output);
  if (ext != ".svg" && ext != ".pdf")
    throw InputError("-o", "this version writes .svg and .pdf (raster output is not implemented yet)");
  const std::string shading = options.value("--shading").value_or("lit");
  if (shading != "lit" && shading != "flat") throw InputError("--shading", "expected flat or lit");
  const SceneMapJob job = run_scene_map(options);
  VectorStyle style;
  style.fill = region_colors(job.map, shading == "lit" ? ShadingMode::lit : ShadingMode::flat, print_warning);
  style.edges = options.flag("--edges");
  write_file_atomically(output, [&](std::ostream& out) {
    if (ext == ".svg") write_svg(job.map, style, out);
    else write_pdf(job.map, style, out);
  });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(render, "render", "draw the image map to SVG or PDF", run_render);

}  // namespace faisceau::app
