#include "apps/scene_map_job.h"

#include <sys/resource.h>

#include <charconv>
#include <chrono>
#include <cmath>

#include "gmap/atomic_file.h"
#include "gmap/parallel.h"
#include "render/shading.h"
#include "visibility/direct_visibility.h"

namespace faisceau::app {

namespace {
std::set<std::string> with(std::set<std::string> options, const std::set<std::string>& more) {
  options.insert(more.begin(), more.end());
  return options;
}
}  // namespace

const std::set<std::string> kCameraOptions = {"--camera", "--eye", "--look-at", "--up", "--fov"};
const char* const kCameraHelp =
    "--camera NAME uses the scene's camera NAME (its \"cameras\") instead of its\n"
    "\"camera\"; --eye X,Y,Z, --look-at X,Y,Z, --up X,Y,Z and --fov DEG (vertical,\n"
    "perspective cameras) then replace those fields of it, in scene units.\n";
const char* const kAllCamerasHelp =
    "--all-cameras draws every named camera instead, to OUT-NAME.ext for -o OUT.ext\n"
    "(all the outputs, or none on an error).\n";
const std::set<std::string> kSceneOptions = with(kCameraOptions, {"--size", "--max-depth", "--output"});
const std::set<std::string> kMapOptions = with(kSceneOptions, {"--kernel", "--threads"});
const char* const kKernelHelp =
    "--kernel exact (default) computes every construction exactly, as the contract\n"
    "promises. --kernel fast is OUTSIDE THE CONTRACT: it rounds each constructed\n"
    "screen point and depth comparison to doubles (exact predicates, inexact\n"
    "constructions), so positions carry rounding error and thin or nearly\n"
    "degenerate features may get the wrong label; the map stays a valid planar map.\n"
    "--threads N runs on N threads (default 0: every core this process may use);\n"
    "the output does not depend on it.\n";

namespace {

// X,Y,Z: three finite numbers.
glm::dvec3 vector_value(const Options& options, const std::string& name) {
  const std::string text = *options.value(name);
  glm::dvec3 v(0.0);
  const char* at = text.data();
  const char* const end = text.data() + text.size();
  for (int k = 0; k < 3; ++k) {
    const auto [stop, error] = std::from_chars(at, end, v[k]);
    const char expected = k < 2 ? ',' : '\0';
    if (error != std::errc() || !std::isfinite(v[k]) || (stop == end ? expected != '\0' : *stop != expected))
      throw InputError(name, "expected X,Y,Z (three numbers), got '" + text + "'");
    at = stop + (k < 2 ? 1 : 0);
  }
  return v;
}

}  // namespace

CameraChoice camera_choice(const Options& options) {
  if (options.flag("--all-cameras"))
    for (const std::string& option : kCameraOptions)
      if (options.value(option)) throw InputError("--all-cameras", "contradicts " + option);
  CameraChoice choice;
  if (const auto name = options.value("--camera")) {
    if (name->empty()) throw InputError("--camera", "expected a camera name");
    choice.name = *name;
  }
  if (options.value("--eye")) choice.eye = vector_value(options, "--eye");
  if (options.value("--look-at")) choice.look_at = vector_value(options, "--look-at");
  if (options.value("--up")) choice.up = vector_value(options, "--up");
  if (options.value("--fov")) choice.fov_y_deg = options.double_value("--fov", 0);
  return choice;
}

Scene load_scene_option(const Options& options, const std::string& path, int& width, int& height) {
  Scene scene = load_scene(path, print_warning, camera_choice(options));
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

SceneView load_view(const Options& options) {
  options.expect_positional(1, "SCENE");
  const auto start = std::chrono::steady_clock::now();
  SceneView view;
  view.scene = load_scene_option(options, options.positional()[0], view.width, view.height);
  view.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return view;
}

void write_views(const Options& options, const std::string& output, const DrawView& draw) {
  SceneView loaded = load_view(options);
  if (!options.flag("--all-cameras")) {
    write_file_atomically(output, [&](std::ostream& out) { draw(std::move(loaded), out); });
    return;
  }
  const std::vector<NamedCamera>& cameras = loaded.scene.cameras;
  if (cameras.empty()) throw InputError("--all-cameras", loaded.scene.path + " has no \"cameras\"");
  if (output == "-") throw InputError("--all-cameras", "writes a file per camera: -o - (standard output) takes one");
  const std::string extension = extension_of(output);
  const std::string stem = output.substr(0, output.size() - extension.size());
  std::vector<OutputFile> files;
  for (const NamedCamera& named : cameras) {
    if (named.name.empty() || named.name.find_first_of(std::string("/\0", 2)) != std::string::npos)
      throw InputError("--all-cameras", "the camera name \"" + named.name + "\" cannot be part of a file name");
    files.push_back({stem + "-" + named.name + extension, [&, &named = named](std::ostream& out) {
                       SceneView view;
                       view.scene = loaded.scene;
                       view.scene.camera = named.camera;
                       view.width = named.camera.width;
                       view.height = named.camera.height;
                       image_size(options, view.width, view.height);
                       view.load_seconds = loaded.load_seconds;
                       draw(std::move(view), out);
                     }});
  }
  write_files_atomically(files);
}

SceneMapJob run_scene_map(const Options& options, const MapNeeds& needs) {
  return map_scene(options, load_view(options), needs);
}

SceneMapJob map_scene(const Options& options, SceneView view, const MapNeeds& needs) {
  const Kernel kernel = kernel_option(options);
  SceneMapJob job;
  job.width = view.width;
  job.height = view.height;
  // The stages before and after the visibility pipeline, timed for stats.
  auto t = std::chrono::steady_clock::now();
  auto lap = [&t] {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - t).count();
    t = now;
    return seconds;
  };
  const double load = view.load_seconds;
  job.scene = std::make_unique<SceneMap>(std::move(view.scene));  // its topology is found beside the pipeline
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
  job.map.stats.push_back({"threads", double(what.threads)});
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
