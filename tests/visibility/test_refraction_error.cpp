// How far Heckbert's virtual-eye refraction (the map's approximation,
// render/shading.h) moves the contours of a checkerboard seen through a
// glass slab, against true refraction (Snell's law at both faces), as the
// viewing angle grows. Prints the table BENCHMARKS.md quotes.
//
// For a screen point s, the approximate sight line meets the board at
// X_a(s) and the true one at X_t(s). A contour through X_t is drawn by the
// map at the screen point s' with X_a(s') = X_t(s): s' - s = J⁻¹ (X_t - X_a),
// J the Jacobian of X_a (central differences) — the displacement in pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "render/shading.h"

namespace faisceau {
namespace {

constexpr double kIor = 1.5, kTop = 1.5, kBottom = 1.0;  // the slab of data/scenes/glass-slab.json
constexpr int kWidth = 640, kHeight = 480;

ShadingFace plane_y(double y, double ior) {
  ShadingFace f;
  f.normal = {0, 1, 0};  // the slab's top: outward; its bottom is the same plane orientation
  f.offset = y;
  f.transmit = 0.9;
  f.ior = ior;
  return f;
}

// Snell's law for a unit direction d through a plane of unit normal n,
// index ratio eta = n_from / n_to (no total reflection through a slab).
glm::dvec3 snell(const glm::dvec3& d, glm::dvec3 n, double eta) {
  if (glm::dot(d, n) > 0) n = -n;
  const double c = -glm::dot(d, n);
  const double k = 1 - eta * eta * (1 - c * c);
  return eta * d + (eta * c - std::sqrt(k)) * n;
}

glm::dvec2 on_board(const glm::dvec3& o, const glm::dvec3& d) {
  const double t = -o.y / d.y;
  return {o.x + t * d.x, o.z + t * d.z};
}

struct Camera {
  ShadingCamera frame;
  explicit Camera(double angle_deg) {
    const double a = angle_deg * M_PI / 180;
    frame.eye = {0, 8 * std::cos(a), 8 * std::sin(a)};
    frame.f = glm::normalize(-frame.eye);
    frame.r = glm::normalize(glm::cross(frame.f, glm::dvec3(0, 1, 0.0001)));
    frame.u = glm::cross(frame.r, frame.f);
    frame.t = std::tan(20 * M_PI / 180);
  }
  SightLine line(const glm::dvec2& s) const { return sight_line(frame, kWidth, kHeight, s); }
};

// The board point the map's approximation shows at s: through the top
// (entering, k = ior) and the bottom (leaving, k = 1/ior).
glm::dvec2 approximate(const Camera& c, const glm::dvec2& s) {
  // The bottom face's normal points down (outward): leaving is along it.
  ShadingFace top = plane_y(kTop, kIor), bottom = plane_y(kBottom, kIor);
  bottom.normal = {0, -1, 0};
  bottom.offset = -kBottom;
  SightLine l = c.line(s);
  l = refracted(l, top, hit_point(l, top));
  l = refracted(l, bottom, hit_point(l, bottom));
  return on_board(l.origin, l.direction);
}

glm::dvec2 true_refraction(const Camera& c, const glm::dvec2& s) {
  const SightLine l = c.line(s);
  glm::dvec3 d = glm::normalize(l.direction);
  glm::dvec3 p = l.origin + d * ((kTop - l.origin.y) / d.y);
  d = snell(d, {0, 1, 0}, 1 / kIor);
  p = p + d * ((kBottom - p.y) / d.y);
  d = snell(d, {0, 1, 0}, kIor);
  return on_board(p, d);
}

// Displacement (px) at s.
double displacement(const Camera& c, const glm::dvec2& s) {
  const double h = 0.25;
  const glm::dvec2 dx = (approximate(c, s + glm::dvec2(h, 0)) - approximate(c, s - glm::dvec2(h, 0))) / (2 * h);
  const glm::dvec2 dy = (approximate(c, s + glm::dvec2(0, h)) - approximate(c, s - glm::dvec2(0, h))) / (2 * h);
  const glm::dvec2 e = true_refraction(c, s) - approximate(c, s);
  const double det = dx.x * dy.y - dx.y * dy.x;
  const glm::dvec2 shift((e.x * dy.y - e.y * dy.x) / det, (dx.x * e.y - dx.y * e.x) / det);
  return glm::length(shift);
}

double incidence_deg(const Camera& c, const glm::dvec2& s) {
  const glm::dvec3 d = glm::normalize(c.line(s).direction);
  return std::acos(-d.y) * 180 / M_PI;
}

TEST(RefractionError, VirtualEyeContourDisplacementAgainstViewingAngle) {
  std::printf("| viewing angle (deg) | contour displacement, median px | max px |\n|---|---|---|\n");
  double at_normal = 0, at_60 = 0;
  for (const double angle : {0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0}) {
    const Camera c(angle);
    std::vector<double> shifts;
    double incidence = 0;
    // A block of screen points around the centre (all through the slab).
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j) {
        const glm::dvec2 s(kWidth / 2.0 + 12 * i, kHeight / 2.0 + 12 * j);
        shifts.push_back(displacement(c, s));
        if (i == 0 && j == 0) incidence = incidence_deg(c, s);
      }
    std::sort(shifts.begin(), shifts.end());
    const double median = shifts[shifts.size() / 2], worst = shifts.back();
    std::printf("| %.0f | %.3f | %.3f |\n", incidence, median, worst);
    if (angle == 0) at_normal = worst;
    if (angle == 60) at_60 = median;
  }
  // Exact along the normal, growing with the angle: the approximation is
  // paraxial (tan θ_t ≈ tan θ_i / k instead of Snell's sines).
  EXPECT_LT(at_normal, 0.5);
  EXPECT_GT(at_60, 5 * at_normal);
}

TEST(RefractionError, VirtualEyeIsExactAlongTheNormal) {
  const Camera c(0);
  const glm::dvec2 centre(kWidth / 2.0, kHeight / 2.0);
  const glm::dvec2 a = approximate(c, centre), t = true_refraction(c, centre);
  EXPECT_NEAR(a.x, t.x, 1e-9);
  EXPECT_NEAR(a.y, t.y, 1e-9);
}

}  // namespace
}  // namespace faisceau
