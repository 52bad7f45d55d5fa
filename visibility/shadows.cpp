#include "visibility/shadows.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <glm/geometric.hpp>

#include "beams/beam.h"
#include "beams/camera_frame.h"
#include "gmap/point_key.h"
#include "gmap/polygon.h"

namespace faisceau {
namespace {

using Point3 = CGAL::Epick::Point_3;

int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return int(CGAL::orientation(Point3(a.x, a.y, a.z), Point3(b.x, b.y, b.z), Point3(c.x, c.y, c.z),
                               Point3(d.x, d.y, d.z)));
}

ExactPoint3 lerp3(const ExactPoint3& a, const ExactPoint3& b, const ExactFT& t) { return a + (b - a) * t; }

// Does the convex polygon `occluder` meet every open segment from the
// light to a corner of the piece (exactly: Epick predicates on the scene's
// doubles)? A fan triangle meets the open segment where the light and the
// corner lie strictly on both sides of its plane and the closed segment
// meets it; a corner on its plane (the occluder touching the piece there)
// is not hidden by it.
bool hides(const std::vector<Vec3>& occluder, const Vec3& light, const std::vector<Vec3>& piece) {
  using K = CGAL::Epick;
  const K::Point_3 l(light.x, light.y, light.z);
  auto point = [](const Vec3& v) { return K::Point_3(v.x, v.y, v.z); };
  for (const Vec3& corner : piece) {
    const K::Point_3 c = point(corner);
    const K::Segment_3 segment(l, c);
    bool met = false;
    for (std::size_t k = 1; k + 1 < occluder.size() && !met; ++k) {
      const K::Point_3 a = point(occluder[0]), b = point(occluder[k]), d = point(occluder[k + 1]);
      const CGAL::Orientation sl = CGAL::orientation(a, b, d, l), sc = CGAL::orientation(a, b, d, c);
      met = sl != CGAL::COPLANAR && sc != CGAL::COPLANAR && sl != sc && CGAL::do_intersect(segment, K::Triangle_3(a, b, d));
    }
    if (!met) return false;
  }
  return true;
}

}  // namespace

ShadowStats& ShadowStats::operator+=(const ShadowStats& o) {
  beams += o.beams;
  candidates += o.candidates;
  polygons += o.polygons;
  covered += o.covered;
  culled += o.culled;
  redundant += o.redundant;
  unions += o.unions;
  return *this;
}

bool convex(const std::vector<Vec3>& corners, const Vec3& normal) {
  const std::size_t n = corners.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 e1 = corners[(k + 1) % n] - corners[k], e2 = corners[(k + 2) % n] - corners[(k + 1) % n];
    if (glm::dot(glm::cross(e1, e2), normal) < 0) return false;
  }
  return true;
}

void ShadowPolygon::shadow(std::size_t k, const ExactPoint3& light, ExactVector3& n, ExactFT& d) const {
  const ShadowCorner& c = corners[k];
  const ExactVector3 x = c.point - CGAL::ORIGIN;
  if (c.on_plane) {
    n = exact(c.original) - CGAL::ORIGIN;
    d = 1;
    return;
  }
  // L + (X - L)·t with t = normal·(on_plane - L) / normal·(X - L):
  // n = L·(normal·(X - L)) + (X - L)·(normal·(on_plane - L)), d = normal·(X - L).
  const ExactVector3 l = light - CGAL::ORIGIN;
  d = normal * (c.point - light);
  n = l * d + (c.point - light) * (normal * (on_plane - light));
  if (d < 0) {
    n = -n;
    d = -d;
  }
}

ExactVector3 fan_normal(const Scene& scene, const Face& face) {
  ExactVector3 sum(0, 0, 0);
  const ExactPoint3 o = exact(scene.corner(face, 0));
  for (std::uint32_t k = 1; k + 1 < face.corner_count; ++k)
    sum = sum + CGAL::cross_product(exact(scene.corner(face, k)) - o, exact(scene.corner(face, k + 1)) - o);
  return sum;
}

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

int side_of(const Scene& scene, const Face& face, const Vec3& point) {
  if (face.corner_count == 3)
    return orientation(scene.corner(face, 0), scene.corner(face, 1), scene.corner(face, 2), point);
  return plane_side(scene, face, exact(point));
}

int plane_side_toward(const Scene& scene, const Face& face, const ExactVector3& toward) {
  return int(CGAL::sign(fan_normal(scene, face) * toward));
}

FaceShadow shadow_of(const SceneGrid& grid, int face_index, const Vec3& light, ShadowStats& stats,
                     const std::function<bool(int)>& redundant, EdgeCuts& edge_cuts) {
  const Scene& scene = grid.scene();
  const Face& face = scene.faces[std::size_t(face_index)];
  const ExactPoint3 apex = exact(light);
  FaceShadow out;
  const auto pieces = convex_pieces(scene, face);
  std::size_t covered = 0;
  for (const auto& piece : pieces) {
    std::vector<ShadowPolygon> cast;
    const Beam beam(Apex::at(light), piece);
    if (beam.degenerate()) continue;
    ++stats.beams;
    // The planes that cut an occluder: the piece's (keep the light's side)
    // and one through the light per edge (keep the inside). On scene points
    // their signs are Epick orientations (exact, filtered doubles); on
    // constructed points, Epeck values.
    const std::size_t n = piece.size();
    struct Cut {
      Vec3 a, b, c;  // value(x) = sign · orientation(a, b, c, x)
      int sign;
      ExactVector3 normal;
      ExactPoint3 at;
    };
    std::vector<Cut> cuts;
    auto make_cut = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& inside) {
      Cut cut{a, b, c, orientation(a, b, c, inside), {}, exact(a)};
      cut.normal = CGAL::cross_product(exact(b) - exact(a), exact(c) - exact(a));
      cuts.push_back(cut);
    };
    make_cut(piece[0], piece[1], piece[2], light);
    for (std::size_t k = 0; k < n; ++k) make_cut(light, piece[k], piece[(k + 1) % n], piece[(k + 2) % n]);
    if (cuts.front().sign == 0) continue;
    std::uint32_t corners_on_plane = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (k < 3 || orientation(piece[0], piece[1], piece[2], piece[k]) == 0) corners_on_plane |= 1u << k;
    const ExactVector3 normal = cuts.front().normal;
    const ExactPoint3 on_plane = exact(piece[0]);
    // One exact object per point, whichever occluders share it (a scene
    // point, or where one cut meets an edge two occluders share), so that
    // the shadows of neighbouring occluders meet at the very same points
    // and nothing downstream compares two copies of one value exactly.
    std::unordered_map<PointKey, ExactPoint3, PointKeyHash> scene_points;
    auto point_of = [&](const Vec3& v) -> const ExactPoint3& {
      auto it = scene_points.find(PointKey(v));
      if (it == scene_points.end()) it = scene_points.emplace(PointKey(v), exact(v)).first;
      return it->second;
    };
    // A cut point: where cut c meets the edge a-b of a clipped occluder.
    // On c, and on every plane both ends are on. Where an occluder's own
    // edge meets a side plane, the neighbouring receiver across that edge
    // makes the same point: it is shared through `edge_cuts`.
    // (By identities of points the cut keeps alive: a point that died could
    // pass its identity to another.)
    struct Cut3 {
      ExactPoint3 a, b, point;
    };
    std::map<std::tuple<std::size_t, std::ptrdiff_t, std::ptrdiff_t>, Cut3> cut_points;
    auto cut_corner = [&](std::size_t c, const ShadowCorner& a, const ShadowCorner& b) {
      ShadowCorner x;
      x.planes = (a.planes & b.planes) | (1u << c);
      const Cut& cut = cuts[c];
      auto make = [&] {
        const ExactFT va = cut.normal * (a.point - cut.at), vb = cut.normal * (b.point - cut.at);
        return lerp3(a.point, b.point, va / (va - vb));
      };
      if (c > 0 && a.scene_point && b.scene_point) {
        x.point = edge_cuts.get(piece[c - 1], piece[c % n], a.original, b.original, make);
        return x;
      }
      const std::ptrdiff_t ia = a.point.rep().id(), ib = b.point.rep().id();
      const auto key = std::make_tuple(c, std::min(ia, ib), std::max(ia, ib));
      auto it = cut_points.find(key);
      if (it == cut_points.end()) it = cut_points.emplace(key, Cut3{a.point, b.point, make()}).first;
      x.point = it->second.point;
      return x;
    };
    bool hidden = false;
    for (const std::uint32_t g : grid.faces_in_beam(ConvexBeam::from_apex(light, piece, BeamExtent::front))) {
      if (int(g) == face_index) continue;
      if (redundant(int(g))) {
        ++stats.redundant;
        continue;
      }
      // A concave occluder blocks as its convex pieces do: the cuts below
      // and the test that one occluder hides the whole piece hold for
      // convex polygons only.
      for (const auto& corners : convex_pieces(scene, scene.faces[g])) {
        // An occluder whose plane holds the light is seen edge-on from it:
        // the open segments from the light meet it nowhere (and its corners
        // would project from the light itself).
        if (orientation(corners[0], corners[1], corners[2], light) == 0) continue;
        ++stats.candidates;
        const BeamClass c = beam.classify(corners.data(), std::uint32_t(corners.size()));
        // Only what lies strictly between the light and the piece's plane blocks.
        if (c.beam == BeamSide::outside || c.depth == DepthSide::back || c.depth == DepthSide::on) continue;
        // One convex polygon met by the segments to every corner hides the
        // whole (convex) piece.
        if (c.depth == DepthSide::front && hides(corners, light, piece)) {
          hidden = true;
          break;
        }
        std::vector<ShadowCorner> poly;
        for (const auto& v : corners) poly.push_back({point_of(v), true, v});
        for (auto& x : poly)
          for (std::size_t c = 0; c < cuts.size(); ++c)
            if (orientation(cuts[c].a, cuts[c].b, cuts[c].c, x.original) == 0) x.planes |= 1u << c;
        for (const Cut& cut : cuts) {
          auto value_sign = [&](const ShadowCorner& x) {
            return x.scene_point ? cut.sign * orientation(cut.a, cut.b, cut.c, x.original)
                                 : cut.sign * int(CGAL::sign(cut.normal * (x.point - cut.at)));
          };
          std::vector<ShadowCorner> kept;
          const std::size_t m = poly.size();
          std::vector<int> signs(m);
          for (std::size_t k = 0; k < m; ++k) signs[k] = value_sign(poly[k]);
          for (std::size_t k = 0; k < m; ++k) {
            const std::size_t j = (k + 1) % m;
            if (signs[k] >= 0) kept.push_back(poly[k]);
            if (signs[k] * signs[j] < 0) {
              kept.push_back(cut_corner(std::size_t(&cut - cuts.data()), poly[k], poly[j]));
            }
          }
          poly = std::move(kept);
          if (poly.size() < 3) break;
        }
        if (poly.size() < 3) continue;
        // A face through the light blocks none of the open segments.
        bool through_light = false;
        for (const auto& x : poly) through_light |= x.scene_point && x.original == light;
        if (through_light) continue;
        // A scene point already on the piece's plane is its own shadow; so
        // is the piece's corner k for a point on the side planes of its
        // edges k - 1 and k (on the line from the light through it).
        ShadowPolygon shadow{std::move(poly), normal, on_plane, piece, corners_on_plane};
        for (auto& x : shadow.corners) {
          x.on_plane = x.scene_point && (x.planes & 1u);
          for (std::size_t k = 0; k < n && !x.on_plane; ++k) {
            const std::uint32_t both = (1u << (1 + (k + n - 1) % n)) | (1u << (1 + k));
            if ((x.planes & both) == both && (corners_on_plane & (1u << k))) {
              x.on_plane = true;
              x.original = piece[k];
            }
          }
        }
        cast.push_back(std::move(shadow));
      }
      if (hidden) break;
    }
    if (hidden) {
      // The whole piece is in shadow: where the face has other pieces (a
      // concave face), the piece itself is this one's shadow polygon.
      cast.clear();
      ShadowPolygon whole{{}, normal, on_plane, piece, corners_on_plane};
      for (const Vec3& v : piece) {
        ShadowCorner c{point_of(v), true, v};
        c.on_plane = true;
        c.planes = 1;
        whole.corners.push_back(c);
      }
      cast.push_back(std::move(whole));
      ++covered;
      ++stats.covered;
    }
    stats.polygons += cast.size();
    for (auto& p : cast) out.polygons.push_back(std::move(p));
  }
  out.covered = covered == pieces.size();
  if (out.covered) out.polygons.clear();
  return out;
}

}  // namespace faisceau
