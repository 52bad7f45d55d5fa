#include "gmap/transform.h"

#include <cmath>

namespace faisceau {

void sin_cos_deg(double degrees, double& s, double& c) {
  const double turn = std::fmod(degrees, 360.0);
  const double quarter = turn / 90.0;
  if (quarter == std::floor(quarter)) {
    static const double kSin[4] = {0, 1, 0, -1};
    const int k = (int(quarter) % 4 + 4) % 4;
    s = kSin[k];
    c = kSin[(k + 1) % 4];
    return;
  }
  const double r = turn * (M_PI / 180.0);
  s = std::sin(r);
  c = std::cos(r);
}

glm::dvec3 Transform::operator()(const glm::dvec3& p) const {
  glm::dvec3 q = p * scale;
  double s, c;
  if (rotate_deg.x != 0) {
    sin_cos_deg(rotate_deg.x, s, c);
    q = {q.x, c * q.y - s * q.z, s * q.y + c * q.z};
  }
  if (rotate_deg.y != 0) {
    sin_cos_deg(rotate_deg.y, s, c);
    q = {c * q.x + s * q.z, q.y, -s * q.x + c * q.z};
  }
  if (rotate_deg.z != 0) {
    sin_cos_deg(rotate_deg.z, s, c);
    q = {c * q.x - s * q.y, s * q.x + c * q.y, q.z};
  }
  return q + translate;
}

}  // namespace faisceau
