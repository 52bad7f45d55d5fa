// faisceau render SCENE -o OUT.svg|.pdf|.png|.pfm [--shading flat|lit] [--edges] [--edge-kinds LIST] [--linear]
#include <cstdio>

#include "apps/command.h"
#include "apps/picture_output.h"
#include "apps/scene_map_job.h"

namespace faisceau::app {
namespace {

int run_render(const Args& args) {
  std::set<std::string> valued = kMapOptions, flags = kPictureFlags;
  valued.insert(kPictureOptions.begin(), kPictureOptions.end());
  valued.insert("--crease-angle");
  flags.insert({"--help", "--no-shadows", "--all-cameras"});
  const Options options(args, valued, flags);
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau render SCENE.json -o OUT.svg|.pdf|.png|.pfm [--shading flat|lit]\n"
        "                       [--edges] [--linear] [--quiet] [--size WxH] [--max-depth N]\n"
        "                       [--kernel exact|fast] [--threads N] [--no-shadows]\n"
        "                       [--camera NAME] [--eye X,Y,Z] [--look-at X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
        "                       [--all-cameras] [--edge-kinds LIST] [--edge-style KIND:...]\n"
        "                       [--crease-angle DEG] [--no-data-path]\n"
        "Computes the exact image map of the scene and draws it. --no-shadows computes\n"
        "no shadow: lit shading then treats every light as unoccluded (with a warning).\n%s%s%s%s%s",
        kPictureHelp, kKernelHelp, kCameraHelp, kAllCamerasHelp, kCreaseAngleHelp);
    return 0;
  }
  const PictureOutput output = picture_output(options);
  // Shadows show in lit shading and as shadow edges; flat shading without them needs none.
  const bool lit = output.mode == ShadingMode::lit;
  const bool shadows = (lit || output.edge_kinds[std::size_t(EdgeKind::shadow)]) && !options.flag("--no-shadows");
  write_views(options, output.path, [&](SceneView view, std::ostream& out) {
    const SceneMapJob job = map_scene(options, std::move(view), {shadows, lit});
    draw_picture(job.map, output, {}, out);
  });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(render, "render", "draw the exact image map to SVG, PDF, PNG or PFM", run_render);

}  // namespace faisceau::app
