// faisceau beamtrace SCENE -o OUT.png|OUT.pfm [--max-sub N] [--shading flat|lit]:
// the pyramidal beam tracer of the thesis (docs/cli.md;
// render/beam_tracer.h).
#include <chrono>
#include <cinttypes>
#include <cstdio>

#include "apps/command.h"
#include "apps/picture_output.h"
#include "apps/scene_map_job.h"
#include "gmap/progress.h"
#include "render/beam_tracer.h"

namespace faisceau::app {
namespace {

const char* const kHelp =
    "usage: faisceau beamtrace SCENE.json -o OUT.png|OUT.pfm [--max-sub N] [--shading flat|lit]\n"
    "                         [--size WxH] [--max-depth N] [--threads T] [--no-shadows]\n"
    "                         [--light-samples N] [--linear] [--stats] [--quiet] [--max-pixels N]\n"
    "                         [--camera NAME] [--eye X,Y,Z] [--look-at X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
    "                         [--all-cameras] [-o - --format png|pfm]\n"
    "The pyramidal beam tracer of the thesis (chapters 2-3): beams from the eye find\n"
    "where a pixel may not be uniform, and rays are spent there only. A window (a\n"
    "16x16 tile, halves of it down to a pixel, then quarters down to 1/N of a pixel)\n"
    "is uniform when its four corner rays hit the same face and the beam through\n"
    "them, closed at that face's plane, holds no other face (Rule 1 on the scene\n"
    "grid's faces, exact predicates), and, lit, when each light's shadow pyramid is\n"
    "clear or hidden. A uniform window takes its colour from its corner rays;\n"
    "otherwise it is split, and at the limit it is the mean of its four corner rays\n"
    "and its centre ray. Corner rays are shared: no ray is cast twice.\n"
    "--max-sub N: the limit, N x N sub-pixels, a power of two from 1 to 16\n"
    "(default 8). --shading lit (default): ambient + Lambert with shadows, mirrors\n"
    "and Snell refraction up to --max-depth, through the ray tracer's caster\n"
    "(mirrors and glass judged by their corner rays, not by beams); flat: the\n"
    "material colour of the first face hit. --no-shadows: lights unoccluded. A\n"
    "spherical light is sampled as raytrace does (--light-samples N, default 16);\n"
    "its penumbra is not proven uniform by beams: windows it lights go to rays.\n"
    "--threads T (default: every core): the image does not depend on it. PNG stores\n"
    "[0,1] sRGB-encoded x 255 (--linear: no gamma); PFM the linear floats. Progress\n"
    "and a summary go to stderr unless --quiet; --stats adds one line of counters\n"
    "(rays per pixel, windows, voxels swept, Rule-1 rejections per plane family,\n"
    "rays per thread). Images over --max-pixels (default 2^28) are refused.\n";

// The summary line (unless quiet) and the --stats line, on stderr.
void report(const BeamTraceSettings& settings, const BeamTraceStats& s, double seconds, bool quiet, bool stats) {
  const std::uint64_t primary = s.corner_rays + s.centre_rays;
  const double pixels = double(settings.width) * double(settings.height);
  if (!quiet)
    std::fprintf(stderr,
                 "beamtrace: %dx%d, max-sub %d, %" PRIu64 " primary rays (%.3f per pixel), %" PRIu64 " shadow, %" PRIu64
                 " secondary, %.3f s (BVH, grid and tracing) on %d thread%s\n",
                 settings.width, settings.height, settings.max_sub, primary, double(primary) / pixels, s.shadow_rays,
                 s.secondary_rays, seconds, settings.threads, settings.threads == 1 ? "" : "s");
  if (!stats) return;
  std::string per_thread;
  for (const std::uint64_t n : s.rays_per_thread) per_thread += (per_thread.empty() ? "" : ",") + std::to_string(n);
  std::fprintf(stderr,
               "beamtrace stats: rays_per_pixel %.4f corner_rays %" PRIu64 " centre_rays %" PRIu64
               " shadow_rays %" PRIu64 " secondary_rays %" PRIu64 " windows %" PRIu64 " uniform %" PRIu64
               " at_limit %" PRIu64 " beams_tested %" PRIu64 " shadow_pyramids %" PRIu64 " sweeps %" PRIu64
               " voxels_swept %" PRIu64 " culled %" PRIu64 " rule1_side %" PRIu64 " rule1_cap %" PRIu64
               " rule1_edge %" PRIu64 " rule1_face %" PRIu64 " rays_per_thread %s\n",
               double(primary) / pixels, s.corner_rays, s.centre_rays, s.shadow_rays, s.secondary_rays, s.windows,
               s.uniform, s.limit, s.beam_tests, s.shadow_beams, s.sweeps, s.voxels, s.culled, s.rejections[0],
               s.rejections[1], s.rejections[2], s.rejections[3], per_thread.c_str());
}

int run_beamtrace(const Args& args) {
  std::set<std::string> valued = kSceneOptions;
  valued.insert({"--max-sub", "--shading", "--threads", "--max-pixels", "--light-samples", "--format"});
  const Options options(args, valued,
                        {"--help", "--quiet", "--linear", "--srgb", "--no-shadows", "--stats", "--all-cameras"});
  if (options.flag("--help")) {
    std::fputs(kHelp, stdout);
    std::fputs(kCameraHelp, stdout);
    std::fputs(kAllCamerasHelp, stdout);
    return 0;
  }
  const RasterFile file = raster_file(options);
  BeamTraceSettings settings;
  settings.max_sub = options.int_value("--max-sub", 8);
  check_max_sub(settings.max_sub);
  const ShadingMode mode = shading_option(options);
  settings.threads = threads_option(options);
  settings.shadows = !options.flag("--no-shadows");
  settings.light_samples = options.int_value("--light-samples", settings.light_samples);
  const bool quiet = options.flag("--quiet");

  write_traced_views(options, file, [&](const SceneView& view, int width, int height) {
    settings.width = width, settings.height = height;
    const auto start = std::chrono::steady_clock::now();
    const BeamTracer tracer(view.scene, mode);
    BeamTraceResult result;
    {
      Progress progress("beamtrace", "tiles", std::size_t(BeamTracer::tile_count(width, height)), quiet);
      settings.progress = &progress;
      result = tracer.render(settings);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(settings, result.stats, seconds, quiet, options.flag("--stats"));
    return std::move(result.image);
  });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(beamtrace, "beamtrace", "pyramidal beam tracer (thesis ch. 2-3) to PNG or PFM", run_beamtrace);

}  // namespace faisceau::app
