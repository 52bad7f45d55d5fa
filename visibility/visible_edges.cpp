#include "visibility/visible_edges.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "gmap/image_map.h"

namespace faisceau {
namespace {

// Distance from p to segment ab, in pixels.
double distance(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// The projected edges of one scene face, and for faces with many corners a
// grid of them (about one edge a cell), so that finding the edge under a
// point costs the same whatever the face's size: a 10^4-gon's outline has
// 10^4 image edges to label.
class FaceEdges {
 public:
  FaceEdges(const Scene& scene, const CameraFrame& camera, int f) {
    const Face& face = scene.faces[f];
    const std::uint32_t n = face.corner_count;
    std::vector<glm::dvec2> at(n);
    std::vector<bool> seen(n);
    for (std::uint32_t k = 0; k < n; ++k) seen[k] = camera.project_approx(scene.corner(face, k), at[k].x, at[k].y);
    for (std::uint32_t k = 0; k < n; ++k)
      if (seen[k] && seen[(k + 1) % n]) edges_.push_back({k, at[k], at[(k + 1) % n]});
    if (edges_.size() <= kLinear) return;
    lo_ = hi_ = edges_[0].a;
    for (const Edge& e : edges_) lo_ = glm::min(glm::min(lo_, e.a), e.b), hi_ = glm::max(glm::max(hi_, e.a), e.b);
    side_ = int(std::ceil(std::sqrt(double(edges_.size()))));
    cells_.resize(std::size_t(side_) * std::size_t(side_));
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      const Edge& e = edges_[i];
      const auto [x0, y0] = cell(glm::min(e.a, e.b) - kNear);
      const auto [x1, y1] = cell(glm::max(e.a, e.b) + kNear);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) cells_[std::size_t(y) * std::size_t(side_) + std::size_t(x)].push_back(i);
    }
  }

  // The first edge (in corner order) within 1e-6 px of p, or -1.
  int under(const glm::dvec2& p) const {
    if (cells_.empty()) {
      for (const Edge& e : edges_)
        if (distance(p, e.a, e.b) < kNear) return int(e.corner);
      return -1;
    }
    if (p.x < lo_.x - kNear || p.y < lo_.y - kNear || p.x > hi_.x + kNear || p.y > hi_.y + kNear) return -1;
    const auto [x, y] = cell(p);
    int best = -1;
    for (const std::size_t i : cells_[std::size_t(y) * std::size_t(side_) + std::size_t(x)]) {
      const Edge& e = edges_[i];
      if ((best < 0 || int(e.corner) < best) && distance(p, e.a, e.b) < kNear) best = int(e.corner);
    }
    return best;
  }

 private:
  static constexpr std::size_t kLinear = 32;
  static constexpr double kNear = 1e-6;
  struct Edge {
    std::uint32_t corner;
    glm::dvec2 a, b;
  };
  std::pair<int, int> cell(const glm::dvec2& p) const {
    const auto index = [&](double v, double lo, double hi) {
      const double t = hi > lo ? (v - lo) / (hi - lo) * side_ : 0;
      return int(std::clamp(t, 0.0, double(side_ - 1)));
    };
    return {index(p.x, lo_.x, hi_.x), index(p.y, lo_.y, hi_.y)};
  }
  std::vector<Edge> edges_;
  glm::dvec2 lo_{0, 0}, hi_{0, 0};
  int side_ = 0;
  std::vector<std::vector<std::size_t>> cells_;
};

// The scene faces made from face f's source polygon, [first, last): a
// non-planar polygon's pieces, consecutive in Scene::faces. A region shows
// a source polygon, and which of its pieces' labels it kept depends on the
// order things were painted and merged in: its edges may be any piece's.
std::pair<int, int> pieces_of(const Scene& scene, int f) {
  int first = f, last = f + 1;
  while (first > 0 && scene.faces[first - 1].source == scene.faces[f].source) --first;
  while (last < int(scene.faces.size()) && scene.faces[last].source == scene.faces[f].source) ++last;
  return {first, last};
}

// The angle in degrees between the normals of face f and of the face
// `across` its edge k, the latter's flipped where the two run along the
// edge the same way (a mesh not consistently oriented).
double normal_angle(const SceneMap& map, int f, std::uint32_t k, int across) {
  const Scene& scene = map.scene();
  const glm::dvec3 n = scene.faces[f].normal;
  const glm::dvec3 m = map.orientations_agree(f, k) ? scene.faces[across].normal : -scene.faces[across].normal;
  return std::atan2(glm::length(glm::cross(n, m)), glm::dot(n, m)) * (180 / M_PI);
}

// Does the image edge lie on the projection of the line where the planes
// of faces f and g meet? Then at each of its points the sight line meets
// that line, on both faces: they meet there (cross or touch). Within 1e-3
// px: a face planar only within the loader's tolerance (1e-7 of its size)
// is a little off its Newell plane.
bool on_meeting_line(const Scene& scene, const CameraFrame& camera, int f, int g, const LabelledEdge& e) {
  const Face &a = scene.faces[f], &b = scene.faces[g];
  const glm::dvec3 u = glm::cross(a.normal, b.normal);
  const double uu = glm::dot(u, u);
  if (!(uu > 1e-24)) return false;  // parallel planes: no line
  const glm::dvec3 on_line = (a.offset * glm::cross(b.normal, u) + b.offset * glm::cross(u, a.normal)) / uu;
  // Two points of the line by face f, as far apart as its first two corners.
  const glm::dvec3 corner = scene.corner(a, 0);
  const glm::dvec3 p = on_line + glm::dot(corner - on_line, u) / uu * u;
  const glm::dvec3 q = p + glm::length(scene.corner(a, 1) - corner) / std::sqrt(uu) * u;
  glm::dvec2 pp, qq;
  if (!camera.project_approx(p, pp.x, pp.y) || !camera.project_approx(q, qq.x, qq.y) || pp == qq)
    return true;  // the line is seen end on or behind the eye there: keep the crossing's word
  const glm::dvec2 d = qq - pp;
  const auto off = [&](const glm::dvec2& x) {
    const glm::dvec2 w = x - pp;
    return std::abs(d.x * w.y - d.y * w.x) / glm::length(d);
  };
  return off(e.a) < 1e-3 && off(e.b) < 1e-3;
}

}  // namespace

std::vector<std::optional<EdgeKind>> edge_kinds(const SceneMap& map, const CameraFrame& camera,
                                                const std::vector<LabelledEdge>& edges, double crease_angle) {
  const Scene& scene = map.scene();
  std::unordered_map<int, FaceEdges> projected;  // by scene face, made when first asked
  const auto edge_under = [&](int f, const glm::dvec2& p) {
    auto it = projected.find(f);
    if (it == projected.end()) it = projected.emplace(f, FaceEdges(scene, camera, f)).first;
    return it->second.under(p);
  };
  std::vector<std::optional<EdgeKind>> kinds;
  for (const LabelledEdge& e : edges) {
    if (e.left == ImageMap::kOutside || e.right == ImageMap::kOutside) {
      kinds.push_back(EdgeKind::screen);
      continue;
    }
    // Along a 3D edge of either face: shared by the two faces (crease, or
    // smooth below the crease angle), or of no other face (boundary).
    const glm::dvec2 mid = 0.5 * (e.a + e.b);
    bool crease = false, smooth = false, border = false;
    for (const int f : {e.left, e.right}) {
      if (f < 0) continue;
      const int other = f == e.left ? e.right : e.left;
      const auto [first, last] = pieces_of(scene, f);
      for (int g = first; g < last; ++g) {
        const int k = edge_under(g, mid);
        if (k < 0) continue;
        const int across = map.neighbour(g, std::uint32_t(k));
        if (across >= 0 && other >= 0 && scene.faces[across].source == scene.faces[other].source)
          (normal_angle(map, g, std::uint32_t(k), across) < crease_angle ? smooth : crease) = true;
        else if (across < 0) border = true;
      }
    }
    if (smooth && !crease) kinds.push_back(std::nullopt);
    else if (crease) kinds.push_back(EdgeKind::crease);
    else if (border) kinds.push_back(EdgeKind::boundary);
    else if (e.left >= 0 && e.right >= 0 && scene.faces[e.left].source != scene.faces[e.right].source &&
             on_meeting_line(scene, camera, e.left, e.right, e))
      kinds.push_back(EdgeKind::intersection);
    else kinds.push_back(EdgeKind::silhouette);
  }
  return kinds;
}

}  // namespace faisceau
