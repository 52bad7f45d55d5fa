// faisceau map SCENE -o MAP.json: the exact image map (docs/map-format.md).
#include <chrono>
#include <cstdio>

#include "apps/command.h"
#include "apps/scene_map_job.h"
#include "gmap/map_file.h"

namespace faisceau::app {
namespace {

int run_map(const Args& args) {
  std::set<std::string> valued = kMapOptions;
  valued.insert("--crease-angle");
  const Options options(args, valued, {"--help", "--quiet", "--no-shadows", "--all-cameras"});
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau map SCENE.json -o MAP.json [--size WxH] [--max-depth N]\n"
        "                    [--no-shadows] [--kernel exact|fast] [--threads N] [--quiet]\n"
        "                    [--camera NAME] [--eye X,Y,Z] [--look-at X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
        "                    [--all-cameras] [--crease-angle DEG]\n"
        "Computes the exact image 2-G-map of what the camera sees and writes it as\n"
        "JSON (regions with their visibility path, colour and rings; visible edges;\n"
        "the pipeline's counters in \"stats\"; what lit shading needs in \"shading\").\n"
        "Each path lists the faces met from the eye outwards: shadows from every point\n"
        "light (\"lit\"), planar mirrors followed up to --max-depth (default: the\n"
        "scene's render.max_depth), glass by Heckbert's virtual-eye approximation of\n"
        "refraction (\"refract\": approximate, see the README). --no-shadows computes\n"
        "no shadow: paths then have no \"lit\". \"stats\" records the\n"
        "kernel (\"exact_kernel\": true or false). Progress goes to stderr after the\n"
        "first second unless --quiet.\n%s%s%s%s",
        kKernelHelp, kCameraHelp, kAllCamerasHelp, kCreaseAngleHelp);
    return 0;
  }
  write_views(options, options.output(), [&](SceneView view, std::ostream& out) {
    const auto start = std::chrono::steady_clock::now();
    const double load = view.load_seconds;
    SceneMapJob job = map_scene(options, std::move(view), {!options.flag("--no-shadows"), true});
    job.map.stats.push_back(
        {"seconds", load + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    write_map_json(job.map, out);
  });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(map, "map", "the exact image 2-G-map, as JSON", run_map);

}  // namespace faisceau::app
