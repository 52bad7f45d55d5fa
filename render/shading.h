// The shading model, one for every output (CONTRACT.md section 2):
// `flat` paints each region with its `color`; `lit` is ambient + Lambert
// from the point lights, two-sided (the normal turned toward the eye),
// without distance falloff, times the face's material colour:
//   colour = material · (kAmbient + Σ_lights intensity · light colour · max(0, n·l))
// using the region's `lit` where the map has it (shadows), every light
// otherwise. Vector outputs evaluate it at one point per region: the
// centroid of the largest triangle of an ear-clipping of its outer ring
// (always inside the outer ring).
#pragma once

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "gmap/diagnostics.h"
#include "gmap/map_data.h"
#include "gmap/scene.h"

namespace faisceau {

enum class ShadingMode { flat, lit };

constexpr double kAmbient = 0.15;

// A point inside the outer ring of a region (see above).
glm::dvec2 shading_point(const Region& region);

// One colour per region. `scene` gives the faces' normals and materials and
// the lights; it is required for `lit`. Warns once when lights are
// treated as unoccluded because the map has no `lit`.
std::vector<glm::dvec3> region_colors(const MapData& map, const Scene* scene, ShadingMode mode,
                                      const WarningSink& warn);

}  // namespace faisceau
