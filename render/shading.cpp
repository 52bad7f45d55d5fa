#include "render/shading.h"

#include <cmath>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace faisceau {
namespace {

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

}  // namespace

glm::dvec2 shading_point(const Region& region) {
  std::vector<glm::dvec2> ring = region.rings.front();
  glm::dvec2 best = ring.front();
  double best_area = -1;
  // Ear clipping of the (positive) outer ring; keep the largest ear.
  while (ring.size() >= 3) {
    const std::size_t n = ring.size();
    std::size_t ear = 0;
    bool found = false;
    for (std::size_t i = 0; i < n && !found; ++i) {
      const auto& a = ring[(i + n - 1) % n];
      const auto& b = ring[i];
      const auto& c = ring[(i + 1) % n];
      if (cross(a, b, c) <= 0) continue;
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j) {
        const auto& p = ring[j];
        if (j == i || j == (i + 1) % n || j == (i + n - 1) % n) continue;
        empty = !(cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0);
      }
      if (empty) ear = i, found = true;
    }
    const auto& a = ring[(ear + n - 1) % n];
    const auto& b = ring[ear];
    const auto& c = ring[(ear + 1) % n];
    const double area = 0.5 * cross(a, b, c);
    if (area > best_area) {
      best_area = area;
      best = (a + b + c) / 3.0;
    }
    ring.erase(ring.begin() + long(ear));
  }
  return best;
}

std::vector<glm::dvec3> region_colors(const MapData& map, const Scene* scene, ShadingMode mode,
                                      const WarningSink& warn) {
  std::vector<glm::dvec3> out;
  if (mode == ShadingMode::flat || scene == nullptr) {
    for (const auto& r : map.regions) out.push_back(r.color);
    return out;
  }
  std::unordered_map<int, const Face*> by_source;
  for (const auto& f : scene->faces) by_source.emplace(f.source, &f);
  const Camera& cam = scene->camera;
  const Vec3 f = glm::normalize(cam.look_at - cam.eye);
  const Vec3 r = glm::normalize(glm::cross(f, cam.up));
  const Vec3 u = glm::cross(r, f);
  const double t = cam.orthographic ? cam.view_height / 2 : std::tan(cam.fov_y_deg * M_PI / 360.0);
  const double a = double(map.width) / map.height;
  bool warned = false;
  for (const auto& region : map.regions) {
    if (region.path.empty()) {
      out.push_back(region.color);
      continue;
    }
    const PathElement& first = region.path.front();
    const auto it = by_source.find(first.face);
    if (it == by_source.end()) {
      out.push_back(region.color);
      continue;
    }
    const Face& face = *it->second;
    const glm::dvec2 s = shading_point(region);
    const double sx = (2 * s.x / map.width - 1) * t * a, sy = (1 - 2 * s.y / map.height) * t;
    const Vec3 origin = cam.orthographic ? cam.eye + sx * r + sy * u : cam.eye;
    const Vec3 dir = cam.orthographic ? f : f + sx * r + sy * u;
    const Vec3 n0 = face.normal;
    const double along = glm::dot(n0, dir);
    const Vec3 point = along != 0 ? origin + dir * ((face.offset - glm::dot(n0, origin)) / along) : origin;
    const Vec3 n = along > 0 ? -n0 : n0;  // toward the eye
    if (!first.lit && !scene->lights.empty() && !warned && warn) {
      warn("--shading", "the map has no shadows yet: lights are treated as unoccluded");
      warned = true;
    }
    glm::dvec3 light(kAmbient);
    for (std::size_t l = 0; l < scene->lights.size(); ++l) {
      const PointLight& pl = scene->lights[l];
      const double visible = first.lit && l < first.lit->size() ? (*first.lit)[l] : 1.0;
      const Vec3 to = pl.position - point;
      const double len = glm::length(to);
      if (len == 0) continue;
      light += visible * pl.intensity * pl.color * std::max(0.0, glm::dot(n, to / len));
    }
    out.push_back(region.color * light);
  }
  return out;
}

}  // namespace faisceau
