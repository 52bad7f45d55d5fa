// The object transform of docs/scene-format.md:
// p' = T · Rz · Ry · Rx · S · p, angles in degrees, right-handed.
#pragma once

#include <glm/vec3.hpp>

namespace faisceau {

struct Transform {
  glm::dvec3 scale{1, 1, 1};
  glm::dvec3 rotate_deg{0, 0, 0};
  glm::dvec3 translate{0, 0, 0};

  // Applied step by step (scale, rotate about X, Y, Z, translate) rather than
  // as one matrix: a zero angle or unit scale leaves coordinates untouched,
  // and multiples of 90 degrees rotate exactly.
  glm::dvec3 operator()(const glm::dvec3& p) const;

  // True when the transform reverses orientation (odd number of negative
  // scale factors): face normals flip.
  bool mirrors() const { return scale.x * scale.y * scale.z < 0; }
};

// sin and cos of an angle in degrees, exact for multiples of 90.
void sin_cos_deg(double degrees, double& s, double& c);

}  // namespace faisceau
