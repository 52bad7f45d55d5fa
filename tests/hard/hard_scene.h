// A hand-made or generated test scene of plain polygons (camera, point
// lights, objects, one material each) and its scene-file JSON: what the
// hard cases and the stability suite feed to the loader. No CGAL.
#pragma once

#include <string>
#include <vector>

#include "gmap/scene.h"

namespace faisceau::hard {

using Polygon = std::vector<Vec3>;

struct HardObject {
  std::string name;
  std::vector<Polygon> polygons;
  bool culled = false;
};

struct HardScene {
  Vec3 eye{0, 0, 4}, look_at{0, 0, 0}, up{0, 1, 0};
  bool ortho = false;
  double fov = 60, view_height = 4;
  int width = 256, height = 192;
  double near = 0.01;
  std::vector<Vec3> lights;  // point lights (white, intensity 1); none: the file has no "lights"
  std::vector<HardObject> objects;

  std::size_t polygon_count() const;
};

// The scene file's text; every number with 17 significant digits, so the
// loader reads back exactly these doubles.
std::string scene_json(const HardScene& scene);

// `v` as a JSON number that round-trips.
std::string json_number(double v);

}  // namespace faisceau::hard
