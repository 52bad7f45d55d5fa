// faisceau radiosity SCENE -o OUT.svg|.pdf|.png|.pfm [--iterations N] [--patch-size S]:
// progressive radiosity (visibility/radiosity.h) drawn through the exact image map.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "apps/command.h"
#include "apps/picture_output.h"
#include "apps/scene_map_job.h"
#include "gmap/progress.h"
#include "render/raytracer.h"
#include "visibility/radiosity.h"

namespace faisceau::app {
namespace {

const char* const kHelp =
    "usage: faisceau radiosity SCENE.json -o OUT.svg|.pdf|.png|.pfm [--iterations N]\n"
    "                          [--patch-size S] [--threads N] [--stats] [--edges] [--linear]\n"
    "                          [--quiet] [--size WxH] [--kernel exact|fast] [--max-pixels N]\n"
    "                          [--camera NAME] [--eye X,Y,Z] [--look-at X,Y,Z] [--up X,Y,Z] [--fov DEG]\n"
    "Progressive refinement radiosity [Cohen et al. 1988, Wallace et al. 1989]: faces\n"
    "whose material has \"emit\" emit it (radiant exitance, from the side of their\n"
    "normal); every face is diffuse and opaque, reflectance its material's colour\n"
    "(\"reflect\", \"transmit\" and the lights are ignored). Faces are split into\n"
    "two-sided patches with edges at most --patch-size S (scene units; default 1/10\n"
    "of the scene's bounding-box diagonal). Each shooting gives the unshot power of\n"
    "the patch that has the most to every patch facing it, with the point-to-polygon\n"
    "form factor (Lambert's contour integral, exact) from the shooter's centre and\n"
    "visibility by one centre-to-centre ray (Embree): both APPROXIMATE for the patch\n"
    "as a whole. --iterations N shootings (default: until the unshot power is below\n"
    "1e-3 of the emitted power, at most 100 per patch). The picture is the exact\n"
    "image map with each region coloured by the radiosity of the side of its face\n"
    "the eye sees (area-weighted mean of its patches; flat per face, no\n"
    "interpolation), background regions in the background colour. Without any\n"
    "emitter it is black, with a warning. --stats prints CSV on stdout, one row per\n"
    "shooting: iteration,emitted,shot,unshot,absorbed,escaped (powers summed over\n"
    "the three channels; emitted = unshot + absorbed + escaped).\n";

// Colour per source face: the area-weighted mean radiosity of the patches on
// the side of each face the camera sees.
std::vector<glm::dvec3> face_radiosity(const Scene& scene, const ProgressiveRadiosity& solution) {
  const Camera& camera = scene.camera;
  const glm::dvec3 forward = camera.look_at - camera.eye;
  std::vector<glm::dvec3> power(std::size_t(scene.source_count), glm::dvec3(0));
  std::vector<double> area(power.size(), 0);
  const auto& patches = solution.patches();
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const Face& f = scene.faces[std::size_t(patches[i].face)];
    const bool front_seen = camera.orthographic ? glm::dot(f.normal, forward) < 0
                                                : glm::dot(f.normal, camera.eye) > f.offset;
    if (patches[i].front != front_seen) continue;
    power[std::size_t(f.source)] += solution.radiosity()[i] * patches[i].area;
    area[std::size_t(f.source)] += patches[i].area;
  }
  for (std::size_t s = 0; s < power.size(); ++s)
    if (area[s] > 0) power[s] /= area[s];
  return power;
}

int run_radiosity(const Args& args) {
  std::set<std::string> valued = kMapOptions;
  valued.erase("--max-depth");  // radiosity follows no mirror: the map needs only what the eye sees
  valued.insert({"--output", "--max-pixels", "--iterations", "--patch-size"});
  const Options options(args, valued, {"--help", "--quiet", "--linear", "--srgb", "--edges", "--stats"});
  if (options.flag("--help")) {
    std::fputs(kHelp, stdout);
    std::fputs(kKernelHelp, stdout);
    std::fputs(kCameraHelp, stdout);
    return 0;
  }
  PictureOutput output = picture_output(options);
  output.mode = ShadingMode::flat;
  const int iterations = options.int_value("--iterations", 0);
  if (options.value("--iterations") && iterations < 1) throw InputError("--iterations", "must be 1 or more");
  const double patch_size = options.double_value("--patch-size", 0);
  if (options.value("--patch-size") && !(patch_size > 0 && std::isfinite(patch_size)))
    throw InputError("--patch-size", "must be a positive number");
  const int threads = threads_option(options);
  const bool stats = options.flag("--stats");

  write_views(options, output.path, [&](SceneView view, std::ostream& out) {
    const auto start = std::chrono::steady_clock::now();
    Scene& scene = view.scene;
    scene.max_depth = 0;
    const double size = patch_size > 0 ? std::ldexp(patch_size, scene.scale_exponent) : default_patch_size(scene);
    const RayTracer tracer(scene, ShadingMode::flat);
    ProgressiveRadiosity solution(
        mesh_patches(scene, size),
        [&](const glm::dvec3& from, int face, const glm::dvec3& to) { return tracer.segment_blocked(from, face, to); },
        threads);
    if (total(solution.energy().emitted) == 0)
      print_warning(scene.path, "no face emits (no material has \"emit\"): the picture is black");
    const std::size_t most = iterations > 0 ? std::size_t(iterations) : 100 * solution.patches().size();
    std::string rows = "iteration,emitted,shot,unshot,absorbed,escaped\n";
    {
      Progress progress("radiosity", "shootings", most, output.quiet);
      for (std::size_t k = 0; k < most; ++k) {
        if (iterations == 0 && total(solution.energy().unshot) < 1e-3 * total(solution.energy().emitted)) break;
        if (!solution.shoot()) break;
        progress.advance();
        if (!stats) continue;
        const RadiosityEnergy& e = solution.energy();
        char row[256];
        std::snprintf(row, sizeof row, "%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", solution.shootings(), total(e.emitted),
                      total(e.shot), total(e.unshot), total(e.absorbed), total(e.escaped));
        rows += row;
      }
    }
    if (stats) std::fputs(rows.c_str(), stdout);
    const std::vector<glm::dvec3> colors = face_radiosity(scene, solution);
    if (!output.quiet)
      std::fprintf(stderr, "radiosity: %zu patches, %d shootings, %lld rays, unshot %.3g of emitted, %.3f s\n",
                   solution.patches().size(), solution.shootings(), solution.rays(),
                   total(solution.energy().emitted) > 0
                       ? total(solution.energy().unshot) / total(solution.energy().emitted)
                       : 0.0,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    SceneMapJob job = map_scene(options, std::move(view), {false, false});
    color_regions_by_face(job.map, colors);
    draw_picture(job.map, output, {}, out);
  });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(radiosity, "radiosity", "progressive radiosity drawn through the exact image map", run_radiosity);

}  // namespace faisceau::app
