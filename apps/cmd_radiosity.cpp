// faisceau radiosity SCENE -o OUT.svg|.pdf|.png|.pfm [--iterations N] [--patch-size S]:
// progressive radiosity (visibility/radiosity.h) drawn through the exact image map.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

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
    "                          [-o - --format svg|pdf|png|pfm]\n"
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
    "image map coloured by the radiosity of the side of each face the eye sees:\n"
    ".png and .pfm per patch (the patch under each pixel part's centroid), .svg and\n"
    ".pdf flat per face (area-weighted mean of its patches); no interpolation.\n"
    "Background regions keep the background colour. Without any emitter the\n"
    "picture is black, with a warning. --stats prints CSV on stdout, one row per\n"
    "shooting: iteration,emitted,shot,unshot,absorbed,escaped (powers summed over\n"
    "the three channels; emitted = unshot + absorbed + escaped).\n";

// Whether the camera sees the front (normal) side of face `f`.
bool front_seen(const Camera& camera, const Face& f) {
  return camera.orthographic ? glm::dot(f.normal, camera.look_at - camera.eye) < 0
                             : glm::dot(f.normal, camera.eye) > f.offset;
}

// Colour per source face: the area-weighted mean radiosity of the patches on
// the side of each face the camera sees.
std::vector<glm::dvec3> face_radiosity(const Scene& scene, const ProgressiveRadiosity& solution) {
  std::vector<glm::dvec3> power(std::size_t(scene.source_count), glm::dvec3(0));
  std::vector<double> area(power.size(), 0);
  const auto& patches = solution.patches();
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const Face& f = scene.faces[std::size_t(patches[i].face)];
    if (patches[i].front != front_seen(scene.camera, f)) continue;
    power[std::size_t(f.source)] += solution.radiosity()[i] * patches[i].area;
    area[std::size_t(f.source)] += patches[i].area;
  }
  for (std::size_t s = 0; s < power.size(); ++s)
    if (area[s] > 0) power[s] /= area[s];
  return power;
}

// For rasters: the radiosity of the patch (on the side the eye sees) under
// a screen point of a region, found on the planes of its source face.
class PatchRadiosityAt {
 public:
  PatchRadiosityAt(const Scene& scene, const ProgressiveRadiosity& solution, int width, int height)
      : solution_(solution), camera_(shading_camera(scene.camera)), width_(width), height_(height),
        pieces_(std::size_t(scene.source_count)) {
    std::vector<int> piece_of(scene.faces.size(), -1);
    for (std::size_t i = 0; i < solution.patches().size(); ++i) {
      const Patch& patch = solution.patches()[i];
      const Face& f = scene.faces[std::size_t(patch.face)];
      if (patch.front != front_seen(scene.camera, f)) continue;
      auto& pieces = pieces_[std::size_t(f.source)];
      int& piece = piece_of[std::size_t(patch.face)];
      if (piece < 0) piece = int(pieces.size()), pieces.push_back({f.normal, f.offset, {}});
      pieces[std::size_t(piece)].patches.push_back(i);
    }
  }

  glm::dvec3 operator()(const Region& region, const glm::dvec2& screen) const {
    const SightLine line = sight_line(camera_, width_, height_, screen);
    const auto& patches = solution_.patches();
    std::size_t nearest = patches.size();
    double nearest_distance = INFINITY;
    for (const Piece& piece : pieces_[std::size_t(region.path.front().face)]) {
      const double along = glm::dot(piece.normal, line.direction);
      if (along == 0) continue;
      const glm::dvec3 at = line.origin + ((piece.offset - glm::dot(piece.normal, line.origin)) / along) * line.direction;
      for (const std::size_t i : piece.patches) {
        const Patch& patch = patches[i];
        if (inside(patch, at)) return solution_.radiosity()[i];
        // Points on a patch's edge may round outside every patch: the nearest centre then.
        if (const double d = glm::length(at - patch.centre); d < nearest_distance) nearest_distance = d, nearest = i;
      }
    }
    return nearest < patches.size() ? solution_.radiosity()[nearest] : glm::dvec3(0);
  }

 private:
  struct Piece {
    glm::dvec3 normal;
    double offset;
    std::vector<std::size_t> patches;
  };
  static bool inside(const Patch& patch, const glm::dvec3& at) {
    const auto& c = patch.corners;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (glm::dot(glm::cross(c[(k + 1) % c.size()] - c[k], at - c[k]), patch.normal) < 0) return false;
    return true;
  }
  const ProgressiveRadiosity& solution_;
  ShadingCamera camera_;
  int width_, height_;
  std::vector<std::vector<Piece>> pieces_;  // per source face: its scene faces with patches on the seen side
};

int run_radiosity(const Args& args) {
  std::set<std::string> valued = kMapOptions;
  valued.erase("--max-depth");  // radiosity follows no mirror: the map needs only what the eye sees
  valued.insert({"--output", "--max-pixels", "--iterations", "--patch-size", "--format"});
  const Options options(args, valued, {"--help", "--quiet", "--linear", "--srgb", "--edges", "--stats"});
  if (options.flag("--help")) {
    std::fputs(kHelp, stdout);
    std::fputs(kKernelHelp, stdout);
    std::fputs(kCameraHelp, stdout);
    return 0;
  }
  PictureOutput output = picture_output(options);
  output.mode = ShadingMode::flat;
  if (output.path == "-" && options.flag("--stats"))
    throw InputError("--stats", "prints on standard output, where -o - writes the picture: give -o a file");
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
    const PatchRadiosityAt patch_radiosity(scene, solution, view.width, view.height);
    if (!output.quiet)
      std::fprintf(stderr,
                   "radiosity: %zu patches, %d shootings (%d with form factors scaled to 1), %lld rays, unshot %.3g "
                   "of emitted, %.3f s\n",
                   solution.patches().size(), solution.shootings(), solution.scaled_shootings(), solution.rays(),
                   total(solution.energy().emitted) > 0
                       ? total(solution.energy().unshot) / total(solution.energy().emitted)
                       : 0.0,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    SceneMapJob job = map_scene(options, std::move(view), {false, false});
    color_regions_by_face(job.map, colors);
    const RegionColorAt color_at = std::cref(patch_radiosity);
    draw_picture(job.map, output, {}, out, &color_at);
  });
  return 0;
}

}  // namespace

FAISCEAU_COMMAND(radiosity, "radiosity", "progressive radiosity drawn through the exact image map", run_radiosity);

}  // namespace faisceau::app
