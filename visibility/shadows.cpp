#include "visibility/shadows.h"

#include <algorithm>

#include <glm/geometric.hpp>

#include "beams/beam.h"
#include "beams/camera_frame.h"
#include "gmap/polygon.h"

namespace faisceau {
namespace {

using Polygon3 = std::vector<ExactPoint3>;

ExactPoint3 lerp3(const ExactPoint3& a, const ExactPoint3& b, const ExactFT& t) { return a + (b - a) * t; }

ExactVector3 fan_normal(const Scene& scene, const Face& face) {
  ExactVector3 sum(0, 0, 0);
  const ExactPoint3 o = exact(scene.corner(face, 0));
  for (std::uint32_t k = 1; k + 1 < face.corner_count; ++k)
    sum = sum + CGAL::cross_product(exact(scene.corner(face, k)) - o, exact(scene.corner(face, k + 1)) - o);
  return sum;
}

bool convex(const std::vector<Vec3>& corners, const Vec3& normal) {
  const std::size_t n = corners.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 e1 = corners[(k + 1) % n] - corners[k], e2 = corners[(k + 2) % n] - corners[(k + 1) % n];
    if (glm::dot(glm::cross(e1, e2), normal) < 0) return false;
  }
  return true;
}

}  // namespace

std::vector<std::vector<Vec3>> convex_pieces(const Scene& scene, const Face& face) {
  std::vector<Vec3> corners;
  for (std::uint32_t k = 0; k < face.corner_count; ++k) corners.push_back(scene.corner(face, k));
  if (convex(corners, face.normal)) return {corners};
  std::vector<std::vector<Vec3>> out;
  for (const auto& tri : triangulate_polygon(corners, face.normal))
    out.push_back({corners[tri[0]], corners[tri[1]], corners[tri[2]]});
  return out;
}

int plane_side(const Scene& scene, const Face& face, const ExactPoint3& point) {
  return int(CGAL::sign(fan_normal(scene, face) * (point - exact(scene.corner(face, 0)))));
}

int plane_side_toward(const Scene& scene, const Face& face, const ExactVector3& toward) {
  return int(CGAL::sign(fan_normal(scene, face) * toward));
}

std::vector<Polygon3> shadow_polygons(const Scene& scene, int face_index, const Vec3& light, ShadowStats& stats) {
  const Face& face = scene.faces[std::size_t(face_index)];
  const ExactPoint3 apex = exact(light);
  std::vector<Polygon3> out;
  for (const auto& piece : convex_pieces(scene, face)) {
    const Beam beam(Apex::at(light), piece);
    if (beam.degenerate()) continue;
    ++stats.beams;
    // The beam's bounding box: that of the light and the piece (doubles, exact).
    Vec3 lo = light, hi = light;
    for (const auto& c : piece) lo = glm::min(lo, c), hi = glm::max(hi, c);
    // Exact planes: the piece's, and one through the light per edge, each
    // as a value >= 0 on the beam's side.
    std::vector<ExactPoint3> p3;
    for (const auto& c : piece) p3.push_back(exact(c));
    const std::size_t n = p3.size();
    const ExactVector3 normal = CGAL::cross_product(p3[1] - p3[0], p3[2] - p3[0]);
    const ExactFT light_side = normal * (apex - p3[0]);
    struct Side {
      ExactVector3 n;
      ExactPoint3 at;
    };
    std::vector<Side> sides;
    for (std::size_t k = 0; k < n; ++k) {
      ExactVector3 sn = CGAL::cross_product(p3[k] - apex, p3[(k + 1) % n] - apex);
      // Inside: the side of the piece's other corners (convex, so any one).
      if (sn * (p3[(k + 2) % n] - apex) < 0) sn = -sn;
      sides.push_back({sn, apex});
    }
    for (std::size_t g = 0; g < scene.faces.size(); ++g) {
      if (int(g) == face_index) continue;
      const Face& other = scene.faces[g];
      std::vector<Vec3> corners;
      Vec3 glo(INFINITY), ghi(-INFINITY);
      for (std::uint32_t k = 0; k < other.corner_count; ++k) {
        corners.push_back(scene.corner(other, k));
        glo = glm::min(glo, corners.back());
        ghi = glm::max(ghi, corners.back());
      }
      if (glo.x > hi.x || glo.y > hi.y || glo.z > hi.z || ghi.x < lo.x || ghi.y < lo.y || ghi.z < lo.z) continue;
      ++stats.candidates;
      const BeamClass c = beam.classify(corners.data(), std::uint32_t(corners.size()));
      // Only what lies strictly between the light and the piece's plane blocks.
      if (c.beam == BeamSide::outside || c.depth == DepthSide::back || c.depth == DepthSide::on) continue;
      Polygon3 poly;
      for (const auto& v : corners) poly.push_back(exact(v));
      poly = clip_polygon(poly, [&](const ExactPoint3& x) { return (normal * (x - p3[0])) * CGAL::sign(light_side); },
                          lerp3);
      for (const Side& s : sides) {
        if (poly.size() < 3) break;
        poly = clip_polygon(poly, [&](const ExactPoint3& x) { return s.n * (x - s.at); }, lerp3);
      }
      if (poly.size() < 3) continue;
      // A face through the light blocks none of the open segments.
      if (std::find(poly.begin(), poly.end(), apex) != poly.end()) continue;
      // Central projection from the light onto the piece's plane.
      Polygon3 shadow;
      for (const auto& x : poly) {
        const ExactFT t = (normal * (p3[0] - apex)) / (normal * (x - apex));
        const ExactPoint3 q = apex + (x - apex) * t;
        if (shadow.empty() || (shadow.back() != q && shadow.front() != q)) shadow.push_back(q);
      }
      if (shadow.size() < 3) continue;
      ++stats.polygons;
      out.push_back(std::move(shadow));
    }
  }
  return out;
}

}  // namespace faisceau
