#include "apps/scene_map_job.h"

#include "render/shading.h"
#include "visibility/direct_visibility.h"

namespace faisceau::app {

const std::set<std::string> kSceneOptions = {"--size", "--max-depth", "--output"};

SceneMapJob run_scene_map(const Options& options) {
  options.expect_positional(1, "SCENE");
  SceneMapJob job;
  Scene scene = load_scene(options.positional()[0], print_warning);
  job.width = scene.camera.width;
  job.height = scene.camera.height;
  image_size(options, job.width, job.height);
  const int depth = options.int_value("--max-depth", scene.max_depth);
  if (depth < 0 || depth > 64) throw InputError("--max-depth", "must be between 0 and 64");
  scene.max_depth = depth;
  job.scene = std::make_unique<SceneMap>(std::move(scene));
  DirectVisibility visibility = compute_direct_visibility(*job.scene, job.width, job.height);
  job.map = direct_map_data(*job.scene, visibility, job.width, job.height);
  job.map.shading = shading_of(job.scene->scene(), job.map);
  return job;
}

}  // namespace faisceau::app
