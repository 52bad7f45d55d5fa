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
  flags.insert("--help");
  const Options options(args, valued, flags);
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau render SCENE.json -o OUT.svg|.pdf|.png|.pfm [--shading flat|lit]\n"
        "                       [--edges] [--edge-kinds LIST] [--edge-style KIND:...]\n"
        "                       [--crease-angle DEG] [--no-data-path] [--linear] [--quiet]\n"
        "                       [--size WxH] [--max-depth N] [--kernel exact|fast] [--threads N]\n"
        "Computes the exact image map of the scene and draws it.\n%s%s%s",
        kPictureHelp, kCreaseAngleHelp, kKernelHelp);
    return 0;
  }
  const PictureOutput output = picture_output(options);
  // Shadows show in lit shading and as shadow edges; flat shading without them needs none.
  const bool lit = output.mode == ShadingMode::lit;
  const SceneMapJob job = run_scene_map(options, {lit || output.edge_kinds[std::size_t(EdgeKind::shadow)], lit});
  write_picture(job.map, output, {});
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(render, "render", "draw the exact image map to SVG, PDF, PNG or PFM", run_render);

}  // namespace faisceau::app
