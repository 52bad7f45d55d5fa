#include "render/shading.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "gmap/point_key.h"

namespace faisceau {
namespace {

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

void faces_named(const std::vector<PathElement>& path, std::vector<int>& out) {
  for (const auto& e : path) {
    out.push_back(e.face);
    faces_named(e.transmitted, out);
  }
}

bool has_lit(const std::vector<PathElement>& path) {
  for (const auto& e : path)
    if (!e.lit || !has_lit(e.transmitted)) return false;
  return true;
}

// The colour of path[k..] met along `line`.
glm::dvec3 continue_path(const MapShading& shading, const std::vector<PathElement>& path, std::size_t k,
                         const SightLine& line, const glm::dvec3& background) {
  if (k >= path.size()) return background;  // the sight line left the scene
  const PathElement& e = path[k];
  const ShadingFace* named = shading.find(e.face);
  if (named == nullptr) return glm::dvec3(0);  // not in the map's shading data: nothing known
  const ShadingFace piece = named->pieces.empty() ? ShadingFace{} : piece_met(line, *named);
  const ShadingFace* face = named->pieces.empty() ? named : &piece;
  const glm::dvec3 at = hit_point(line, *face);
  glm::dvec3 color = local_color(*face, at, line.direction, e.lit ? &*e.lit : nullptr, shading.lights);
  const bool last = k + 1 == path.size();
  if (face->reflect > 0) {
    const glm::dvec3 beyond = last && e.truncated ? glm::dvec3(0)
                                                  : continue_path(shading, path, k + 1, reflected(line, *face, at),
                                                                  background);
    color += face->reflect * beyond;
  }
  if (face->transmit > 0) {
    // A face that also reflects holds its transmitted branch apart.
    const std::vector<PathElement>& branch = face->reflect > 0 ? e.transmitted : path;
    const std::size_t next = face->reflect > 0 ? 0 : k + 1;
    const glm::dvec3 beyond = e.truncated && next >= branch.size()
                                  ? glm::dvec3(0)
                                  : continue_path(shading, branch, next, refracted(line, *face, at), background);
    color += face->transmit * beyond;
  }
  return color;
}

// Newell's vector of a face: twice its area along its normal.
glm::dvec3 newell(const Scene& scene, const Face& f) {
  glm::dvec3 sum(0);
  for (std::uint32_t k = 0; k < f.corner_count; ++k)
    sum += glm::cross(scene.corner(f, k), scene.corner(f, (k + 1) % f.corner_count));
  return sum;
}

// Corner normals (shading.h, below `crease_angle` degrees) for the faces `wanted`
// (scene face -> its entry in `out`), from every face of their mesh
// objects around their corners; faces whose source polygon was split keep
// none. Only the corners of wanted faces are gathered and sorted, so a map
// that shows a few faces of a big scene pays for those few.
void add_corner_normals(const Scene& scene, const std::unordered_map<std::size_t, std::size_t>& wanted,
                        double crease_angle, std::vector<ShadingFace>& out) {
  std::vector<int> split = scene.split;
  std::sort(split.begin(), split.end());
  std::unordered_set<PointKey, PointKeyHash> points;
  std::vector<char> smooth_object(scene.objects.size(), 0);
  for (const auto& [i, k] : wanted) {
    const Face& f = scene.faces[i];
    const Object& object = scene.objects[f.object];
    if ((object.mesh.empty() && object.csg < 0) || std::binary_search(split.begin(), split.end(), f.source)) continue;
    smooth_object[f.object] = 1;
    out[k].corners.resize(f.corner_count);
    out[k].corner_normals.resize(f.corner_count);
    for (std::uint32_t c = 0; c < f.corner_count; ++c) points.insert(PointKey(scene.corner(f, c)));
  }
  if (points.empty()) return;
  // Their box: a point outside it is none of them, with no hash to compute.
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const PointKey& k : points) {
    lo = glm::min(lo, glm::dvec3(k.x, k.y, k.z));
    hi = glm::max(hi, glm::dvec3(k.x, k.y, k.z));
  }
  const auto wanted_point = [&](const glm::dvec3& p) {
    return glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi)) && points.count(PointKey(p));
  };
  struct CornerRef {
    glm::dvec3 point;
    std::size_t face;
    std::uint32_t corner;
    glm::dvec3 area_normal;  // the face's Newell vector: its normal times twice its area
  };
  std::vector<CornerRef> refs;
  // Per scene point (corners share them): -1 not looked up yet, else whether it is wanted.
  std::vector<signed char> point_wanted(scene.points.size(), -1);
  for (std::size_t i = 0; i < scene.faces.size(); ++i) {
    const Face& f = scene.faces[i];
    if (!smooth_object[f.object]) continue;
    for (std::uint32_t c = 0; c < f.corner_count; ++c) {
      signed char& w = point_wanted[scene.corners[f.first_corner + c]];
      if (w < 0) w = wanted_point(scene.corner(f, c)) ? 1 : 0;
      if (w) refs.push_back({scene.corner(f, c), i, c, newell(scene, f)});
    }
  }
  // Corners at the same point (the welded vertex) of one object end up next
  // to each other, in an order that does not depend on which faces are wanted.
  std::sort(refs.begin(), refs.end(), [&](const CornerRef& a, const CornerRef& b) {
    const int oa = scene.faces[a.face].object, ob = scene.faces[b.face].object;
    return std::tie(oa, a.point.x, a.point.y, a.point.z, a.face, a.corner) <
           std::tie(ob, b.point.x, b.point.y, b.point.z, b.face, b.corner);
  });
  const double cos_crease = std::cos(crease_angle * M_PI / 180);
  for (std::size_t start = 0; start < refs.size();) {
    std::size_t end = start + 1;
    while (end < refs.size() && refs[end].point == refs[start].point &&
           scene.faces[refs[end].face].object == scene.faces[refs[start].face].object)
      ++end;
    for (std::size_t r = start; r < end; ++r) {
      const auto it = wanted.find(refs[r].face);
      if (it == wanted.end() || out[it->second].corners.empty()) continue;
      ShadingFace& face = out[it->second];
      glm::dvec3 sum(0);
      for (std::size_t g = start; g < end; ++g)
        if (glm::dot(scene.faces[refs[g].face].normal, face.normal) > cos_crease) sum += refs[g].area_normal;
      const double len = glm::length(sum);
      face.corners[refs[r].corner] = refs[r].point;
      face.corner_normals[refs[r].corner] = len > 0 ? sum / len : face.normal;
    }
    start = end;
  }
}

// shading_face for `faces`, in that order, with corner normals.
std::vector<ShadingFace> shading_faces_of(const Scene& scene, const std::vector<std::size_t>& faces,
                                          double crease_angle) {
  std::vector<ShadingFace> out;
  out.reserve(faces.size());
  std::unordered_map<std::size_t, std::size_t> wanted;
  for (const std::size_t i : faces) {
    wanted.emplace(i, out.size());
    out.push_back(shading_face(scene, scene.faces[i]));
  }
  add_corner_normals(scene, wanted, crease_angle, out);
  return out;
}

}  // namespace

ShadingFace shading_face(const Scene& scene, const Face& f) {
  const Material& m = scene.material(f);
  return {f.source, f.normal, f.offset, m.color, m.reflect, m.transmit, m.ior, {}, {}, {}};
}

ShadingCamera shading_camera(const Camera& cam) {
  ShadingCamera out;
  out.eye = cam.eye;
  out.f = glm::normalize(cam.look_at - cam.eye);
  out.r = glm::normalize(glm::cross(out.f, cam.up));
  out.u = glm::cross(out.r, out.f);
  out.t = cam.orthographic ? cam.view_height / 2 : std::tan(cam.fov_y_deg * M_PI / 360.0);
  out.orthographic = cam.orthographic;
  return out;
}

MapShading shading_of(const Scene& scene, const MapData& map) {
  MapShading out;
  out.camera = shading_camera(scene.camera);
  for (const auto& l : scene.lights) out.lights.push_back({l.position, l.color, l.intensity});
  std::vector<int> named;
  for (const auto& r : map.regions) faces_named(r.path, named);
  std::sort(named.begin(), named.end());
  named.erase(std::unique(named.begin(), named.end()), named.end());
  // A non-planar source polygon's pieces share its index: the first piece
  // stands for it.
  std::vector<long> first(std::size_t(scene.source_count), -1);
  for (std::size_t i = scene.faces.size(); i-- > 0;) first[std::size_t(scene.faces[i].source)] = long(i);
  std::vector<std::size_t> faces;
  for (const int source : named)
    if (source >= 0 && source < scene.source_count && first[std::size_t(source)] >= 0)
      faces.push_back(std::size_t(first[std::size_t(source)]));
  out.faces = shading_faces_of(scene, faces, map.crease_angle.value_or(kDefaultCreaseAngle));
  // Split polygons carry every piece.
  std::vector<int> split = scene.split;
  std::sort(split.begin(), split.end());
  std::unordered_map<int, std::size_t> split_named;
  for (std::size_t k = 0; k < out.faces.size(); ++k)
    if (std::binary_search(split.begin(), split.end(), out.faces[k].face)) split_named.emplace(out.faces[k].face, k);
  if (!split_named.empty())
    for (const Face& f : scene.faces) {
      const auto it = split_named.find(f.source);
      if (it == split_named.end() || f.corner_count != 3) continue;
      out.faces[it->second].pieces.push_back({f.normal, f.offset, {scene.corner(f, 0), scene.corner(f, 1), scene.corner(f, 2)}});
    }
  // In the file's units (Scene::scale_exponent): exact, and the shading
  // model does not depend on the scale.
  if (const int k = -scene.scale_exponent) {
    const auto scale = [k](glm::dvec3& v) { v = glm::dvec3(std::ldexp(v.x, k), std::ldexp(v.y, k), std::ldexp(v.z, k)); };
    scale(out.camera.eye);
    if (out.camera.orthographic) out.camera.t = std::ldexp(out.camera.t, k);
    for (auto& l : out.lights) scale(l.position);
    for (auto& f : out.faces) {
      f.offset = std::ldexp(f.offset, k);
      for (auto& c : f.corners) scale(c);
      for (auto& p : f.pieces) {
        p.offset = std::ldexp(p.offset, k);
        for (auto& c : p.corners) scale(c);
      }
    }
  }
  return out;
}

std::vector<ShadingFace> shading_faces(const Scene& scene, double crease_angle) {
  std::vector<std::size_t> all(scene.faces.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return shading_faces_of(scene, all, crease_angle);
}

SightLine sight_line(const ShadingCamera& c, int width, int height, const glm::dvec2& s) {
  const double a = double(width) / height;
  const double sx = (2 * s.x / width - 1) * c.t * a, sy = (1 - 2 * s.y / height) * c.t;
  if (c.orthographic) return {c.eye + sx * c.r + sy * c.u, c.f};
  return {c.eye, c.f + sx * c.r + sy * c.u};
}

glm::dvec3 hit_point(const SightLine& line, const ShadingFace& face) {
  const double along = glm::dot(face.normal, line.direction);
  if (along == 0) return line.origin;
  return line.origin + line.direction * ((face.offset - glm::dot(face.normal, line.origin)) / along);
}

ShadingFace piece_met(const SightLine& line, const ShadingFace& face) {
  if (face.pieces.empty()) return face;
  const ShadingFace::Piece* best = &face.pieces.front();
  double best_inside = -INFINITY, best_t = INFINITY;
  for (const ShadingFace::Piece& p : face.pieces) {
    const double along = glm::dot(p.normal, line.direction);
    if (along == 0) continue;
    const double t = (p.offset - glm::dot(p.normal, line.origin)) / along;
    if (!(t > 0)) continue;
    // The least barycentric coordinate of the hit: >= 0 inside the triangle.
    const glm::dvec3 at = line.origin + t * line.direction;
    const auto& c = p.corners;
    const double w0 = glm::dot(glm::cross(c[2] - c[1], at - c[1]), p.normal);
    const double w1 = glm::dot(glm::cross(c[0] - c[2], at - c[2]), p.normal);
    const double w2 = glm::dot(glm::cross(c[1] - c[0], at - c[0]), p.normal);
    const double total = w0 + w1 + w2;
    if (total == 0) continue;
    const double inside = std::min({w0, w1, w2}) / total;
    // Among pieces that hold it, the nearest (a fold can hide one behind another).
    const bool better = inside >= 0 ? best_inside < 0 || t < best_t : inside > best_inside;
    if (better) best = &p, best_inside = inside, best_t = t;
  }
  ShadingFace out;
  out.face = face.face;
  out.normal = best->normal;
  out.offset = best->offset;
  out.color = face.color;
  out.reflect = face.reflect, out.transmit = face.transmit, out.ior = face.ior;
  return out;
}

SightLine reflected(const SightLine& line, const ShadingFace& face, const glm::dvec3& at) {
  const glm::dvec3& n = face.normal;
  const glm::dvec3 d = line.direction - 2 * glm::dot(line.direction, n) * n;
  return {at, d};
}

SightLine refracted(const SightLine& line, const ShadingFace& face, const glm::dvec3& at) {
  const glm::dvec3& n = face.normal;
  const double along = glm::dot(line.direction, n);
  const double k = along < 0 ? face.ior : 1 / face.ior;  // n_to / n_from
  // The virtual eye at k times its distance from the plane: the normal
  // component of the direction scales by k.
  return {at, line.direction + (k - 1) * along * n};
}

glm::dvec3 shading_normal(const ShadingFace& face, const glm::dvec3& p) {
  const std::vector<glm::dvec3>& c = face.corners;
  if (c.size() < 3 || face.corner_normals.size() != c.size()) return face.normal;
  double best = -INFINITY;
  glm::dvec3 normal = face.normal;
  for (std::size_t k = 1; k + 1 < c.size(); ++k) {
    // Barycentric coordinates in the fan triangle (c0, ck, ck+1), from the
    // signed areas of the three sub-triangles at p.
    const double w0 = glm::dot(glm::cross(c[k + 1] - c[k], p - c[k]), face.normal);
    const double w1 = glm::dot(glm::cross(c[0] - c[k + 1], p - c[k + 1]), face.normal);
    const double w2 = glm::dot(glm::cross(c[k] - c[0], p - c[0]), face.normal);
    const double total = w0 + w1 + w2;
    if (total == 0) continue;
    const double l0 = w0 / total, l1 = w1 / total, l2 = w2 / total;
    const double inside = std::min({l0, l1, l2});
    if (inside <= best) continue;
    best = inside;
    normal = l0 * face.corner_normals[0] + l1 * face.corner_normals[k] + l2 * face.corner_normals[k + 1];
    if (inside >= 0) break;
  }
  const double len = glm::length(normal);
  return len > 0 ? normal / len : face.normal;
}

glm::dvec3 local_color(const ShadingFace& face, const glm::dvec3& point, const glm::dvec3& direction,
                       const std::vector<double>* lit, const std::vector<ShadingLight>& lights) {
  const glm::dvec3 n = (glm::dot(face.normal, direction) > 0 ? -1.0 : 1.0) * shading_normal(face, point);
  glm::dvec3 light(kAmbient);
  for (std::size_t l = 0; l < lights.size(); ++l) {
    const double visible = lit && l < lit->size() ? (*lit)[l] : 1.0;
    if (visible == 0) continue;
    const glm::dvec3 to = lights[l].position - point;
    const double len = glm::length(to);
    if (len == 0) continue;
    light += visible * lights[l].intensity * lights[l].color * std::max(0.0, glm::dot(n, to / len));
  }
  return face.color * light;
}

glm::dvec3 path_color(const MapShading& shading, int width, int height, const std::vector<PathElement>& path,
                      const glm::dvec2& s, const glm::dvec3& background) {
  return continue_path(shading, path, 0, sight_line(shading.camera, width, height, s), background);
}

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

ShadingMode usable_shading(const MapData& map, ShadingMode mode, const WarningSink& warn) {
  if (mode == ShadingMode::flat) return mode;
  if (!map.shading) {
    if (warn) warn("--shading", "the map carries no shading data: drawn flat");
    return ShadingMode::flat;
  }
  if (warn && !map.shading->lights.empty())
    for (const auto& region : map.regions)
      if (!region.path.empty() && !has_lit(region.path)) {
        warn("--shading", "the map has no shadows: lights are treated as unoccluded");
        break;
      }
  return mode;
}

std::vector<glm::dvec3> region_colors(const MapData& map, ShadingMode mode, const WarningSink& warn) {
  const bool lit = usable_shading(map, mode, warn) == ShadingMode::lit;
  std::vector<glm::dvec3> out;
  out.reserve(map.regions.size());
  for (const auto& region : map.regions)
    out.push_back(!lit || region.path.empty() ? region.color
                                              : path_color(*map.shading, map.width, map.height, region.path,
                                                           shading_point(region), map.background));
  return out;
}

void color_regions_by_face(MapData& map, const std::vector<glm::dvec3>& face_colors) {
  for (auto& region : map.regions)
    if (!region.path.empty()) region.color = face_colors.at(std::size_t(region.path.front().face));
}

}  // namespace faisceau
