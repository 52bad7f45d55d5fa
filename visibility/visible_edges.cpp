#include "visibility/visible_edges.h"

#include <cmath>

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

// The edge of scene face f under screen point p, or -1.
int edge_under(const Scene& scene, const CameraFrame& camera, int f, const glm::dvec2& p) {
  const Face& face = scene.faces[f];
  for (std::uint32_t k = 0; k < face.corner_count; ++k) {
    double ax, ay, bx, by;
    if (!camera.project_approx(scene.corner(face, k), ax, ay) ||
        !camera.project_approx(scene.corner(face, (k + 1) % face.corner_count), bx, by))
      continue;
    if (distance(p, {ax, ay}, {bx, by}) < 1e-6) return int(k);
  }
  return -1;
}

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

}  // namespace

std::vector<EdgeKind> edge_kinds(const SceneMap& map, const CameraFrame& camera,
                                 const std::vector<LabelledEdge>& edges,
                                 const std::set<std::pair<int, int>>& crossings) {
  const Scene& scene = map.scene();
  // Crossings by source polygon: a region shows a source polygon, whichever
  // of its pieces' labels it kept.
  std::set<std::pair<int, int>> crossed;
  for (const auto& [a, b] : crossings)
    if (a >= 0 && b >= 0 && a < int(scene.faces.size()) && b < int(scene.faces.size())) {
      const int sa = scene.faces[a].source, sb = scene.faces[b].source;
      crossed.insert({std::min(sa, sb), std::max(sa, sb)});
    }
  std::vector<EdgeKind> kinds;
  for (const LabelledEdge& e : edges) {
    if (e.left == ImageMap::kOutside || e.right == ImageMap::kOutside) {
      kinds.push_back(EdgeKind::screen);
      continue;
    }
    // Along a 3D edge of either face: shared by the two faces (crease), or
    // of no other face (boundary).
    const glm::dvec2 mid = 0.5 * (e.a + e.b);
    bool crease = false, border = false;
    for (const int f : {e.left, e.right}) {
      if (f < 0) continue;
      const int other = f == e.left ? e.right : e.left;
      const auto [first, last] = pieces_of(scene, f);
      for (int g = first; g < last; ++g) {
        const int k = edge_under(scene, camera, g, mid);
        if (k < 0) continue;
        const int across = map.neighbour(g, std::uint32_t(k));
        if (across >= 0 && other >= 0 && scene.faces[across].source == scene.faces[other].source) crease = true;
        else if (across < 0) border = true;
      }
    }
    const bool intersection =
        e.left >= 0 && e.right >= 0 &&
        crossed.count({std::min(scene.faces[e.left].source, scene.faces[e.right].source),
                       std::max(scene.faces[e.left].source, scene.faces[e.right].source)});
    kinds.push_back(crease         ? EdgeKind::crease
                    : intersection ? EdgeKind::intersection
                    : border       ? EdgeKind::boundary
                                   : EdgeKind::silhouette);
  }
  return kinds;
}

}  // namespace faisceau
