#include "render/view_frame.h"

#include <cmath>
#include <stdexcept>

namespace faisceau {

ViewFrame view_frame(const MapData& map, const std::optional<glm::dvec4>& window, int width, int height) {
  if (width < 0 || height < 0) throw std::invalid_argument("the output size must not be negative");
  ViewFrame f;
  f.width = width != 0 ? width : map.width;
  f.height = height != 0 ? height : map.height;
  if (f.width <= 0 || f.height <= 0) throw std::invalid_argument("the output size must be positive");
  const glm::dvec4 w = window.value_or(glm::dvec4(0, 0, map.width, map.height));
  if (!(w.z > w.x && w.w > w.y) || !std::isfinite(w.z - w.x) || !std::isfinite(w.w - w.y))
    throw std::invalid_argument("the window must have X1 > X0 and Y1 > Y0");
  f.origin = {w.x, w.y};
  f.scale = {f.width / (w.z - w.x), f.height / (w.w - w.y)};
  if (!std::isfinite(f.scale.x) || !std::isfinite(f.scale.y))
    throw std::invalid_argument("the window is too small for a double");
  return f;
}

}  // namespace faisceau
