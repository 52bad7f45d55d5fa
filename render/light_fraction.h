// The lit fraction of a point toward a light, one definition for every
// renderer (docs/scene-format.md, spherical lights; issue 15 item 3):
//
//   a point light: 1 when the open segment from the point to the light meets
//   no face and the light is on the viewed side of the point's face, else 0
//   (docs/scene-format.md, "Light");
//
//   a spherical light (centre c, radius r) seen from a point p at distance
//   d > r: the visible fraction of the light's disc as seen from p, i.e. of
//   the cone of directions from p that meet the sphere (half-angle
//   asin(r / d)), the fraction of its solid angle along which no face lies
//   between p and the sphere (the point's own face blocks the directions
//   behind its plane). A point inside the sphere (d <= r) is wholly lit.
//
// Shading multiplies the fraction by the point light's Lambert term toward
// the centre (render/shading.h), so a sphere of radius 0 is its point light.
// The exact map has no fractions yet: it treats a sphere as a point light
// at its centre (`lit` 0 or 1).
//
// sphere_lit_fraction estimates the fraction with k × k directions, one per
// stratum of equal solid angle (jittered by `uniform`); `blocked(direction,
// t)` says whether the segment from p to p + t · direction is occluded
// (direction of unit length, t the distance to the sphere's near side).
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace faisceau {

template <class Uniform, class Blocked>
double sphere_lit_fraction(const glm::dvec3& p, const glm::dvec3& centre, double radius, int k, Uniform&& uniform,
                           Blocked&& blocked) {
  const glm::dvec3 to = centre - p;
  const double d = glm::length(to);
  if (!(d > radius)) return 1;
  const glm::dvec3 a = to / d;
  // An orthonormal frame (a, b1, b2) (Duff et al. 2017, branchless).
  const double sign = std::copysign(1.0, a.z);
  const double e = -1 / (sign + a.z), f = a.x * a.y * e;
  const glm::dvec3 b1(1 + sign * a.x * a.x * e, sign * f, -sign * a.x);
  const glm::dvec3 b2(f, sign + a.y * a.y * e, -a.y);
  // 1 - cos(half-angle), without cancellation for small r / d.
  const double s = radius / d;
  const double cap = s * s / (1 + std::sqrt(1 - s * s));
  int unblocked = 0;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      // (1 - cos θ) uniform in [0, cap) and φ uniform: uniform in solid angle.
      const double w = cap * (i + uniform()) / k;
      const double phi = 2 * M_PI * (j + uniform()) / k;
      const double sin_theta = std::sqrt(w * (2 - w)), cos_theta = 1 - w;
      const glm::dvec3 dir = cos_theta * a + sin_theta * (std::cos(phi) * b1 + std::sin(phi) * b2);
      // The near intersection with the sphere: |p + t dir - c| = r.
      const double along = d * cos_theta, across = d * sin_theta;
      const double t = along - std::sqrt(std::max(0.0, (radius - across) * (radius + across)));
      if (!blocked(dir, t)) ++unblocked;
    }
  return double(unblocked) / double(k * k);
}

}  // namespace faisceau
