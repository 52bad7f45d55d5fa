// What `map`, `render` and `visible` share: load the scene, apply the
// common options, compute the direct visibility map.
#pragma once

#include <string>

#include "apps/options.h"
#include "gmap/map_data.h"
#include <memory>

#include "gmap/scene.h"
#include "gmap/scene_map.h"

namespace faisceau::app {

// Valued options every scene command accepts.
extern const std::set<std::string> kSceneOptions;

struct SceneMapJob {
  std::unique_ptr<SceneMap> scene;  // the scene's 3-G-map, owning the scene
  int width = 0, height = 0;
  MapData map;
};

// Loads the scene file `path` and applies --max-depth; `width` and
// `height` get the camera's size or --size.
Scene load_scene_option(const Options& options, const std::string& path, int& width, int& height);

// Loads SCENE (the one positional argument) with load_scene_option, then
// computes the exact image map.
SceneMapJob run_scene_map(const Options& options);

}  // namespace faisceau::app
