// What `map`, `render` and `visible` share: load the scene, apply the
// common options, compute the direct visibility map.
#pragma once

#include <string>

#include "apps/options.h"
#include "gmap/map_data.h"
#include <memory>

#include "gmap/scene.h"
#include "gmap/scene_map.h"
#include "visibility/kernel.h"

namespace faisceau::app {

// Valued options every scene command accepts.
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

// Loads the scene file `path` and applies --max-depth; `width` and
// `height` get the camera's size or --size.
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

// Loads SCENE (the one positional argument) with load_scene_option, then
// computes the image map (exact unless --kernel fast) with what `needs` asks.
SceneMapJob run_scene_map(const Options& options, const MapNeeds& needs = {});

}  // namespace faisceau::app
