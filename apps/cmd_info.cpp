// faisceau info SCENE: the scene and its 3-G-map, counted and checked.
#include <cmath>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <string>

#include <glm/common.hpp>

#include "apps/command.h"
#include "apps/options.h"
#include "apps/scene_map_job.h"
#include "gmap/scene.h"
#include "gmap/scene_map.h"

namespace faisceau::app {
namespace {

int run_info(const Args& args) {
  const Options options(args, kCameraOptions, {"--help"});
  if (options.flag("--help")) {
    std::printf(
        "usage: faisceau info SCENE.json [--camera NAME] [--eye X,Y,Z] [--look-at X,Y,Z]\n"
        "                     [--up X,Y,Z] [--fov DEG]\n"
        "Loads the scene, builds its 3-G-map and prints its statistics, ending\n"
        "with \"valid: true\" or \"valid: false\" (exit code 1 when false).\n"
        "The camera options are checked against the scene as other commands do.\n");
    return 0;
  }
  options.expect_positional(1, "SCENE");
  const auto start = std::chrono::steady_clock::now();
  Scene scene = load_scene(options.positional()[0], print_warning, camera_choice(options));
  const double load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t points = scene.points.size(), faces = scene.faces.size();
  const int sources = scene.source_count;
  const std::size_t dropped = scene.dropped.size(), split = scene.split.size();
  const std::size_t objects = scene.objects.size(), lights = scene.lights.size();
  const std::size_t materials = scene.materials.size(), cameras = scene.cameras.size();
  Vec3 lo(0.0), hi(0.0);
  for (std::size_t i = 0; i < points; ++i) {
    lo = i ? glm::min(lo, scene.points[i]) : scene.points[i];
    hi = i ? glm::max(hi, scene.points[i]) : scene.points[i];
  }
  for (int k = 0; k < 3; ++k)  // in the file's units
    lo[k] = std::ldexp(lo[k], -scene.scale_exponent), hi[k] = std::ldexp(hi[k], -scene.scale_exponent);
  const std::string path = scene.path;

  // The whole 3-G-map: stats() makes the darts of every volume.
  const auto build_start = std::chrono::steady_clock::now();
  const SceneMap map(std::move(scene));
  const SceneMapStats st = map.stats();
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  std::vector<std::string> problems;
  const bool valid = map.is_valid(&problems);
  for (const auto& p : problems) print_warning(path, p);

  std::printf("scene: %s\n", path.c_str());
  std::printf("objects: %zu\nmaterials: %zu\nlights: %zu\ncameras: %zu\n", objects, materials, lights, cameras);
  std::printf("polygons: %d\n", sources);
  std::printf("polygons dropped (degenerate): %zu\n", dropped);
  std::printf("polygons split (non-planar): %zu\n", split);
  std::printf("faces: %zu\n", faces);
  std::printf("vertices: %zu\n", st.cells[0]);
  std::printf("edges: %zu\n", st.edges);
  std::printf("darts: %zu\n", st.darts);
  std::printf("cells: 0:%zu 1:%zu 2:%zu 3:%zu\n", st.cells[0], st.cells[1], st.cells[2], st.cells[3]);
  std::printf("boundary edges: %zu\n", st.boundary_edges);
  std::printf("boundary loops: %zu\n", st.boundary_loops);
  std::printf("non-manifold edges: %zu\n", st.non_manifold_edges);
  // Shortest round-trip digits (548.8, not 548.79999999999995).
  const auto number = [](double v) {
    char text[32];
    return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
  };
  if (points)
    std::printf("bounding box: [%s, %s, %s] - [%s, %s, %s]\n", number(lo.x).c_str(), number(lo.y).c_str(),
                number(lo.z).c_str(), number(hi.x).c_str(), number(hi.y).c_str(), number(hi.z).c_str());
  else
    std::printf("bounding box: empty\n");
  std::printf("load seconds: %.6f\nmap seconds: %.6f\n", load_seconds, build_seconds);
  std::printf("valid: %s\n", valid ? "true" : "false");
  return valid ? 0 : 1;
}

}  // namespace

FAISCEAU_COMMAND(info, "info", "scene and 3-G-map statistics; a line \"valid: true|false\"", run_info);

}  // namespace faisceau::app
