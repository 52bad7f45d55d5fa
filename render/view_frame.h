// The part of a map a picture shows: the window X0,Y0,X1,Y1 (map screen
// pixels, default the whole screen) onto an output of width x height
// pixels (default the map's size). One definition for the vector writers
// and the raster, so that both read a window the same way.
#pragma once

#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "gmap/map_data.h"

namespace faisceau {

// Output pixel coordinates q = (screen - origin) · scale; output pixel
// (i, j) is [i, i+1] x [j, j+1].
struct ViewFrame {
  glm::dvec2 origin{0, 0}, scale{1, 1};
  int width = 0, height = 0;
  glm::dvec2 to_output(const glm::dvec2& screen) const { return (screen - origin) * scale; }
  glm::dvec2 to_screen(const glm::dvec2& output) const { return origin + output / scale; }
};

// Throws std::invalid_argument for a negative or empty size, a window
// without X1 > X0 and Y1 > Y0, or one too small for a double's scale.
ViewFrame view_frame(const MapData& map, const std::optional<glm::dvec4>& window, int width, int height);

}  // namespace faisceau
