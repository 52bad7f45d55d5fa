#include "visibility/direct_visibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>

#include "beams/beam.h"
#include "beams/camera_frame.h"
#include "gmap/image_gmap.h"
#include "gmap/point_key.h"
#include "gmap/snap_rounding.h"
#include "visibility/visible_edges.h"
#include "gmap/polygon.h"
#include <map>
#include <unordered_map>

namespace faisceau {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A convex piece of a scene face, the unit of the pipeline.
struct Piece {
  int face = -1;
  std::vector<Vec3> corners;         // 3D, convex
  std::vector<ExactPoint2> screen;   // its visible projection, convex, on screen
  double x0, y0, x1, y1;             // screen bounding box (rounded outwards)
  double nearest = 0;                // depth of the nearest corner (ordering only)
  bool occludes = false;             // wholly beyond the near plane: a valid occluder
};

// The exact supporting plane of a scene face: through three of its corners.
struct FacePlane {
  CameraFrame::Hit hit;  // t = a(s) / b(s) along the sight line through s
};

// Drops repeated and collinear consecutive vertices; empty if no area left.
std::vector<ExactPoint2> clean(std::vector<ExactPoint2> p) {
  bool changed = true;
  while (changed && p.size() >= 3) {
    changed = false;
    for (std::size_t k = 0; k < p.size() && p.size() >= 3; ++k) {
      const ExactPoint2& a = p[(k + p.size() - 1) % p.size()];
      const ExactPoint2& c = p[(k + 1) % p.size()];
      if (p[k] == c || CGAL::collinear(a, p[k], c)) {
        p.erase(p.begin() + long(k));
        changed = true;
      }
    }
  }
  if (p.size() < 3) p.clear();
  return p;
}

bool convex(const std::vector<Vec3>& corners, const Vec3& normal) {
  const std::size_t n = corners.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 e1 = corners[(k + 1) % n] - corners[k], e2 = corners[(k + 2) % n] - corners[(k + 1) % n];
    if (glm::dot(glm::cross(e1, e2), normal) < 0) return false;
  }
  return true;
}

class Pipeline {
 public:
  Pipeline(const Scene& scene, int width, int height)
      : scene_(scene), camera_(scene.camera, width, height), map_(width, height) {}

  DirectVisibility run() {
    auto t = Clock::now();
    prepare();
    stats_.seconds_prepare = since(t);
    t = Clock::now();
    order();
    stats_.seconds_order = since(t);
    t = Clock::now();
    paint_all();
    stats_.seconds_paint = since(t);
    return DirectVisibility{std::move(map_), stats_};
  }

 private:
  // Step 1: the backfaces rule, convex pieces, near cut, projection, screen cut.
  void prepare() {
    stats_.faces = scene_.faces.size();
    planes_.resize(scene_.faces.size());
    for (int f = 0; f < int(scene_.faces.size()); ++f) {
      const Face& face = scene_.faces[f];
      std::vector<Vec3> corners;
      for (std::uint32_t k = 0; k < face.corner_count; ++k) corners.push_back(scene_.corner(face, k));
      if (surely_outside(corners)) {  // the primary beam rejects it outright
        ++stats_.culled_by_frustum;
        continue;
      }
      const Beam beam(camera_, corners);  // also tells which side the eye is on
      if (beam.degenerate()) {  // seen edge-on: covers no area
        ++stats_.backfaces;
        continue;
      }
      const bool is_convex = convex(corners, face.normal);
      if (scene_.objects[face.object].backfaces == Backfaces::culled &&
          !(is_convex ? beam.apex_side() > 0 : front_facing(corners))) {
        ++stats_.backfaces;
        continue;
      }
      planes_[f] = plane_of(corners);
      std::vector<std::vector<Vec3>> pieces;
      if (is_convex) {
        pieces.push_back(corners);
      } else {
        for (const auto& tri : triangulate_polygon(corners, face.normal))
          pieces.push_back({corners[tri[0]], corners[tri[1]], corners[tri[2]]});
      }
      bool visible = false;
      for (auto& corners3 : pieces) visible |= add_piece(f, std::move(corners3));
      if (!visible) ++stats_.culled_by_frustum;
    }
  }

  // Rule 1 with the primary beam's planes, in doubles but with a margin of
  // 1e-9 of each corner's distance to the eye (a million times the rounding
  // error), so that it only skips work: a face it misses is culled exactly
  // later, by the near and screen cuts.
  bool surely_outside(const std::vector<Vec3>& corners) const {
    const Camera& cam = scene_.camera;
    const double t = camera_.t();
    const double a = double(camera_.width()) / camera_.height();
    bool behind = true, left = true, right = true, up = true, down = true;
    for (const Vec3& c : corners) {
      const Vec3 q = c - cam.eye;
      const double margin = 1e-9 * (glm::length(q) + std::fabs(cam.near));
      const double x = glm::dot(q, camera_.r()), y = glm::dot(q, camera_.u()), z = glm::dot(q, camera_.f());
      behind &= z < cam.near - margin;
      const double half_w = (cam.orthographic ? 1.0 : z) * t * a, half_h = (cam.orthographic ? 1.0 : z) * t;
      const bool in_front = cam.orthographic || z > margin;
      left &= in_front && x < -half_w - margin * (1 + t * a);
      right &= in_front && x > half_w + margin * (1 + t * a);
      up &= in_front && y > half_h + margin * (1 + t);
      down &= in_front && y < -half_h - margin * (1 + t);
    }
    return behind || left || right || up || down;
  }

  // The `backfaces: culled` rule: the eye on the side of the normal (right-
  // hand rule on the vertex order), the normal being the exact sum of the
  // fan's cross products (twice the vector area).
  bool front_facing(const std::vector<Vec3>& corners) const {
    ExactVector3 sum(0, 0, 0);
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
      sum = sum + CGAL::cross_product(exact(corners[k]) - exact(corners[0]),
                                      exact(corners[k + 1]) - exact(corners[0]));
    const ExactFT side = camera_.orthographic() ? -(sum * exact_vector(camera_.f()))
                                                : sum * (camera_.eye_exact() - exact(corners[0]));
    return side > 0;
  }

  FacePlane plane_of(const std::vector<Vec3>& c) const {
    std::size_t b = 1, d = 2;
    double best = -1;
    for (std::size_t i = 1; i + 1 < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) {
        const double area = glm::length(glm::cross(c[i] - c[0], c[j] - c[0]));
        if (area > best) best = area, b = i, d = j;
      }
    const ExactVector3 n = CGAL::cross_product(exact(c[b]) - exact(c[0]), exact(c[d]) - exact(c[0]));
    return FacePlane{camera_.hit(n, exact(c[0]))};
  }

  bool add_piece(int face, std::vector<Vec3> corners) {
    // Near cut in 3D (z >= near), then projection and the screen cut.
    std::vector<ExactPoint3> p3;
    for (const auto& c : corners) p3.push_back(exact(c));
    const ExactFT near(scene_.camera.near);
    bool all_beyond = true;
    for (const auto& p : p3) all_beyond &= camera_.depth(p) >= near;
    if (!all_beyond)
      p3 = clip_polygon(p3, [&](const ExactPoint3& p) { return camera_.depth(p) - near; },
                [](const ExactPoint3& a, const ExactPoint3& b, const ExactFT& t) { return a + (b - a) * t; });
    if (p3.size() < 3) return false;
    std::vector<ExactPoint2> screen;
    if (all_beyond) {
      for (const auto& c : corners) screen.push_back(projected(c));
    } else {
      for (const auto& p : p3) screen.push_back(camera_.project(p));
    }
    const ExactFT w(camera_.width()), h(camera_.height());
    screen = clip_polygon(screen, [](const ExactPoint2& p) { return p.x(); }, lerp2);
    screen = clip_polygon(screen, [&](const ExactPoint2& p) { return w - p.x(); }, lerp2);
    screen = clip_polygon(screen, [](const ExactPoint2& p) { return p.y(); }, lerp2);
    screen = clip_polygon(screen, [&](const ExactPoint2& p) { return h - p.y(); }, lerp2);
    screen = clean(std::move(screen));
    if (screen.empty()) return false;
    Piece piece;
    piece.face = face;
    piece.occludes = all_beyond;
    piece.x0 = piece.y0 = INFINITY;
    piece.x1 = piece.y1 = -INFINITY;
    for (const auto& p : screen) {
      const auto ix = CGAL::to_interval(p.x()), iy = CGAL::to_interval(p.y());
      piece.x0 = std::min(piece.x0, ix.first);
      piece.x1 = std::max(piece.x1, ix.second);
      piece.y0 = std::min(piece.y0, iy.first);
      piece.y1 = std::max(piece.y1, iy.second);
    }
    piece.nearest = INFINITY;
    for (const auto& c : corners)
      piece.nearest = std::min(piece.nearest, glm::dot(c - scene_.camera.eye, camera_.f()));
    piece.corners = std::move(corners);
    piece.screen = std::move(screen);
    pieces_.push_back(std::move(piece));
    return true;
  }

  // A scene point's projection, computed once: the pieces sharing a
  // vertex share one exact value, so that comparing them (an equality,
  // which no filter can decide) costs one exact evaluation, not one per use.
  const ExactPoint2& projected(const Vec3& p) {
    auto it = projections_.find(PointKey(p));
    if (it == projections_.end()) {
      it = projections_.emplace(PointKey(p), camera_.project(exact(p))).first;
    }
    return it->second;
  }

  // Step 2: depth order, and a screen-space index of the pieces.
  void order() {
    stats_.pieces = pieces_.size();
    order_.resize(pieces_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = int(i);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](int a, int b) { return pieces_[a].nearest < pieces_[b].nearest; });
    alive_.assign(pieces_.size(), true);
    // Bins of about sqrt(pieces) per axis, at least one pixel each.
    const int per_axis = std::max(1, std::min(256, int(std::sqrt(double(pieces_.size())) / 2)));
    bins_x_ = bins_y_ = per_axis;
    bin_w_ = double(camera_.width()) / bins_x_;
    bin_h_ = double(camera_.height()) / bins_y_;
    bins_.assign(std::size_t(bins_x_) * bins_y_, {});
    for (int i : order_) {
      int bx0, by0, bx1, by1;
      bin_range(pieces_[i], bx0, by0, bx1, by1);
      for (int by = by0; by <= by1; ++by)
        for (int bx = bx0; bx <= bx1; ++bx) bins_[std::size_t(by) * bins_x_ + bx].push_back(i);
    }
    mailbox_.assign(pieces_.size(), -1);
  }

  void bin_range(const Piece& p, int& bx0, int& by0, int& bx1, int& by1) const {
    auto clamp = [](double v, int n) { return std::max(0, std::min(n - 1, int(std::floor(v)))); };
    bx0 = clamp(p.x0 / bin_w_, bins_x_);
    bx1 = clamp(p.x1 / bin_w_, bins_x_);
    by0 = clamp(p.y0 / bin_h_, bins_y_);
    by1 = clamp(p.y1 / bin_h_, bins_y_);
  }

  // Alive pieces whose screen boxes overlap piece i's.
  std::vector<int> neighbours(int i) {
    std::vector<int> out;
    ++stamp_;
    int bx0, by0, bx1, by1;
    const Piece& p = pieces_[i];
    bin_range(p, bx0, by0, bx1, by1);
    for (int by = by0; by <= by1; ++by)
      for (int bx = bx0; bx <= bx1; ++bx)
        for (int j : bins_[std::size_t(by) * bins_x_ + bx]) {
          if (j == i || !alive_[j] || mailbox_[j] == stamp_) continue;
          mailbox_[j] = stamp_;
          const Piece& q = pieces_[j];
          if (q.x1 < p.x0 || q.x0 > p.x1 || q.y1 < p.y0 || q.y0 > p.y1) continue;
          out.push_back(j);
        }
    return out;
  }

  int source(int piece) const { return scene_.faces[pieces_[piece].face].source; }

  // Step 3: the beam through piece i. Removes the pieces it hides and
  // returns the live ones that may be in front of it.
  std::vector<int> classify_against(int i) {
    const Piece& p = pieces_[i];
    const Beam beam(camera_, p.corners);
    ++stats_.beams_built;
    std::vector<int> front;
    for (int j : neighbours(i)) {
      const Piece& q = pieces_[j];
      ++stats_.faces_classified;
      if (q.face == p.face) continue;  // pieces of one face do not overlap
      const BeamClass c = beam.classify(q.corners.data(), std::uint32_t(q.corners.size()));
      if (c.beam == BeamSide::outside) continue;
      const bool tie_lost = c.depth == DepthSide::on && source(j) > source(i);
      if (p.occludes && c.beam == BeamSide::inside && (c.depth == DepthSide::back || tie_lost)) {
        alive_[j] = false;
        ++stats_.culled_by_beams;
        continue;
      }
      const bool tie_won = c.depth == DepthSide::on && source(j) < source(i);
      if ((c.depth == DepthSide::front || c.depth == DepthSide::straddles || tie_won) && in_front(q, p))
        front.push_back(j);
    }
    return front;
  }

  // The front-to-back loop with swaps, as a depth-first walk: a piece is
  // painted once every live piece in front of it has been; its beam is
  // built once. A piece in front whose own beam is already being worked on
  // below closes a cycle (cyclic overlap, interpenetration): it is left for
  // later, and painting splits the two along their line of equal depth.
  void paint_all() {
    std::vector<int> stack;
    std::vector<char> state(pieces_.size(), 0);  // 1: on the stack, 2: fronts pushed
    for (std::size_t k = 0; k < order_.size(); ++k) {
      if (!alive_[order_[k]]) continue;
      stack.push_back(order_[k]);
      state[order_[k]] = 1;
      while (!stack.empty()) {
        const int top = stack.back();
        if (!alive_[top] || state[top] == 2) {
          if (alive_[top]) paint(top);
          state[top] = 0;
          stack.pop_back();
          continue;
        }
        state[top] = 2;
        std::vector<int> front = classify_against(top);
        // Nearest first: push the farthest first.
        std::sort(front.begin(), front.end(),
                  [&](int a, int b) { return pieces_[a].nearest > pieces_[b].nearest; });
        for (int j : front) {
          if (state[j] == 2) {  // expanded below us: a cycle
            ++stats_.cycles;
            continue;
          }
          ++stats_.swaps;
          stack.push_back(j);
          state[j] = 1;
        }
      }
    }
  }

  // Step 4: paint a piece, comparing depths exactly along sight lines.
  void paint(int i) {
    const Piece& p = pieces_[i];
    alive_[i] = false;
    ++stats_.painted;
    const int my_source = source(i);
    map_.paint(p.screen, p.face, [&](int existing) {
      ImageMap::Comparison c;
      if (existing == ImageMap::kBackground) return c;  // nearer
      bool coplanar = false;
      c.nearer_where = nearer_where(p.face, existing, coplanar);
      if (coplanar) {
        // Same plane: the contract's tie rule, lowest source index.
        c.kind = my_source < scene_.faces[existing].source ? ImageMap::Comparison::nearer
                                                           : ImageMap::Comparison::farther;
        return c;
      }
      bool positive = false, negative = false;
      for (const auto& v : p.screen) {
        const CGAL::Sign s = sign_at(c.nearer_where, v);
        positive |= s == CGAL::POSITIVE;
        negative |= s == CGAL::NEGATIVE;
      }
      c.kind = positive && negative ? ImageMap::Comparison::crossing
               : positive           ? ImageMap::Comparison::nearer
                                    : ImageMap::Comparison::farther;
      return c;
    });
  }

  // D(s) > 0 where face `mine` is nearer than face `other` along the sight
  // line through screen point s: t_mine < t_other with t = a(s) / b(s),
  // D = sign(b_m b_o) (a_o b_m - a_m b_o), affine in s because one of a, b
  // is constant (a for perspective, b for orthographic). `coplanar`: D = 0.
  ScreenAffine nearer_where(int mine_face, int other_face, bool& coplanar) const {
    const CameraFrame::Hit& mine = planes_[mine_face].hit;
    const CameraFrame::Hit& other = planes_[other_face].hit;
    const ScreenAffine &am = mine.a, &bm = mine.b, &ao = other.a, &bo = other.b;
    ScreenAffine d;
    CGAL::Sign sign_b;
    if (camera_.orthographic()) {
      d = {ao.a * bm.c - am.a * bo.c, ao.b * bm.c - am.b * bo.c, ao.c * bm.c - am.c * bo.c};
      sign_b = CGAL::sign(bm.c) * CGAL::sign(bo.c);
    } else {  // along visible sight lines sign(b) = sign(a)
      d = {ao.c * bm.a - am.c * bo.a, ao.c * bm.b - am.c * bo.b, ao.c * bm.c - am.c * bo.c};
      sign_b = CGAL::sign(am.c) * CGAL::sign(ao.c);
    }
    if (sign_b == CGAL::NEGATIVE) d = {-d.a, -d.b, -d.c};
    coplanar = CGAL::is_zero(d.a) && CGAL::is_zero(d.b) && CGAL::is_zero(d.c);
    return d;
  }

  // Is piece q nearer than piece p somewhere both project to? Exact: the
  // common part of their (convex) projections, and the sign of the depth
  // difference at its corners.
  bool in_front(const Piece& q, const Piece& p) const {
    std::vector<ExactPoint2> common = q.screen;
    const std::size_t n = p.screen.size();
    const bool ccw = CGAL::orientation(p.screen[0], p.screen[1], p.screen[2]) == CGAL::LEFT_TURN;
    for (std::size_t k = 0; k < n && common.size() >= 3; ++k) {
      const ExactPoint2& a = p.screen[k];
      const ExactPoint2& b = p.screen[(k + 1) % n];
      common = clip_polygon(common, [&](const ExactPoint2& x) {
        const ExactFT cross = (b.x() - a.x()) * (x.y() - a.y()) - (b.y() - a.y()) * (x.x() - a.x());
        return ccw ? cross : -cross;
      }, lerp2);
    }
    if (common.size() < 3) return false;
    bool coplanar = false;
    const ScreenAffine d = nearer_where(q.face, p.face, coplanar);
    if (coplanar) return scene_.faces[q.face].source < scene_.faces[p.face].source;
    for (const auto& v : common)
      if (sign_at(d, v) == CGAL::POSITIVE) return true;
    return false;
  }

  const Scene& scene_;
  CameraFrame camera_;
  ImageMap map_;
  VisibilityStats stats_;
  std::vector<FacePlane> planes_;
  std::vector<Piece> pieces_;
  std::vector<int> order_;
  std::vector<bool> alive_;
  std::vector<std::vector<int>> bins_;
  int bins_x_ = 1, bins_y_ = 1;
  double bin_w_ = 1, bin_h_ = 1;
  std::vector<int> mailbox_;
  int stamp_ = 0;
  std::unordered_map<PointKey, ExactPoint2, PointKeyHash> projections_;
};

// A path element per scene face label.
std::vector<PathElement> path_of(const Scene& scene, int label) {
  if (label == ImageMap::kBackground) return {};
  const Face& face = scene.faces[label];
  const Object& object = scene.objects[face.object];
  const Material& material = scene.materials[object.material];
  PathElement e;
  e.face = face.source;
  e.object = object.name;
  e.event = PathEvent::eye;
  // Secondary sight lines are not followed yet: mirrors and glass end here.
  e.truncated = material.reflect > 0 || material.transmit > 0;
  return {e};
}

}  // namespace

std::vector<std::pair<std::string, double>> VisibilityStats::as_list(const ImageMap::Counters& map) const {
  return {{"scene_faces", double(faces)},
          {"backfaces_culled", double(backfaces)},
          {"culled_by_frustum", double(culled_by_frustum)},
          {"pieces", double(pieces)},
          {"beams_built", double(beams_built)},
          {"faces_classified", double(faces_classified)},
          {"culled_by_beams", double(culled_by_beams)},
          {"swaps", double(swaps)},
          {"cycles", double(cycles)},
          {"painted", double(painted)},
          {"cut_segments", double(map.cut_segments)},
          {"depth_splits", double(map.depth_splits)},
          {"faces_relabelled", double(map.faces_relabelled)},
          {"edges_removed", double(map.edges_removed)},
          {"seconds_prepare", seconds_prepare},
          {"seconds_order", seconds_order},
          {"seconds_paint", seconds_paint},
          {"seconds_output", seconds_output}};
}

DirectVisibility compute_direct_visibility(const SceneMap& scene, int width, int height) {
  return Pipeline(scene.scene(), width, height).run();
}

MapData direct_map_data(const SceneMap& scene_map, DirectVisibility& visibility, int width, int height) {
  const auto start = Clock::now();
  const Scene& scene = scene_map.scene();
  ImageMap& map = visibility.map;
  // Regions are maximal: faces with the same path merge (pieces of a split
  // non-planar polygon share a source index).
  map.merge_equal([&](int label) { return label < 0 ? -1L : long(scene.faces[label].source); });
  std::vector<ExactEdge> exact_edges;
  for (const auto& e : map.edges()) exact_edges.push_back({e.a, e.b, e.left, e.right});
  const RoundedMap rounded = snap_round(exact_edges, ImageMap::kOutside);
  std::vector<PlanarFace> planar;
  for (const auto& f : rounded.faces) planar.push_back({f.label, f.rings});
  const ImageGMap gmap(planar);
  std::vector<PlanarFace> faces = gmap.faces();

  MapData out;
  out.width = width;
  out.height = height;
  out.background = scene.background;
  out.lights = int(scene.lights.size());
  // Ids in reading order of each region's lowest-leftmost vertex.
  auto lowest = [](const PlanarFace& f) {
    const auto& ring = f.rings[0];
    return *std::min_element(ring.begin(), ring.end(), [](const auto& p, const auto& q) {
      return p.x < q.x || (p.x == q.x && p.y < q.y);
    });
  };
  std::stable_sort(faces.begin(), faces.end(), [&](const PlanarFace& a, const PlanarFace& b) {
    const auto pa = lowest(a), pb = lowest(b);
    return pa.x < pb.x || (pa.x == pb.x && pa.y < pb.y);
  });
  // The region on the (y-up) left of each directed ring edge: outer rings
  // turn counter-clockwise and holes clockwise, so the region is always there.
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, int> left_of;
  for (auto& face : faces) {
    Region r;
    r.id = int(out.regions.size());
    r.path = path_of(scene, face.label);
    r.color = face.label < 0 ? scene.background
                             : scene.materials[scene.objects[scene.faces[face.label].object].material].color;
    r.rings = std::move(face.rings);
    for (const auto& ring : r.rings)
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const auto& p = ring[k];
        const auto& q = ring[(k + 1) % ring.size()];
        left_of[{{p.x, p.y}, {q.x, q.y}}] = r.id;
      }
    out.regions.push_back(std::move(r));
  }
  // Visible edges: the rounded map's, with kinds; sides by region.
  std::vector<LabelledEdge> labelled;
  for (const auto& e : rounded.edges) labelled.push_back({e.a, e.b, e.left, e.right});
  const CameraFrame camera(scene.camera, width, height);
  const std::vector<EdgeKind> kinds = edge_kinds(scene_map, camera, labelled, map.crossings());
  std::vector<MapEdge> edges;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    const glm::dvec2 a = labelled[i].a, b = labelled[i].b;
    const auto side = [&](const glm::dvec2& p, const glm::dvec2& q) {
      const auto it = left_of.find({{p.x, p.y}, {q.x, q.y}});
      return it == left_of.end() ? -1 : it->second;
    };
    // Contract: left/right looking from a to b on screen with y down, the
    // mirror image of the y-up "left" of the rings.
    edges.push_back({a, b, side(b, a), side(a, b), kinds[i]});
  }
  out.edges = std::move(edges);
  visibility.stats.seconds_output = since(start);
  const ImageGMapStats gs = gmap.stats();
  out.stats = {{"darts", double(gs.darts)},
               {"vertices", double(gs.vertices)},
               {"edges", double(gs.edges)},
               {"faces", double(gs.faces)},
               {"fictive_edges", double(gs.fictive_edges)},
               {"exact_vertices", double(map.vertex_count())},
               {"exact_edges", double(map.edge_count())},
               {"exact_faces", double(map.face_count())}};
  for (const auto& kv : visibility.stats.as_list(map.counters())) out.stats.push_back(kv);
  out.flags.push_back({"valid", map.is_valid() && gmap.is_valid()});
  return out;
}

}  // namespace faisceau
