#include "apps/scene_map_job.h"

#include <sys/resource.h>

#include <chrono>

#include "gmap/parallel.h"
#include "render/shading.h"
#include "visibility/direct_visibility.h"

namespace faisceau::app {

const std::set<std::string> kSceneOptions = {"--size", "--max-depth", "--output"};
const std::set<std::string> kMapOptions = {"--size", "--max-depth", "--output", "--kernel", "--threads"};
const char* const kKernelHelp =
    "--kernel exact (default) computes every construction exactly, as CONTRACT.md\n"
    "promises. --kernel fast is OUTSIDE THE CONTRACT: it rounds each constructed\n"
    "screen point and depth comparison to doubles (exact predicates, inexact\n"
    "constructions), so positions carry rounding error and thin or nearly\n"
    "degenerate features may get the wrong label; the map stays a valid planar map.\n"
    "--threads N runs on N threads (default 0: every core this process may use);\n"
    "the output does not depend on it.\n";

Scene load_scene_option(const Options& options, const std::string& path, int& width, int& height) {
  Scene scene = load_scene(path, print_warning);
  width = scene.camera.width;
  height = scene.camera.height;
  image_size(options, width, height);
  const int depth = options.int_value("--max-depth", scene.max_depth);
  if (depth < 0 || depth > 64) throw InputError("--max-depth", "must be between 0 and 64");
  scene.max_depth = depth;
  return scene;
}

int threads_option(const Options& options) {
  const int threads = options.int_value("--threads", 0);
  if (threads < 0) throw InputError("--threads", "must be 0 (every core this process may use) or more");
  return threads == 0 ? available_threads() : threads;
}

Kernel kernel_option(const Options& options) {
  const std::string name = options.value("--kernel").value_or("exact");
  const std::optional<Kernel> kernel = kernel_named(name);
  if (!kernel) throw InputError("--kernel", "expected exact or fast, got '" + name + "'");
  return *kernel;
}

const char* const kCreaseAngleHelp =
    "--crease-angle DEG (default 30, from 0 to 180): a mesh edge shared by two faces\n"
    "whose normals differ by less is no edge at all (not in the map's \"edges\", in\n"
    "no drawing; still a shadow edge where light and shadow meet along it), and is\n"
    "shaded smooth; 0 makes every shared edge between faces of different planes a\n"
    "crease. The map records it as \"crease_angle\".\n";

double crease_angle_option(const Options& options) {
  const double angle = options.double_value("--crease-angle", kDefaultCreaseAngle);
  if (!(angle >= 0 && angle <= 180))
    throw InputError("--crease-angle", "expected degrees from 0 to 180, got '" + *options.value("--crease-angle") + "'");
  return angle;
}

SceneMapJob run_scene_map(const Options& options, const MapNeeds& needs) {
  options.expect_positional(1, "SCENE");
  const Kernel kernel = kernel_option(options);
  SceneMapJob job;
  // The stages before and after the visibility pipeline, timed for stats.
  auto t = std::chrono::steady_clock::now();
  auto lap = [&t] {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - t).count();
    t = now;
    return seconds;
  };
  Scene scene = load_scene_option(options, options.positional()[0], job.width, job.height);
  const double load = lap();
  job.scene = std::make_unique<SceneMap>(std::move(scene));  // its topology is found beside the pipeline
  lap();
  VisibilityOptions what(kernel);
  what.quiet = options.flag("--quiet");
  what.shadows = needs.shadows;
  what.threads = threads_option(options);
  what.crease_angle = crease_angle_option(options);
  DirectVisibility visibility = compute_direct_visibility(*job.scene, job.width, job.height, what);
  if (needs.areas) job.visible_area = direct_areas(job.scene->scene(), visibility);
  job.map = direct_map_data(*job.scene, visibility, job.width, job.height);
  lap();
  if (needs.shading) job.map.shading = shading_of(job.scene->scene(), job.map);
  job.map.stats.push_back({"seconds_load", load});
  job.map.stats.push_back({"seconds_scene_map", job.scene->topology_seconds()});  // on its own thread
  // The 3-G-map makes a volume's darts when the map first names one of its faces.
  job.map.stats.push_back({"scene_volumes", double(job.scene->volume_count())});
  job.map.stats.push_back({"scene_volumes_built", double(job.scene->volumes_built())});
  job.map.stats.push_back({"seconds_shading", lap()});
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  job.map.stats.push_back({"peak_memory_bytes", 1024.0 * double(usage.ru_maxrss)});  // Linux: kilobytes
  return job;
}

}  // namespace faisceau::app
