// faisceau raytrace SCENE -o OUT.png|OUT.pfm --spp N [--shading flat|lit]:
// the reference ray tracer (docs/cli.md; render/raytracer.h).
#include <chrono>
#include <cinttypes>
#include <cstdio>

#include "apps/command.h"
#include "apps/picture_output.h"
#include "apps/scene_map_job.h"
#include "gmap/progress.h"
#include "render/raytracer.h"

namespace faisceau::app {
namespace {

const char* const kHelp =
    "usage: faisceau raytrace SCENE.json -o OUT.png|OUT.pfm --spp N [--shading flat|lit]\n"
    "                        [--size WxH] [--max-depth N] [--seed S] [--threads T] [--quiet]\n"
    "                        [--max-pixels N] [--linear] [--light-samples N] [--no-shadows]\n"
    "                        [--camera NAME] [--eye X,Y,Z] [--look-at X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
    "                        [-o - --format png|pfm]\n"
    "                        [--all-cameras]\n"
    "Whitted ray tracing on Embree, every hit re-checked in double precision against\n"
    "the contract's rules (near plane, backfaces, ties by lowest source face index).\n"
    "Each pixel is the mean of k x k jittered stratified samples, k = ceil(sqrt(N)).\n"
    "--shading lit (default): ambient + Lambert with shadow rays, mirrors and Snell\n"
    "refraction up to --max-depth secondary sight lines; flat: the material colour\n"
    "of the first face hit. A spherical light's lit fraction (the unoccluded share\n"
    "of its disc's solid angle, times the Lambert term toward its centre) takes\n"
    "--light-samples N shadow rays (default 16: k x k strata, k = ceil(sqrt(N)))\n"
    "per shading point; --no-shadows casts none (every light unoccluded).\n"
    "--seed S (default 0) fixes the jitter: the image does not depend on --threads\n"
    "(default: every core this process may use). PNG stores [0,1] sRGB-encoded\n"
    "x 255 (--linear: no gamma); PFM the linear floats. Progress and ray counts go to stderr unless --quiet. Images\n"
    "over --max-pixels (default 2^28) are refused before any work.\n";

int run_raytrace(const Args& args) {
  std::set<std::string> valued = kSceneOptions;
  valued.insert({"--spp", "--shading", "--seed", "--threads", "--max-pixels", "--light-samples", "--format"});
  const Options options(args, valued, {"--help", "--quiet", "--linear", "--srgb", "--no-shadows", "--all-cameras"});
  if (options.flag("--help")) {
    std::fputs(kHelp, stdout);
    std::fputs(kCameraHelp, stdout);
    std::fputs(kAllCamerasHelp, stdout);
    return 0;
  }
  const RasterFile file = raster_file(options);
  if (!options.value("--spp")) throw InputError("--spp", "the number of samples per pixel is required");
  RaytraceSettings settings;
  settings.spp = options.int_value("--spp", 1);
  const ShadingMode mode = shading_option(options);
  const int seed = options.int_value("--seed", 0);
  if (seed < 0) throw InputError("--seed", "must be 0 or more");
  settings.seed = std::uint64_t(seed);
  settings.threads = threads_option(options);
  settings.light_samples = options.int_value("--light-samples", settings.light_samples);
  settings.shadows = !options.flag("--no-shadows");
  const bool quiet = options.flag("--quiet");

  write_traced_views(options, file, [&](const SceneView& view, int width, int height) {
    settings.width = width, settings.height = height;
    const auto start = std::chrono::steady_clock::now();
    const RayTracer tracer(view.scene, mode);
    RaytraceResult result;
    {
      Progress progress("raytrace", "rows", std::size_t(height), quiet);
      settings.progress = &progress;
      result = tracer.render(settings);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!quiet)
      std::fprintf(stderr,
                   "raytrace: %dx%d, %" PRIu64 " primary, %" PRIu64 " shadow, %" PRIu64
                   " secondary rays, %.3f s (BVH and tracing) on %d thread%s\n",
                   settings.width, settings.height, result.rays.primary, result.rays.shadow, result.rays.secondary,
                   seconds, settings.threads, settings.threads == 1 ? "" : "s");
    return std::move(result.image);
  });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(raytrace, "raytrace", "reference ray tracer (Embree, checked in double) to PNG or PFM",
                 run_raytrace);

}  // namespace faisceau::app
