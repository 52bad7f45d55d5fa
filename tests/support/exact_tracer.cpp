#include "support/exact_tracer.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace faisceau::reference {
namespace {

using K = CGAL::Epeck;
using P3 = K::Point_3;
using V3 = K::Vector_3;
using FT = K::FT;

P3 ex(const Vec3& p) { return P3(p.x, p.y, p.z); }
V3 exv(const Vec3& v) { return V3(v.x, v.y, v.z); }

bool inside_ring(const Ring& ring, const glm::dvec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    if ((ring[i].y > p.y) != (ring[j].y > p.y) &&
        p.x < (ring[j].x - ring[i].x) * (p.y - ring[i].y) / (ring[j].y - ring[i].y) + ring[i].x)
      in = !in;
  return in;
}

double distance_to_rings(const Region& r, const glm::dvec2& p) {
  double best = INFINITY;
  for (const Ring& ring : r.rings)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const glm::dvec2 a = ring[k], b = ring[(k + 1) % ring.size()], ab = b - a;
      const double len2 = ab.x * ab.x + ab.y * ab.y;
      const double t = len2 > 0 ? std::clamp(((p - a).x * ab.x + (p - a).y * ab.y) / len2, 0.0, 1.0) : 0;
      const glm::dvec2 q = a + t * ab;
      best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
    }
  return best;
}

}  // namespace

bool TracedFace::holds(const P3& p) const {
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  auto c = [](const P3& q, int k) { return k == 0 ? q.x() : k == 1 ? q.y() : q.z(); };
  const FT pu = c(p, u), pv = c(p, v);
  bool inside = false;
  for (std::size_t i = 0, j = corners.size() - 1; i < corners.size(); j = i++) {
    const FT au = c(corners[j], u), av = c(corners[j], v), bu = c(corners[i], u), bv = c(corners[i], v);
    const FT cross = (bu - au) * (pv - av) - (bv - av) * (pu - au);
    // On the edge: collinear and between its ends.
    if (CGAL::is_zero(cross) && CGAL::min(au, bu) <= pu && pu <= CGAL::max(au, bu) && CGAL::min(av, bv) <= pv &&
        pv <= CGAL::max(av, bv))
      return true;
    if ((av > pv) != (bv > pv)) {
      // The edge crosses the line v = pv to the right of p?
      const bool up = bv > av;
      if (up ? cross > 0 : cross < 0) inside = !inside;
    }
  }
  return inside;
}

ExactTracer::ExactTracer(const Scene& scene, int width, int height)
    : scene_(scene), frame_(contract_frame(scene.camera, width, height)), grid_(scene) {
  for (const Face& f : scene.faces) {
    TracedFace t;
    t.source = f.source;
    for (std::uint32_t k = 0; k < f.corner_count; ++k) t.corners.push_back(ex(scene.corner(f, k)));
    std::size_t b = 1, d = 2;
    FT best = -1;
    for (std::size_t i = 1; i + 1 < t.corners.size(); ++i)
      for (std::size_t j = i + 1; j < t.corners.size(); ++j) {
        const V3 n = CGAL::cross_product(t.corners[i] - t.corners[0], t.corners[j] - t.corners[0]);
        if (n * n > best) best = n * n, b = i, d = j;
      }
    t.at = t.corners[0];
    t.normal = CGAL::cross_product(t.corners[b] - t.corners[0], t.corners[d] - t.corners[0]);
    const FT ax = CGAL::abs(t.normal.x()), ay = CGAL::abs(t.normal.y()), az = CGAL::abs(t.normal.z());
    t.drop = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
    t.culled = scene.objects[f.object].backfaces == Backfaces::culled;
    t.fan = V3(0, 0, 0);
    for (std::size_t k = 1; k + 1 < t.corners.size(); ++k)
      t.fan = t.fan + CGAL::cross_product(t.corners[k] - t.corners[0], t.corners[k + 1] - t.corners[0]);
    faces_.push_back(std::move(t));
    GridBox bounds{scene.corner(f, 0), scene.corner(f, 0)};
    for (std::uint32_t k = 0; k < f.corner_count; ++k)
      bounds.lo = glm::min(bounds.lo, scene.corner(f, k)), bounds.hi = glm::max(bounds.hi, scene.corner(f, k));
    boxes_.push_back(bounds);
    for (int k = 0; k < 3; ++k) magnitude_ = std::max({magnitude_, std::abs(bounds.lo[k]), std::abs(bounds.hi[k])});
  }
  const GridBox box = grid_.bounds();
  far_ = 4 * (glm::length(box.hi - box.lo) + glm::length(frame_.eye - box.lo)) + 1;
  magnitude_ = std::max(magnitude_, far_);
}

std::vector<ExactTracer::Element> ExactTracer::trace(double x, double y, std::size_t elements) const {
  const FT a = FT(frame_.width) / FT(frame_.height);
  const FT sx = (FT(2) * FT(x) / FT(frame_.width) - 1) * FT(frame_.t) * a;
  const FT sy = (1 - FT(2) * FT(y) / FT(frame_.height)) * FT(frame_.t);
  P3 origin = ex(frame_.eye);
  V3 dir = exv(frame_.f) + exv(frame_.r) * sx + exv(frame_.u) * sy;
  if (frame_.orthographic) {
    origin = origin + exv(frame_.r) * sx + exv(frame_.u) * sy;
    dir = exv(frame_.f);
  }
  std::vector<Element> out;
  bool primary = true;
  while (out.size() < elements) {
    const std::optional<Hit> hit = nearest(origin, dir, primary);
    if (!hit) break;
    Element e{hit->source, {}};
    for (const PointLight& light : scene_.lights) e.lit.push_back(lit(*hit, dir, light.position) ? 1.0 : 0.0);
    out.push_back(e);
    const Material& m = material(hit->source);
    if (m.reflect <= 0) break;
    const V3 n = hit->normal;
    dir = dir - n * (FT(2) * (dir * n) / (n * n));
    origin = hit->point;
    primary = false;
  }
  return out;
}

const Material& ExactTracer::material(int source) const {
  for (const Face& f : scene_.faces)
    if (f.source == source) return scene_.material(f);
  return scene_.materials.front();
}

// Candidates for what the segment from `from` (exact) to `to` meets. In a
// small scene, every face whose bounding box the segment meets, widened by
// a margin that covers the rounding of `from` to doubles and that of the
// test itself (separating axes, in doubles): no face that meets the exact
// segment is left out. In a larger one, the faces the scene grid
// (beams/scene_grid.h, itself tested against brute force) finds along the
// rounded segment, with no margin: a face missed through that rounding (a
// hit point an ulp away at 2^30, next to a face that meets the exact
// segment) shows as a mismatch, never hides one. The stability suite's
// near-degenerate scenes, all small, meet that rounding.
std::vector<const TracedFace*> ExactTracer::along(const P3& from, const Vec3& to) const {
  std::vector<const TracedFace*> out;
  const Vec3 p(CGAL::to_double(from.x()), CGAL::to_double(from.y()), CGAL::to_double(from.z()));
  if (faces_.size() > kEveryFace) {
    for (const std::uint32_t f : grid_.faces_in_segment(p, to)) out.push_back(&faces_[f]);
    return out;
  }
  // Margin: the start's enclosing interval, and 2^-46 of the largest
  // magnitude involved (64 ulps: the rounding of the test below).
  double width = 0, magnitude = magnitude_;
  for (const auto& c : {from.x(), from.y(), from.z()}) {
    const std::pair<double, double> i = CGAL::to_interval(c);
    width = std::max(width, i.second - i.first);
  }
  for (int k = 0; k < 3; ++k) magnitude = std::max({magnitude, std::abs(p[k]), std::abs(to[k])});
  const double margin = 2 * width + std::ldexp(magnitude, -46);
  const Vec3 half = (to - p) * 0.5;
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    const GridBox& box = boxes_[f];
    const Vec3 centre = (box.lo + box.hi) * 0.5, extent = (box.hi - box.lo) * 0.5 + Vec3(margin);
    const Vec3 mid = (p + to) * 0.5 - centre;
    bool apart = false;
    for (int i = 0; i < 3 && !apart; ++i) apart = std::abs(mid[i]) > extent[i] + std::abs(half[i]);
    for (int i = 0; i < 3 && !apart; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const double lhs = std::abs(mid[j] * half[k] - mid[k] * half[j]);
      const double rhs = extent[j] * std::abs(half[k]) + extent[k] * std::abs(half[j]);
      apart = lhs > rhs + 0x1p-40 * (std::abs(mid[j] * half[k]) + std::abs(mid[k] * half[j])) +
                        std::ldexp(magnitude, -46) * (std::abs(mid[j]) + std::abs(mid[k]));
    }
    if (!apart) out.push_back(&faces_[f]);
  }
  return out;
}

// Nearest face along origin + t dir, t > 0 (and z >= near for the eye's
// sight lines), not a culled face seen from behind; ties to the lowest
// source index.
std::optional<ExactTracer::Hit> ExactTracer::nearest(const P3& origin, const V3& dir, bool primary) const {
  std::optional<Hit> best;
  const Vec3 d(CGAL::to_double(dir.x()), CGAL::to_double(dir.y()), CGAL::to_double(dir.z()));
  const Vec3 o(CGAL::to_double(origin.x()), CGAL::to_double(origin.y()), CGAL::to_double(origin.z()));
  for (const TracedFace* candidate : along(origin, o + glm::normalize(d) * far_)) {
    const TracedFace& face = *candidate;
    const FT along = face.normal * dir;
    if (CGAL::is_zero(along)) continue;
    if (face.culled && !(face.fan * dir < 0)) continue;
    const FT t = (face.normal * (face.at - origin)) / along;
    if (t <= 0) continue;
    const P3 p = origin + dir * t;
    if (primary && (p - ex(frame_.eye)) * exv(frame_.f) < FT(frame_.near)) continue;
    if (!face.holds(p)) continue;
    if (!best || t < best->t || (t == best->t && face.source < best->source)) best = Hit{face.source, p, face.normal, t};
  }
  return best;
}

// The contract's rule: the open segment to the light meets no face, and
// the light is on the side of the face's plane being looked at.
bool ExactTracer::lit(const Hit& hit, const V3& dir, const Vec3& light) const {
  const P3 l = ex(light);
  if (CGAL::sign(hit.normal * (l - hit.point)) != -CGAL::sign(hit.normal * dir)) return false;
  for (const TracedFace* candidate : along(hit.point, light)) {
    const TracedFace& face = *candidate;
    const FT a = face.normal * (hit.point - face.at), b = face.normal * (l - face.at);
    // The open segment meets the plane strictly between its ends, at one
    // point (a face containing the segment, or the point, blocks nothing).
    if (CGAL::is_zero(a) || CGAL::is_zero(b) || CGAL::sign(a) == CGAL::sign(b)) continue;
    const P3 x = hit.point + (l - hit.point) * (a / (a - b));
    if (face.holds(x)) return false;
  }
  return true;
}

std::vector<std::pair<int, glm::dvec2>> interior_points(const MapData& map, int per_region) {
  std::mt19937_64 rng(7);
  std::vector<std::pair<int, glm::dvec2>> out;
  for (const Region& r : map.regions) {
    glm::dvec2 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : r.rings[0]) lo = glm::min(lo, p), hi = glm::max(hi, p);
    int found = 0;
    for (int attempt = 0; attempt < 4000 && found < per_region; ++attempt) {
      const glm::dvec2 p(std::uniform_real_distribution<double>(lo.x, hi.x)(rng),
                         std::uniform_real_distribution<double>(lo.y, hi.y)(rng));
      if (!inside_ring(r.rings[0], p)) continue;
      bool in_hole = false;
      for (std::size_t h = 1; h < r.rings.size(); ++h) in_hole |= inside_ring(r.rings[h], p);
      if (in_hole || distance_to_rings(r, p) < 1e-6) continue;
      out.push_back({r.id, p});
      ++found;
    }
  }
  return out;
}

Agreement check_effects(const Scene& scene, const MapData& map, int per_region) {
  const ExactTracer tracer(scene, map.width, map.height);
  Agreement out;
  for (const auto& [id, p] : interior_points(map, per_region)) {
    const Region& region = map.regions[std::size_t(id)];
    std::size_t followed = 0;
    while (followed < region.path.size() && region.path[followed].event != PathEvent::refract) ++followed;
    const auto traced = tracer.trace(p.x, p.y, followed);
    ++out.points;
    bool same = traced.size() == followed || (followed < region.path.size() && traced.size() >= followed);
    for (std::size_t k = 0; same && k < followed; ++k) {
      const PathElement& e = region.path[k];
      same = k < traced.size() && traced[k].face == e.face && e.lit && *e.lit == traced[k].lit;
      if (k > 0) ++out.reflected;
      if (e.lit)
        for (double v : *e.lit) out.shadowed += v == 0;
    }
    // Where the map's path ends (the background, or a mirror not truncated)
    // the sight line must meet nothing further.
    if (same && followed == region.path.size() && (region.path.empty() || !region.path.back().truncated))
      same = tracer.trace(p.x, p.y, followed + 1).size() == followed;
    if (!same) {
      if (out.mismatches == 0) {
        std::ostringstream s;
        s << "region " << id << " at (" << p.x << ", " << p.y << "): map";
        for (const auto& e : region.path) {
          s << " " << e.face << "/";
          if (e.lit)
            for (double v : *e.lit) s << v;
        }
        s << ", traced";
        for (const auto& e : traced) {
          s << " " << e.face << "/";
          for (double v : e.lit) s << v;
        }
        out.first = s.str();
      }
      ++out.mismatches;
    }
  }
  return out;
}

}  // namespace faisceau::reference
