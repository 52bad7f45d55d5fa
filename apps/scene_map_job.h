// What `map`, `render` and `visible` share: load the scene, apply the
// common options, compute the direct visibility map.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "apps/options.h"
#include "gmap/map_data.h"
#include <memory>

#include "gmap/scene.h"
#include "gmap/scene_map.h"
#include "visibility/kernel.h"

namespace faisceau::app {

// Valued options choosing the camera (camera_choice), which every command
// that reads a scene accepts; their --help lines.
extern const std::set<std::string> kCameraOptions;
extern const char* const kCameraHelp;
extern const char* const kAllCamerasHelp;  // for the commands with --all-cameras (write_views)
// Valued options every command that draws a scene accepts: kCameraOptions,
// --size, --max-depth, --output.
extern const std::set<std::string> kSceneOptions;
// Those of the commands that compute a map: kSceneOptions and --kernel.
extern const std::set<std::string> kMapOptions;
// The --kernel line of their --help.
extern const char* const kKernelHelp;

struct SceneMapJob {
  std::unique_ptr<SceneMap> scene;  // the scene's 3-G-map, owning the scene
  int width = 0, height = 0;
  MapData map;
  std::vector<double> visible_area;  // per source face, from the exact map (MapNeeds::areas)
};

// --camera NAME, then --eye X,Y,Z, --look-at X,Y,Z, --up X,Y,Z, --fov DEG
// (the loader checks them against the scene).
CameraChoice camera_choice(const Options& options);

// Loads the scene file `path` with the camera_choice and applies
// --max-depth; `width` and `height` get the camera's size or --size.
Scene load_scene_option(const Options& options, const std::string& path, int& width, int& height);

// --threads N (default 0: every core this process may use, its affinity
// mask and cgroup quota considered); the output does not depend on it.
int threads_option(const Options& options);

// --kernel exact|fast (default exact); anything else is a usage error.
Kernel kernel_option(const Options& options);

// --crease-angle DEG (default kDefaultCreaseAngle), from 0 to 180.
double crease_angle_option(const Options& options);
// Its --help lines.
extern const char* const kCreaseAngleHelp;

// What a command needs of the map: a scene pays only for what is asked.
struct MapNeeds {
  bool shadows = true;  // else paths have no `lit`
  bool shading = true;  // the map's "shading" member, for lit pictures
  bool areas = false;   // SceneMapJob::visible_area
};

// A scene as a command draws it: with one camera, at an image size.
struct SceneView {
  Scene scene;
  int width = 0, height = 0;
  double load_seconds = 0;
};

// SCENE (the one positional argument) loaded with load_scene_option.
SceneView load_view(const Options& options);

// Draws the views of SCENE to their outputs: the camera_choice's to
// `output`, or with --all-cameras (a flag of the command; the camera
// options then contradict it) each named camera's, in name order, to
// OUT-NAME.ext for an `output` OUT.ext. All are written, then all renamed
// (write_files_atomically): every output, or none.
using DrawView = std::function<void(SceneView view, std::ostream& out)>;
void write_views(const Options& options, const std::string& output, const DrawView& draw);

// The image map of `view` (exact unless --kernel fast) with what `needs` asks.
SceneMapJob map_scene(const Options& options, SceneView view, const MapNeeds& needs);

// map_scene of load_view.
SceneMapJob run_scene_map(const Options& options, const MapNeeds& needs = {});

}  // namespace faisceau::app
