#include "visibility/radiosity.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <glm/geometric.hpp>

#include "gmap/parallel.h"
#include "gmap/polygon.h"

namespace faisceau {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Pieces along a length so that each is at most `size`.
int pieces(double length, double size) { return std::max(1, int(std::ceil(length / size))); }

bool convex_quad(const std::vector<glm::dvec3>& p, const glm::dvec3& normal) {
  for (int k = 0; k < 4; ++k)
    if (glm::dot(glm::cross(p[(k + 1) % 4] - p[k], p[(k + 2) % 4] - p[(k + 1) % 4]), normal) <= 0) return false;
  return true;
}

// Both sides of one convex piece of a face.
void add_patches(const Scene& scene, int face, std::vector<glm::dvec3> corners, std::vector<Patch>& out) {
  const Face& f = scene.faces[std::size_t(face)];
  const glm::dvec3 vector_area = newell_vector(corners);
  if (glm::dot(vector_area, f.normal) < 0) std::reverse(corners.begin(), corners.end());
  Patch patch;
  patch.face = face;
  patch.area = glm::length(vector_area) / 2;
  if (patch.area == 0) return;
  // The area centroid, by a fan from the first corner.
  glm::dvec3 weighted(0);
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    const double a = glm::length(glm::cross(corners[k] - corners[0], corners[k + 1] - corners[0]));
    weighted += a * (corners[0] + corners[k] + corners[k + 1]) / 3.0;
  }
  patch.centre = weighted / (2 * patch.area);
  const Material& m = scene.material(f);
  patch.reflectance = m.color;
  patch.corners = corners;
  patch.normal = f.normal;
  patch.emit = m.emit;
  out.push_back(patch);
  std::reverse(patch.corners.begin(), patch.corners.end());
  patch.front = false;
  patch.normal = -f.normal;
  patch.emit = glm::dvec3(0);
  out.push_back(std::move(patch));
}

}  // namespace

double default_patch_size(const Scene& scene) {
  if (scene.points.empty()) return 1;
  glm::dvec3 lo = scene.points[0], hi = lo;
  for (const auto& p : scene.points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const double diagonal = glm::length(hi - lo);
  return diagonal > 0 ? diagonal / 10 : 1;
}

std::vector<Patch> mesh_patches(const Scene& scene, double size) {
  std::vector<Patch> out;
  std::vector<glm::dvec3> corners;
  for (std::size_t fi = 0; fi < scene.faces.size(); ++fi) {
    const Face& f = scene.faces[fi];
    corners.clear();
    for (std::uint32_t c = 0; c < f.corner_count; ++c) corners.push_back(scene.corner(f, c));
    if (corners.size() == 4 && convex_quad(corners, f.normal)) {
      const auto& p = corners;
      const int nu = pieces(std::max(glm::length(p[1] - p[0]), glm::length(p[2] - p[3])), size);
      const int nv = pieces(std::max(glm::length(p[3] - p[0]), glm::length(p[2] - p[1])), size);
      // Bilinear in the quadrilateral: its iso-lines are straight, so the cells are convex quadrilaterals.
      const auto at = [&](int i, int j) {
        const double u = double(i) / nu, v = double(j) / nv;
        return (1 - u) * (1 - v) * p[0] + u * (1 - v) * p[1] + u * v * p[2] + (1 - u) * v * p[3];
      };
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i)
          add_patches(scene, int(fi), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}, out);
      continue;
    }
    for (const auto& tri : triangulate_polygon(corners, f.normal)) {
      const glm::dvec3 a = corners[std::size_t(tri[0])], b = corners[std::size_t(tri[1])], c = corners[std::size_t(tri[2])];
      const int k = pieces(std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)}), size);
      const auto at = [&](int i, int j) { return a + (double(i) / k) * (b - a) + (double(j) / k) * (c - a); };
      for (int j = 0; j < k; ++j)
        for (int i = 0; i + j < k; ++i) {
          add_patches(scene, int(fi), {at(i, j), at(i + 1, j), at(i, j + 1)}, out);
          if (i + j + 2 <= k) add_patches(scene, int(fi), {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}, out);
        }
    }
  }
  return out;
}

double point_polygon_form_factor(const glm::dvec3& point, const glm::dvec3& normal,
                                 const std::vector<glm::dvec3>& polygon) {
  // Sutherland-Hodgman against the point's plane: only the front hemisphere sees.
  std::vector<glm::dvec3> front;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const glm::dvec3 &a = polygon[k], &b = polygon[(k + 1) % polygon.size()];
    const double da = glm::dot(normal, a - point), db = glm::dot(normal, b - point);
    if (da >= 0) front.push_back(a);
    if ((da > 0 && db < 0) || (da < 0 && db > 0)) front.push_back(a + (da / (da - db)) * (b - a));
  }
  double sum = 0;
  for (std::size_t k = 0; k < front.size(); ++k) {
    const glm::dvec3 u = front[k] - point, w = front[(k + 1) % front.size()] - point;
    const glm::dvec3 c = glm::cross(u, w);
    const double length = glm::length(c);
    if (length == 0) continue;  // an edge through the point, or a repeated vertex: no solid angle
    sum += std::atan2(length, glm::dot(u, w)) * glm::dot(normal, c) / length;
  }
  return std::fabs(sum) / (2 * kPi);
}

ProgressiveRadiosity::ProgressiveRadiosity(std::vector<Patch> patches, SegmentBlocked blocked, int threads)
    : patches_(std::move(patches)), blocked_(std::move(blocked)), threads_(threads > 0 ? threads : available_threads()) {
  radiosity_.reserve(patches_.size());
  for (const Patch& p : patches_) {
    radiosity_.push_back(p.emit);
    energy_.emitted += p.emit * p.area;
  }
  unshot_ = radiosity_;
  energy_.unshot = energy_.emitted;
}

std::vector<double> ProgressiveRadiosity::form_factors(std::size_t from, long long* rays) const {
  const Patch& shooter = patches_[from];
  std::vector<double> factors(patches_.size(), 0.0);
  std::atomic<long long> cast{0};
  parallel_for(patches_.size(), threads_, [&](std::size_t j) {
    const Patch& receiver = patches_[j];
    // Each side faces the other's centre, or there is no exchange (this also leaves out the shooter and its plane).
    if (glm::dot(shooter.normal, receiver.centre - shooter.centre) <= 0 ||
        glm::dot(receiver.normal, shooter.centre - receiver.centre) <= 0)
      return;
    ++cast;
    if (blocked_(shooter.centre, shooter.face, receiver.centre)) return;
    factors[j] = point_polygon_form_factor(shooter.centre, shooter.normal, receiver.corners);
  });
  if (rays) *rays += cast;
  return factors;
}

bool ProgressiveRadiosity::shoot() {
  std::size_t from = 0;
  double most = 0;
  for (std::size_t i = 0; i < patches_.size(); ++i)
    if (const double power = total(unshot_[i]) * patches_[i].area; power > most) most = power, from = i;
  if (most <= 0) return false;
  const glm::dvec3 power = unshot_[from] * patches_[from].area;
  unshot_[from] = glm::dvec3(0);
  const std::vector<double> factors = form_factors(from, &rays_);
  double sum = 0;
  for (const double f : factors) sum += f;
  const double scale = sum > 1 ? 1 / sum : 1;
  if (sum > 1) ++scaled_shootings_;
  for (std::size_t j = 0; j < factors.size(); ++j) {
    if (factors[j] == 0) continue;
    const glm::dvec3 received = power * (factors[j] * scale);
    const glm::dvec3 reflected = patches_[j].reflectance * received;
    radiosity_[j] += reflected / patches_[j].area;
    unshot_[j] += reflected / patches_[j].area;
    energy_.absorbed += received - reflected;
  }
  energy_.escaped += power * (1 - sum * scale);
  energy_.shot += power;
  energy_.unshot = glm::dvec3(0);
  for (std::size_t j = 0; j < patches_.size(); ++j) energy_.unshot += unshot_[j] * patches_[j].area;
  ++shootings_;
  return true;
}

}  // namespace faisceau
