#include "visibility/direct_visibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>

#include "beams/beam.h"
#include "beams/camera_frame.h"
#include "gmap/image_gmap.h"
#include "gmap/parallel.h"
#include "gmap/point_key.h"
#include "gmap/progress.h"
#include "gmap/snap_rounding.h"
#include "visibility/constructions.h"
#include "visibility/visible_edges.h"
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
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
  double nearest = 0;                // depth of the nearest corner (ordering, coverage)
  double farthest = 0;               // depth of the farthest corner (coverage)
  double depth_margin = 0;           // bounds the rounding error of both depths
  bool occludes = false;             // wholly beyond the near plane: a valid occluder
  bool pending = false;              // `screen` made when first needed (ensure_screen; the box is from doubles)
};

// |x| + |y| + |z|: at least the length, with no square root (for margins).
double l1_norm(const Vec3& v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); }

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
      if (equal_points(p[k], c) || CGAL::collinear(a, p[k], c)) {
        p.erase(p.begin() + long(k));
        changed = true;
      }
    }
  }
  if (p.size() < 3) p.clear();
  return p;
}

// One view of the scene painted into the image map: the eye's, or a
// mirror's or refracting face's seen through the label `parent` (the
// thesis's reflection and refraction beams from a virtual eye).
struct View {
  View(CameraFrame c, Constructions k) : camera(std::move(c)), constructions(k) {}
  CameraFrame camera;
  Constructions constructions;  // every screen point and depth comparison the view builds goes through it
  int parent = -1;  // the label this view is seen through (-1: the eye); it paints over it
  PathEvent event = PathEvent::eye;
  int depth = 0;    // secondary sight lines followed to get here
  // Secondary views: only what lies beyond the plane the sight lines pass
  // through counts (value(x) = n·(x - at) > 0 beyond), inside the convex
  // screen window of that face.
  ExactVector3 through_n{0, 0, 0};
  ExactPoint3 through_at{0, 0, 0};
  std::vector<ExactPoint2> window;
  // Scene points' projections, computed once per view and shared by its
  // pieces and the shadows cast on them: equal points are one exact value,
  // so comparing them (an equality, which no filter can decide) costs one
  // exact evaluation, not one per use.
  std::shared_ptr<std::unordered_map<PointKey, ExactPoint2, PointKeyHash>> projections =
      std::make_shared<std::unordered_map<PointKey, ExactPoint2, PointKeyHash>>();
  // (The shadow pass asks from several threads.)
  std::shared_ptr<std::mutex> projections_mutex = std::make_shared<std::mutex>();
  const ExactPoint2& projected(const Vec3& p) const {
    const std::lock_guard<std::mutex> lock(*projections_mutex);
    auto it = projections->find(PointKey(p));
    if (it == projections->end())
      it = projections->emplace(PointKey(p), constructions.point(camera.project(exact(p)))).first;
    return it->second;
  }
  // The projection of p if the view has made it, else null.
  const ExactPoint2* projected_if_made(const Vec3& p) const {
    const std::lock_guard<std::mutex> lock(*projections_mutex);
    const auto it = projections->find(PointKey(p));
    return it == projections->end() ? nullptr : &it->second;
  }
  int target() const { return parent < 0 ? ImageMap::kBackground : parent; }
};

// The front-to-back loop's own tests -- does a piece overlap another, is
// it in front of it somewhere -- only order the painting: paint() decides
// every depth exactly, so a wrong answer costs a swap or a split, never a
// wrong map. They run in doubles (the exact projections rounded), with
// contact within 1e-9 of the polygons' size counting as none, as where
// neighbouring mesh faces share an edge.
using Polygon2 = std::vector<glm::dvec2>;

Polygon2 rounded(const std::vector<ExactPoint2>& p) {
  Polygon2 out;
  for (const auto& v : p) out.emplace_back(CGAL::to_double(v.x()), CGAL::to_double(v.y()));
  return out;
}

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// The contact tolerance for cross products of points of a and b.
double contact(const Polygon2& a, const Polygon2& b) {
  glm::dvec2 lo(INFINITY), hi(-INFINITY);
  for (const Polygon2* p : {&a, &b})
    for (const auto& v : *p) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const glm::dvec2 size = hi - lo;
  return 1e-9 * glm::dot(size, size);
}

// Do two convex polygons share interior points? Separating axes.
bool overlap(const Polygon2& a, const Polygon2& b) {
  const double tolerance = contact(a, b);
  auto separates = [&](const Polygon2& p, const Polygon2& q) {
    const double inside = cross(p[0], p[1], p[2]) > 0 ? 1 : -1;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const glm::dvec2& u = p[k];
      const glm::dvec2& v = p[(k + 1) % p.size()];
      bool all_out = true;
      for (const glm::dvec2& w : q)
        if (inside * cross(u, v, w) > tolerance) {
          all_out = false;
          break;
        }
      if (all_out) return true;
    }
    return false;
  };
  return !separates(a, b) && !separates(b, a);
}

// The part of convex polygon `poly` inside the convex polygon `window`.
Polygon2 clip_to_convex(Polygon2 poly, const Polygon2& window) {
  const double sign = cross(window[0], window[1], window[2]) > 0 ? 1 : -1;
  for (std::size_t k = 0; k < window.size() && poly.size() >= 3; ++k) {
    const glm::dvec2& a = window[k];
    const glm::dvec2& b = window[(k + 1) % window.size()];
    Polygon2 out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const glm::dvec2& p = poly[i];
      const glm::dvec2& q = poly[(i + 1) % poly.size()];
      const double vp = sign * cross(a, b, p), vq = sign * cross(a, b, q);
      if (vp >= 0) out.push_back(p);
      if ((vp > 0 && vq < 0) || (vp < 0 && vq > 0)) out.push_back(p + (q - p) * (vp / (vp - vq)));
    }
    poly = std::move(out);
  }
  return poly;
}

// Keeps the part of a convex polygon inside the convex polygon `window`
// (exact: a secondary view's window cut).
std::vector<ExactPoint2> clip_to_convex(std::vector<ExactPoint2> poly, const std::vector<ExactPoint2>& window) {
  const std::size_t n = window.size();
  const bool ccw = CGAL::orientation(window[0], window[1], window[2]) == CGAL::LEFT_TURN;
  for (std::size_t k = 0; k < n && poly.size() >= 3; ++k) {
    const ExactPoint2& a = window[k];
    const ExactPoint2& b = window[(k + 1) % n];
    poly = clip_polygon(poly, [&](const ExactPoint2& x) {
      const ExactFT cross = (b.x() - a.x()) * (x.y() - a.y()) - (b.y() - a.y()) * (x.x() - a.x());
      return ccw ? cross : -cross;
    }, lerp2);
  }
  return poly;
}

class Pipeline {
 public:
  Pipeline(const Scene& scene, ImageMap& map, LabelTable& labels, View view, VisibilityStats& stats, bool quiet,
           int threads)
      : scene_(scene), view_(std::move(view)), camera_(view_.camera), map_(map), labels_(labels), stats_(stats),
        quiet_(quiet), threads_(threads) {}

  void run() {
    auto t = Clock::now();
    prepare();
    stats_.seconds_prepare += since(t);
    t = Clock::now();
    order();
    stats_.seconds_order += since(t);
    t = Clock::now();
    if (view_.parent < 0 && map_.counters().paints == 0) map_.set_grid(construction_grid());
    cell_farthest_.assign(map_.grid().cells().size(), -INFINITY);
    cell_covered_.assign(map_.grid().cells().size(), 0);
    // The eye's view in tiles of the map (ImageMap::paint_tiles), on every
    // thread: each tile's loop on the pieces that meet it, then its
    // painting. Beams and coverage cull what is hidden anywhere, and
    // painting keeps the nearest face at every point whatever the order.
    // Always in tiles, whatever the threads: the construction edges (and
    // so which slivers the output absorbs) are then the same for every N.
    if (view_.parent < 0 && map_.tileable()) {
      std::vector<Loop> loops;
      std::size_t work = 0;
      for (int n = 0; n < ImageMap::kTiles; ++n) {
        loops.emplace_back(map_.tile(n), pieces_.size());
        for (const Piece& p : pieces_) work += meets(p, loops.back().box);
      }
      Progress progress("map", "pieces in tiles", work, quiet_);
      parallel_for(loops.size(), threads_, [&](std::size_t n) { paint_all(loops[n], progress); });
      std::vector<std::vector<std::size_t>> tiles;
      std::vector<int> painted;
      std::vector<int> index(pieces_.size(), -1);  // piece -> its place in `painted`
      for (Loop& loop : loops) {
        add(stats_, loop.stats);
        tiles.emplace_back();
        for (const int i : loop.batch) {
          if (index[std::size_t(i)] < 0) {
            index[std::size_t(i)] = int(painted.size());
            painted.push_back(i);
          }
          tiles.back().push_back(std::size_t(index[std::size_t(i)]));
        }
      }
      flush(painted, &tiles);
    } else {
      Loop loop({0, 0, double(camera_.width()), double(camera_.height())}, pieces_.size());
      {
        Progress progress(view_.parent < 0 ? "map" : "map (through a mirror or glass)", "pieces", order_.size(),
                          quiet_);
        paint_all(loop, progress);
      }
      add(stats_, loop.stats);
      flush(loop.batch, nullptr);
    }
    stats_.seconds_paint += since(t);
  }

  // The label of scene face f in this view.
  int label_of(int face) { return labels_.get({face, view_.parent, view_.event, {}}); }

  // Pieces of mirrors and refracting faces that show in the map, each with
  // its label and its screen polygon in this view.
  struct Window {
    int face, label;
    std::vector<ExactPoint2> screen;
  };
  std::vector<Window> secondary_windows() {
    const std::set<int> present = map_.labels();
    std::vector<Window> out;
    for (const Piece& p : pieces_) {
      const Material& m = scene_.material(scene_.faces[p.face]);
      if (m.reflect <= 0 && m.transmit <= 0) continue;
      const int label = label_of(p.face);
      if (present.count(label)) out.push_back({p.face, label, p.screen});
    }
    return out;
  }

 private:
  // The front-to-back loop's own state, over the whole screen or one tile
  // of it: what it found hidden, its walk, what it painted, its counts
  // (each on cache lines of its own: loops on several threads write theirs
  // all the time).
  struct alignas(64) Loop {
    Loop(const ConstructionGrid::Cell& b, std::size_t pieces)
        : box(b), alive(pieces, 1), state(pieces, 0), mailbox(pieces, -1) {}
    ConstructionGrid::Cell box;
    std::vector<char> alive;
    std::vector<char> state;  // 1: on the stack, 2: fronts pushed
    std::vector<int> mailbox;
    int stamp = 0;
    std::vector<int> batch;  // pieces painted, in order, not yet in the map
    VisibilityStats stats;   // the loop's counts
  };
  static bool meets(const Piece& p, const ConstructionGrid::Cell& box) {
    return p.x1 >= box.x0 && p.x0 <= box.x1 && p.y1 >= box.y0 && p.y0 <= box.y1;
  }
  static void add(VisibilityStats& to, const VisibilityStats& from) {
    to.beams_built += from.beams_built;
    to.faces_classified += from.faces_classified;
    to.culled_by_beams += from.culled_by_beams;
    to.culled_by_coverage += from.culled_by_coverage;
    to.swaps += from.swaps;
    to.cycles += from.cycles;
    to.painted += from.painted;
  }

  // Step 1: the backfaces rule, convex pieces, near cut, projection, screen cut.
  void prepare() {
    stats_.faces = scene_.faces.size();
    std::vector<Vec3> corners;  // one buffer: most faces are culled here, and cheaply
    for (int f = 0; f < int(scene_.faces.size()); ++f) {
      const Face& face = scene_.faces[f];
      corners.clear();
      for (std::uint32_t k = 0; k < face.corner_count; ++k) corners.push_back(scene_.corner(face, k));
      if (view_.parent < 0 ? surely_outside(corners) : !beyond_window(corners)) {
        ++stats_.culled_by_frustum;  // the primary (or secondary) beam rejects it outright
        continue;
      }
      const int apex_side = Beam::apex_side_of(camera_.apex(), corners);
      if (apex_side == 0) {  // seen edge-on: covers no area
        ++stats_.backfaces;
        continue;
      }
      const bool is_convex = convex(corners, face.normal);
      if (scene_.objects[face.object].backfaces == Backfaces::culled &&
          !(is_convex ? apex_side > 0 : front_facing(face))) {
        ++stats_.backfaces;
        continue;
      }
      bool visible = false;
      if (is_convex) visible = add_piece(f, corners);
      else
        for (auto& piece : convex_pieces(scene_, face)) visible |= add_piece(f, std::move(piece));
      if (!visible) ++stats_.culled_by_frustum;
    }
  }

  // Secondary views: a face wholly on the near side of the plane sight
  // lines pass through (or in it) is not seen beyond it (exact).
  bool beyond_window(const std::vector<Vec3>& corners) const {
    for (const Vec3& c : corners)
      if (view_.through_n * (exact(c) - view_.through_at) > 0) return true;
    return false;
  }

  // Rule 1 with the primary beam's planes, in doubles but with a margin of
  // 1e-9 of each corner's distance to the eye (a million times the rounding
  // error; the L1 distance, no smaller and with no square root), so that it
  // only skips work: a face it misses is culled exactly later, by the near
  // and screen cuts.
  bool surely_outside(const std::vector<Vec3>& corners) const {
    const Camera& cam = scene_.camera;
    const double t = camera_.t();
    const double a = double(camera_.width()) / camera_.height();
    bool behind = true, left = true, right = true, up = true, down = true;
    for (const Vec3& c : corners) {
      const Vec3 q = c - cam.eye;
      const double margin = 1e-9 * (l1_norm(q) + std::fabs(cam.near));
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
  bool front_facing(const Face& face) const {
    const ExactVector3 sum = fan_normal(scene_, face);
    const ExactFT side = camera_.orthographic() ? -(sum * camera_.apex().direction)
                                                : sum * (camera_.eye_exact() - exact(scene_.corner(face, 0)));
    return side > 0;
  }

  // Face f's plane, built when first compared (most pieces are hidden by
  // a beam before any comparison needs it), kept by face: a few hundred of
  // a scene's faces, not a slot for each.
  // (Batch comparisons ask from several threads: gmap/image_map.h.)
  const FacePlane& plane(int f) {
    const std::lock_guard<std::mutex> lock(planes_mutex_);
    auto it = planes_.find(f);
    if (it == planes_.end()) {
      const Face& face = scene_.faces[f];
      std::vector<Vec3> corners;
      for (std::uint32_t k = 0; k < face.corner_count; ++k) corners.push_back(scene_.corner(face, k));
      it = planes_.emplace(f, plane_of(corners)).first;
    }
    return it->second;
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
    const CameraFrame::Hit hit = camera_.hit(n, exact(c[0]));
    return FacePlane{{view_.constructions.affine(hit.a), view_.constructions.affine(hit.b)}};
  }

  bool add_piece(int face, std::vector<Vec3> corners) {
    // Near cut in 3D (z >= near; secondary views: beyond the plane the
    // sight lines pass through), then projection and the screen cut.
    std::vector<ExactPoint3> p3;
    const ExactFT near(scene_.camera.near);
    auto kept = [&](const ExactPoint3& p) {
      return view_.parent < 0 ? camera_.depth(p) - near : view_.through_n * (p - view_.through_at);
    };
    // In the eye's view, depths in doubles beyond the near plane by 1e-9 of
    // the distance (a million times their rounding error; L1, no smaller
    // than the distance) need no exact test.
    bool all_beyond = view_.parent < 0;
    for (const auto& c : corners) {
      if (!all_beyond) break;
      const Vec3 q = c - camera_.camera().eye;
      const double margin = 1e-9 * (l1_norm(q) + std::fabs(scene_.camera.near));
      all_beyond = glm::dot(q, camera_.f()) - scene_.camera.near > margin;
    }
    if (!all_beyond) {
      for (const auto& c : corners) p3.push_back(exact(c));
      all_beyond = true;
      for (const auto& p : p3) all_beyond &= kept(p) >= 0;
    }
    Piece piece;
    piece.face = face;
    piece.occludes = all_beyond;
    piece.nearest = INFINITY;
    piece.farthest = -INFINITY;
    for (const auto& c : corners) {
      const Vec3 q = c - camera_.camera().eye;
      const double depth = glm::dot(q, camera_.f());
      piece.nearest = std::min(piece.nearest, depth);
      piece.farthest = std::max(piece.farthest, depth);
      // 1e-9 of the distance (L1): a million times the error of the difference and the dot product.
      piece.depth_margin = std::max(piece.depth_margin, 1e-9 * l1_norm(q));
    }
    // Most pieces are hidden by a beam before anything needs their exact
    // projection: an uncut piece of the eye's view waits for it, with a
    // box from the double projection widened by 1e-9 of the coordinates
    // (a million times its rounding error), so that the box only skips work.
    if (all_beyond && view_.parent < 0 && approximate_box(corners, piece)) {
      if (piece.x1 < 0 || piece.y1 < 0 || piece.x0 > camera_.width() || piece.y0 > camera_.height()) return false;
      piece.corners = std::move(corners);
      piece.pending = true;
      pieces_.push_back(std::move(piece));
      return true;
    }
    if (p3.empty())
      for (const auto& c : corners) p3.push_back(exact(c));
    if (!all_beyond)
      p3 = clip_polygon(p3, kept,
                [](const ExactPoint3& a, const ExactPoint3& b, const ExactFT& t) { return a + (b - a) * t; });
    if (p3.size() < 3) return false;
    std::vector<ExactPoint2> screen;
    if (all_beyond) {
      for (const auto& c : corners) screen.push_back(view_.projected(c));
    } else {
      for (const auto& p : p3) screen.push_back(view_.constructions.point(camera_.project(p)));
    }
    piece.screen = screen_cut(std::move(screen));
    if (piece.screen.empty()) return false;
    exact_box(piece);
    piece.corners = std::move(corners);
    pieces_.push_back(std::move(piece));
    return true;
  }

  // The screen cut (and the window's, in a secondary view); empty if
  // nothing is left.
  std::vector<ExactPoint2> screen_cut(std::vector<ExactPoint2> screen) const {
    screen = clip_to_box(std::move(screen), 0, 0, camera_.width(), camera_.height(), &screen_cuts_);
    if (!view_.window.empty() && screen.size() >= 3) screen = clip_to_convex(std::move(screen), view_.window);
    return view_.constructions.polygon(clean(std::move(screen)));
  }

  static void exact_box(Piece& piece) {
    piece.x0 = piece.y0 = INFINITY;
    piece.x1 = piece.y1 = -INFINITY;
    for (const auto& p : piece.screen) {
      const auto ix = CGAL::to_interval(p.x()), iy = CGAL::to_interval(p.y());
      piece.x0 = std::min(piece.x0, ix.first);
      piece.x1 = std::max(piece.x1, ix.second);
      piece.y0 = std::min(piece.y0, iy.first);
      piece.y1 = std::max(piece.y1, iy.second);
    }
  }

  bool approximate_box(const std::vector<Vec3>& corners, Piece& piece) const {
    piece.x0 = piece.y0 = INFINITY;
    piece.x1 = piece.y1 = -INFINITY;
    for (const auto& c : corners) {
      double x, y;
      if (!camera_.project_approx(c, x, y) || !std::isfinite(x) || !std::isfinite(y)) return false;
      const double mx = 1e-9 * (std::fabs(x) + camera_.width()), my = 1e-9 * (std::fabs(y) + camera_.height());
      piece.x0 = std::min(piece.x0, x - mx);
      piece.x1 = std::max(piece.x1, x + mx);
      piece.y0 = std::min(piece.y0, y - my);
      piece.y1 = std::max(piece.y1, y + my);
    }
    return true;
  }

  // The exact projection of a waiting piece; false (and the piece dropped
  // from the loop) when nothing of it is on the screen. Loops on several
  // threads share the pieces: the first to need it makes it.
  bool ensure_screen(Loop& loop, int i) {
    Piece& p = pieces_[i];
    if (p.pending)
      std::call_once(projected_[std::size_t(i)], [&] {
        std::vector<ExactPoint2> screen;
        for (const auto& c : p.corners) screen.push_back(view_.projected(c));
        const std::lock_guard<std::mutex> lock(screen_mutex_);  // the screen's shared cut points
        p.screen = screen_cut(std::move(screen));
      });
    if (p.screen.empty()) loop.alive[std::size_t(i)] = 0;
    return !p.screen.empty();
  }

  // Step 2: depth order, and a screen-space index of the pieces.
  void order() {
    stats_.pieces = pieces_.size();
    projected_ = std::make_unique<std::once_flag[]>(pieces_.size());
    order_.resize(pieces_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = int(i);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](int a, int b) { return pieces_[a].nearest < pieces_[b].nearest; });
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
  }

  // The image map's construction grid, from where the pieces' corners
  // project (rounded: the grid only needs to follow the picture's density).
  ConstructionGrid construction_grid() const {
    std::vector<glm::dvec2> points;
    for (const Piece& p : pieces_) {
      if (!p.pending) {
        for (const auto& v : p.screen) points.emplace_back(CGAL::to_double(v.x()), CGAL::to_double(v.y()));
        continue;
      }
      for (const Vec3& c : p.corners) {
        double x, y;
        if (camera_.project_approx(c, x, y)) points.emplace_back(x, y);
      }
    }
    return ConstructionGrid(camera_.width(), camera_.height(), std::move(points), kCellPoints);
  }
  // At most this many distinct corners per grid cell: enough to keep
  // faces small, few enough that grid lines add few crossings.
  static constexpr std::size_t kCellPoints = 64;

  void bin_range(const Piece& p, int& bx0, int& by0, int& bx1, int& by1) const {
    auto clamp = [](double v, int n) { return std::max(0, std::min(n - 1, int(std::floor(v)))); };
    bx0 = clamp(p.x0 / bin_w_, bins_x_);
    bx1 = clamp(p.x1 / bin_w_, bins_x_);
    by0 = clamp(p.y0 / bin_h_, bins_y_);
    by1 = clamp(p.y1 / bin_h_, bins_y_);
  }

  // Alive pieces whose screen boxes overlap piece i's and the loop's box.
  std::vector<int> neighbours(Loop& loop, int i) {
    std::vector<int> out;
    const int stamp = ++loop.stamp;
    int bx0, by0, bx1, by1;
    const Piece& p = pieces_[i];
    bin_range(p, bx0, by0, bx1, by1);
    for (int by = by0; by <= by1; ++by)
      for (int bx = bx0; bx <= bx1; ++bx)
        for (int j : bins_[std::size_t(by) * bins_x_ + bx]) {
          if (j == i || !loop.alive[std::size_t(j)] || loop.mailbox[std::size_t(j)] == stamp) continue;
          loop.mailbox[std::size_t(j)] = stamp;
          const Piece& q = pieces_[j];
          if (q.x1 < p.x0 || q.x0 > p.x1 || q.y1 < p.y0 || q.y0 > p.y1 || !meets(q, loop.box)) continue;
          out.push_back(j);
        }
    return out;
  }

  int source(int piece) const { return scene_.faces[pieces_[piece].face].source; }

  // Step 3: the beam through piece i. Removes the pieces it hides and
  // returns the live ones that may be in front of it.
  std::vector<int> classify_against(Loop& loop, int i) {
    const Piece& p = pieces_[i];
    const Beam beam(camera_, p.corners);
    ++loop.stats.beams_built;
    std::vector<int> front;
    Polygon2 mine;  // piece i's rounded projection, once it is needed
    for (int j : neighbours(loop, i)) {
      const Piece& q = pieces_[j];
      ++loop.stats.faces_classified;
      if (q.face == p.face) continue;  // pieces of one face do not overlap
      const BeamClass c = beam.classify(q.corners.data(), std::uint32_t(q.corners.size()));
      if (c.beam == BeamSide::outside) continue;
      const bool tie_lost = c.depth == DepthSide::on && source(j) > source(i);
      if (p.occludes && c.beam == BeamSide::inside && (c.depth == DepthSide::back || tie_lost)) {
        loop.alive[std::size_t(j)] = 0;
        ++loop.stats.culled_by_beams;
        continue;
      }
      const bool tie_won = c.depth == DepthSide::on && source(j) < source(i);
      if (!(c.depth == DepthSide::front || c.depth == DepthSide::straddles || tie_won)) continue;
      // Wholly in front of P1's plane (or winning the tie on it): in front
      // wherever the two overlap. Inside the beam, or with a vertex inside
      // it, they do, and no exact projection is needed yet (most such
      // pieces are hidden later by a nearer beam).
      const bool ahead = c.depth == DepthSide::front || tie_won;
      if (ahead && (c.beam == BeamSide::inside || c.vertex_inside)) {
        front.push_back(j);
        continue;
      }
      if (!ensure_screen(loop, i) || !ensure_screen(loop, j)) continue;
      if (mine.empty()) mine = rounded(pieces_[i].screen);
      const Polygon2 theirs = rounded(pieces_[j].screen);
      if (ahead ? overlap(theirs, mine) : in_front(pieces_[j], theirs, pieces_[i], mine)) front.push_back(j);
    }
    return front;
  }

  // The front-to-back loop with swaps, as a depth-first walk: a piece is
  // painted once every live piece in front of it has been; its beam is
  // built once. A piece in front whose own beam is already being worked on
  // below closes a cycle (cyclic overlap, interpenetration): it is left for
  // later, and painting splits the two along their line of equal depth.
  void paint_all(Loop& loop, Progress& progress) {
    std::vector<int> stack;
    std::vector<char>& alive = loop.alive;
    std::vector<char>& state = loop.state;
    std::size_t done = 0;  // told to the progress in steps (it takes a lock)
    for (std::size_t k = 0; k < order_.size(); ++k) {
      const int first = order_[k];
      if (!meets(pieces_[first], loop.box)) continue;
      if (++done == 256) progress.advance(done), done = 0;
      if (!alive[first]) continue;
      stack.push_back(first);
      state[first] = 1;
      while (!stack.empty()) {
        const int top = stack.back();
        if (!alive[top] || state[top] == 2) {
          if (alive[top]) paint(loop, top);
          state[top] = 0;
          stack.pop_back();
          continue;
        }
        if (hidden_by_coverage(loop, top)) {
          alive[top] = 0;
          ++loop.stats.culled_by_coverage;
          state[top] = 0;
          stack.pop_back();
          continue;
        }
        state[top] = 2;
        std::vector<int> front = classify_against(loop, top);
        // Nearest first: push the farthest first.
        std::sort(front.begin(), front.end(),
                  [&](int a, int b) { return pieces_[a].nearest > pieces_[b].nearest; });
        for (int j : front) {
          if (state[j] == 2) {  // expanded below us: a cycle
            ++loop.stats.cycles;
            continue;
          }
          ++loop.stats.swaps;
          stack.push_back(j);
          state[j] = 1;
        }
      }
    }
    progress.advance(done);
  }

  // Coverage culling (the eye's view): a piece is hidden when every
  // construction-grid cell its box meets is covered by a piece painted
  // before (one convex piece holds the whole cell: every point of the cell
  // then shows it or something nearer), and everything painted there is
  // nearer than the piece's nearest corner (depth along the view axis is
  // affine on a face and grows along every sight line). It looks at the
  // pieces, not the map, which takes the painted pieces in one batch.
  // Secondary views order by the virtual camera's axis, which is only a
  // heuristic there: they rely on beams alone.
  bool hidden_by_coverage(Loop& loop, int i) {
    if (view_.parent >= 0) return false;
    const Piece& p = pieces_[i];
    const double near = p.nearest - p.depth_margin;
    return for_cells(loop, p, [&](std::size_t c) { return cell_covered_[c] && cell_farthest_[c] < near; });
  }

  // Calls visit(cell) for the grid cells of the loop's box that piece p's
  // box meets, while it returns true; false if some call did. (Tiles are
  // made of whole cells: loops on several threads touch cells of their own.)
  template <class Visit>
  bool for_cells(const Loop& loop, const Piece& p, const Visit& visit) const {
    const ConstructionGrid& grid = map_.grid();
    const ConstructionGrid::Cell& b = loop.box;
    return grid.for_cells(std::max(p.x0, b.x0), std::max(p.y0, b.y0), std::min(p.x1, b.x1), std::min(p.y1, b.y1),
                          [&](std::size_t c) {
                            const ConstructionGrid::Cell& cell = grid.cells()[c];
                            if (cell.x0 < b.x0 || cell.x1 > b.x1 || cell.y0 < b.y0 || cell.y1 > b.y1) return true;
                            return visit(c);
                          });
  }

  // Does the convex polygon hold the cell (its corners, doubles)? Polygons
  // of more than kMaxHolder corners are said not to: coverage is only a
  // shortcut, and each cell would cost a test per corner.
  static constexpr std::size_t kMaxHolder = 64;
  static bool holds(const std::vector<ExactPoint2>& polygon, const ConstructionGrid::Cell& cell) {
    if (polygon.size() > kMaxHolder) return false;
    const bool ccw = CGAL::orientation(polygon[0], polygon[1], polygon[2]) == CGAL::LEFT_TURN;
    const ExactPoint2 corners[4] = {{cell.x0, cell.y0}, {cell.x1, cell.y0}, {cell.x1, cell.y1}, {cell.x0, cell.y1}};
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const ExactPoint2 &a = polygon[k], &b = polygon[(k + 1) % polygon.size()];
      for (const ExactPoint2& c : corners) {
        const CGAL::Orientation o = CGAL::orientation(a, b, c);
        if (o == (ccw ? CGAL::RIGHT_TURN : CGAL::LEFT_TURN)) return false;
      }
    }
    return true;
  }

  // Step 4: paint a piece, comparing depths exactly along sight lines.
  // A view's pieces are painted in one batch once its loop is done
  // (ImageMap::paint_batch: one sweep for their edges): the same map as
  // painting each in turn.
  void paint(Loop& loop, int i) {
    if (!ensure_screen(loop, i)) return;
    const Piece& p = pieces_[i];
    loop.alive[std::size_t(i)] = 0;
    ++loop.stats.painted;
    if (view_.parent < 0)
      for_cells(loop, p, [&](std::size_t c) {
        cell_farthest_[c] = std::max(cell_farthest_[c], p.farthest + p.depth_margin);
        const ConstructionGrid::Cell& cell = map_.grid().cells()[c];
        if (!cell_covered_[c] && p.x0 <= cell.x0 && p.y0 <= cell.y0 && p.x1 >= cell.x1 && p.y1 >= cell.y1)
          cell_covered_[c] = holds(p.screen, cell);
        return true;
      });
    loop.batch.push_back(i);
  }

  // Paints the pieces `batch` into the map, in one batch or (`tiles`: per
  // tile, the places in `batch` of the pieces painted there, in order) in
  // the map's tiles.
  void flush(const std::vector<int>& batch, const std::vector<std::vector<std::size_t>>* tiles) {
    if (batch.empty()) return;
    std::vector<std::vector<ExactPoint2>> polygons;
    polygons.reserve(batch.size());
    for (const int i : batch) polygons.push_back(pieces_[i].screen);
    // The comparisons may run on several threads at once (tiles of the
    // map): labels are made before, each beam once.
    std::vector<int> label(batch.size());
    for (std::size_t k = 0; k < batch.size(); ++k) label[k] = label_of(pieces_[batch[k]].face);
    std::vector<std::unique_ptr<Beam>> beams(batch.size());
    std::vector<std::once_flag> beam_made(batch.size());
    const ImageMap::BatchCompare compare = [&](std::size_t k, int existing) {
      const int i = batch[k];
      ImageMap::Comparison c;
      c.label = label[k];
      if (existing == view_.target()) return c;  // nearer
      const Label& other = labels_[existing];
      if (existing < 0 || other.parent != view_.parent || other.event != view_.event) {
        c.kind = ImageMap::Comparison::farther;  // another view's: not ours to paint
        return c;
      }
      // The painter's test, exact on the scene's doubles: a face wholly on
      // the apex side of this piece's plane is nearer wherever both are
      // seen, one wholly beyond it farther; only a face across the plane
      // needs the line of equal depth.
      const Piece& p = pieces_[i];
      std::call_once(beam_made[k], [&] { beams[k] = std::make_unique<Beam>(camera_, p.corners); });
      const Face& of = scene_.faces[other.face];
      thread_local std::vector<Vec3> corners;
      corners.clear();
      for (std::uint32_t n = 0; n < of.corner_count; ++n) corners.push_back(scene_.corner(of, n));
      const DepthSide side = beams[k]->depth_of(corners.data(), of.corner_count);
      if (side == DepthSide::on) {
        // Same plane: the contract's tie rule, lowest source index.
        c.kind = source(i) < of.source ? ImageMap::Comparison::nearer : ImageMap::Comparison::farther;
        return c;
      }
      if (side != DepthSide::straddles) {
        c.kind = side == DepthSide::back ? ImageMap::Comparison::nearer : ImageMap::Comparison::farther;
        return c;
      }
      bool coplanar = false;
      c.nearer_where = nearer_where(p.face, other.face, coplanar);
      c.kind = ImageMap::kind_over(p.screen, c.nearer_where);
      return c;
    };
    if (tiles) map_.paint_tiles(polygons, *tiles, compare);
    else map_.paint_batch(polygons, compare);
  }

  // D(s) > 0 where face `mine` is nearer than face `other` along the sight
  // line through screen point s: t_mine < t_other with t = a(s) / b(s),
  // D = sign(b_m b_o) (a_o b_m - a_m b_o), affine in s because one of a, b
  // is constant (a for perspective, b for orthographic). `coplanar`: D = 0.
  ScreenAffine nearer_where(int mine_face, int other_face, bool& coplanar) {
    const CameraFrame::Hit& mine = plane(mine_face).hit;
    const CameraFrame::Hit& other = plane(other_face).hit;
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
    d = view_.constructions.affine(d);
    // A coefficient the intervals show nonzero settles it without the exact
    // zeros (a line of equal depth parallel to a screen axis has one).
    auto surely_nonzero = [](const ExactFT& v) {
      const auto i = CGAL::to_interval(v);
      return i.first > 0 || i.second < 0;
    };
    coplanar = !surely_nonzero(d.a) && !surely_nonzero(d.b) && !surely_nonzero(d.c) && CGAL::is_zero(d.a) &&
               CGAL::is_zero(d.b) && CGAL::is_zero(d.c);
    return d;
  }

  // Is piece q nearer than piece p somewhere both project to? The common
  // part of their (convex) projections, and the sign of the depth
  // difference at its corners; in doubles, as the loop's other tests (see
  // overlap): a difference within 1e-9 of its terms counts as none.
  // `a`, `b`: q's and p's projections rounded.
  bool in_front(const Piece& q, const Polygon2& a, const Piece& p, const Polygon2& b) {
    const Polygon2 common = clip_to_convex(a, b);
    if (common.size() < 3) return false;
    double area = 0;
    for (std::size_t k = 1; k + 1 < common.size(); ++k) area += cross(common[0], common[k], common[k + 1]);
    if (std::fabs(area) <= contact(a, b)) return false;
    bool coplanar = false;
    const ScreenAffine d = nearer_where(q.face, p.face, coplanar);
    if (coplanar) return scene_.faces[q.face].source < scene_.faces[p.face].source;
    const double da = CGAL::to_double(d.a), db = CGAL::to_double(d.b), dc = CGAL::to_double(d.c);
    for (const auto& v : common) {
      const double value = da * v.x + db * v.y + dc;
      if (value > 1e-9 * (std::fabs(da * v.x) + std::fabs(db * v.y) + std::fabs(dc))) return true;
    }
    return false;
  }

  const Scene& scene_;
  View view_;
  const CameraFrame& camera_;
  ImageMap& map_;
  LabelTable& labels_;
  VisibilityStats& stats_;
  bool quiet_;
  int threads_;
  std::mutex planes_mutex_, screen_mutex_;
  std::unique_ptr<std::once_flag[]> projected_;  // per piece: its pending projection made (once, on any thread)
  std::unordered_map<int, FacePlane> planes_;
  std::vector<Piece> pieces_;
  std::vector<int> order_;
  std::vector<std::vector<int>> bins_;
  int bins_x_ = 1, bins_y_ = 1;
  double bin_w_ = 1, bin_h_ = 1;
  mutable BoxCuts screen_cuts_;  // neighbouring pieces cut by the screen share their cut points
  // Per construction-grid cell: the farthest depth painted there (plus its
  // margin), and whether one painted piece holds the whole cell.
  std::vector<double> cell_farthest_;
  std::vector<char> cell_covered_;
};

const Material& material_of(const Scene& scene, int face) {
  return scene.material(scene.faces[face]);
}

// The views, front to back: the eye's, then through every mirror or
// refracting face that shows, up to the depth limit; then the shadows.
class Effects {
 public:
  Effects(const SceneMap& scene_map, int width, int height, DirectVisibility& out, bool quiet, int threads)
      : scene_map_(scene_map),
        scene_(scene_map.scene()),
        out_(out),
        lights_(scene_.lights.size()),
        quiet_(quiet),
        threads_(threads) {
    const Scene& scene = scene_;
    View eye{CameraFrame(scene.camera, width, height), Constructions(out.kernel, width, height)};
    views_.emplace(-1, eye);
    queue_.push_back(std::move(eye));
  }

  void run() {
    for (std::size_t k = 0; k < queue_.size(); ++k) {
      View view = queue_[k];
      Pipeline pipeline(scene_, out_.map, out_.labels, view, out_.stats, quiet_, threads_);
      pipeline.run();
      ++out_.stats.views;
      for (const auto& w : pipeline.secondary_windows()) {
        if (view.depth >= scene_.max_depth) continue;  // truncated
        queue_.push_back(secondary(view, w.face, w.label, w.screen));
        out_.followed.insert(w.label);
      }
    }
    const auto t = Clock::now();
    if (lights_ > 0 && out_.shadows) shadows();
    out_.stats.seconds_shadows = since(t);
  }

 private:
  View secondary(const View& parent, int face, int label, const std::vector<ExactPoint2>& window) {
    const Face& f = scene_.faces[face];
    const Material& m = material_of(scene_, face);
    const ExactPoint3 at = exact(scene_.corner(f, 0));
    const ExactVector3 n = fan_normal(scene_, f);
    const Apex apex = parent.camera.apex();
    const int apex_side = apex.orthographic ? int(CGAL::sign(-(n * apex.direction))) : int(CGAL::sign(n * (apex.point - at)));
    const bool reflect = m.reflect > 0;
    if (reflect && m.transmit > 0) out_.untransmitted.insert(label);
    // Reflection: distances to the plane change sign, what is seen lies on
    // the eye's side. Refraction (Heckbert's virtual eye): the eye moves to
    // k = n_to / n_from times its distance, what is seen lies beyond.
    const ExactFT k = apex_side > 0 ? ExactFT(m.ior) : ExactFT(1) / ExactFT(m.ior);
    View v{parent.camera.through(n, at, reflect ? ExactFT(-1) : 1 / k), parent.constructions};
    v.parent = label;
    v.event = reflect ? PathEvent::reflect : PathEvent::refract;
    v.depth = parent.depth + 1;
    v.through_n = (reflect ? apex_side : -apex_side) > 0 ? n : -n;
    v.through_at = at;
    v.window = window;
    views_.emplace(label, v);
    return v;
  }

  // Shadows of every light on every face some path meets, as the thesis
  // does: per face, the light as apex and the face as screen; the polygons
  // are computed once per face and light (a face seen again through a
  // mirror reuses them), projected into each view and painted over the
  // labels of that face in that view.
  void shadows() {
    LabelTable& labels = out_.labels;
    std::set<int> bases;
    for (const int l : out_.map.labels())
      if (l >= 0)
        for (const int a : labels.chain(l)) bases.insert(labels.base(a));
    // Lights on the side of a face not seen, or hidden from the whole face
    // by one occluder: the face is in their shadow, a relabelling without
    // geometry, done for all at once; the other shadows are painted.
    std::map<int, std::vector<std::size_t>> behind;
    std::vector<std::pair<int, std::size_t>> cast;
    std::vector<std::pair<int, std::size_t>> lit_from;  // (face label, light) with the light on the viewed side
    for (const int b : bases) {
      const Face& face = scene_.faces[labels[b].face];
      const Apex apex = views_.at(labels[b].parent).camera.apex();
      const int viewed = apex.orthographic ? plane_side_toward(scene_, face, -apex.direction)
                                           : plane_side(scene_, face, apex.point);
      for (std::size_t i = 0; i < lights_; ++i)
        if (plane_side(scene_, face, exact(scene_.lights[i].position)) != viewed) behind[b].push_back(i);
        else lit_from.emplace_back(b, i);
    }
    // Per light: faces of closed solids turned away from it block nothing
    // that their solid's other faces do not (SceneMap::solid_around).
    std::vector<std::vector<char>> turned(lights_, std::vector<char>(scene_.faces.size()));
    for (std::size_t i = 0; i < lights_; ++i)
      for (std::size_t g = 0; g < scene_.faces.size(); ++g) {
        const Vec3& light = scene_.lights[i].position;
        turned[i][g] = side_of(scene_, scene_.faces[g], light) <= 0 && scene_map_.solid_around(int(g), light);
      }
    // Each face's shadow from each light (once, whatever the views that
    // show it), on every thread: a face's work reads the scene only.
    std::map<std::pair<int, std::size_t>, std::size_t> job_of;  // (scene face, light) -> its job
    std::vector<std::pair<int, std::size_t>> jobs;
    for (const auto& [b, i] : lit_from)
      if (job_of.emplace(std::make_pair(labels[b].face, i), jobs.size()).second) jobs.emplace_back(labels[b].face, i);
    const SceneGrid grid(scene_);
    std::vector<EdgeCuts> edge_cuts(lights_);
    std::vector<FaceShadow> shadow(jobs.size());
    struct alignas(64) WorkerStats {  // per thread, on cache lines of its own: counted into all the time
      ShadowStats counts;
    };
    std::vector<WorkerStats> stats(std::size_t(std::max(1, threads_)));
    {
      Progress occluders("shadows: occluders", "faces and lights", jobs.size(), quiet_);
      parallel_for(jobs.size(), threads_, [&](std::size_t j, std::size_t worker) {
        const auto [f, i] = jobs[j];
        shadow[j] = shadow_of(grid, f, scene_.lights[i].position, stats[worker].counts,
                              [&, i = i](int g) { return turned[i][std::size_t(g)] != 0; }, edge_cuts[i]);
        occluders.advance();
      });
    }
    for (const WorkerStats& s : stats) out_.shadow += s.counts;
    for (const auto& [b, i] : lit_from) {
      const FaceShadow& s = shadow[job_of.at({labels[b].face, i})];
      if (s.covered) behind[b].push_back(i);
      else if (!s.polygons.empty()) cast.emplace_back(b, i);
    }
    if (!behind.empty())
      out_.map.relabel([&](int l) {
        if (l < 0) return l;
        for (const int a : labels.chain(l)) {
          const auto it = behind.find(labels.base(a));
          if (it == behind.end()) continue;
          for (const std::size_t i : it->second) {
            const int nl = labels.with_light_off(l, it->first, i, lights_);
            if (nl >= 0) l = nl;
          }
        }
        return l;
      });
    // Where each face shows (boxes of the map's faces, by base label): a
    // shadow polygon falling nowhere near is not painted.
    std::map<int, std::vector<ImageMap::LabelBox>> shows;
    if (!cast.empty())
      for (const auto& box : out_.map.label_boxes())
        if (box.label >= 0)
          for (const int a : labels.chain(box.label)) shows[labels.base(a)].push_back(box);
    for (const auto& [b, i] : cast) shows[b];  // every entry made before the threads read them
    // Shadow polygons of one face and light overlap (one per occluder): they
    // are joined first, each face and light in a map of their own (on
    // every thread), into disjoint regions, which are painted with every
    // other face's in one batch: turning one light off over one face's
    // labels commutes with every other such paint.
    std::vector<std::vector<ImageMap::Ring>> shapes(cast.size());
    // Cut points' projections per view, by the 3D point's identity: shadows
    // on neighbouring faces share the points where they cross their edge.
    std::map<int, CutPoints> cut_projections;
    for (const auto& [b, i] : cast) cut_projections[labels[b].parent];
    std::atomic<std::size_t> culled{0}, unions{0};
    {
      Progress joining("shadows: joining", "faces and lights", cast.size(), quiet_);
      parallel_for(cast.size(), threads_, [&](std::size_t k) {
        const auto [b, i] = cast[k];
        const View& view = views_.at(labels[b].parent);
        const std::vector<ImageMap::LabelBox>& where = shows.at(b);
        ShadowPoints shared;
        BoxCuts screen_cuts;
        CutPoints& shared_cuts = cut_projections.at(labels[b].parent);
        std::vector<ImageMap::Ring> screens;
        for (const auto& polygon : shadow[job_of.at({labels[b].face, i})].polygons) {
          ImageMap::Ring screen = project(view, polygon, scene_.lights[i].position, shared, shared_cuts, screen_cuts);
          if (screen.points.empty()) continue;
          double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
          for (const auto& p : screen.points) {
            const auto ix = CGAL::to_interval(p.x()), iy = CGAL::to_interval(p.y());
            x0 = std::min(x0, ix.first), x1 = std::max(x1, ix.second);
            y0 = std::min(y0, iy.first), y1 = std::max(y1, iy.second);
          }
          const bool near_face = std::any_of(where.begin(), where.end(), [&](const ImageMap::LabelBox& w) {
            return w.x0 <= x1 && x0 <= w.x1 && w.y0 <= y1 && y0 <= w.y1;
          });
          if (!near_face) {
            ++culled;
            continue;
          }
          screens.push_back(std::move(screen));
        }
        if (!screens.empty()) shapes[k] = ImageMap::union_of(screens, view.camera.width(), view.camera.height());
        unions += screens.size() > 1;
        joining.advance();
      });
    }
    out_.shadow.culled += culled;
    out_.shadow.unions += unions;
    std::vector<std::vector<ImageMap::Ring>> painted;
    std::vector<std::pair<int, std::size_t>> painted_of;  // (face label, light) per shape
    for (std::size_t k = 0; k < cast.size(); ++k)
      if (!shapes[k].empty()) {
        painted.push_back(std::move(shapes[k]));
        painted_of.push_back(cast[k]);
      }
    out_.map.paint_shapes(painted, [&](std::size_t k, int existing) {
      ImageMap::Comparison c;
      const auto [b, i] = painted_of[k];
      const int nl = existing < 0 ? -1 : labels.with_light_off(existing, b, i, lights_);
      c.label = nl < 0 ? existing : nl;
      if (nl < 0) c.kind = ImageMap::Comparison::farther;
      return c;
    });
  }

  // A 3D polygon on a face seen in `view`, as the view shows it: cut where
  // the view's sight lines begin, projected, cut by the screen.
  // Occluder corners' shadows on one face from one light, as one view
  // shows them: computed once, so that the polygons of neighbouring
  // occluders share their corners' exact values (see View::projected).
  using ShadowPoints = std::unordered_map<PointKey, ExactPoint2, PointKeyHash>;
  // By the 3D point's identity; read and written by every thread.
  struct CutPoints {
    std::mutex mutex;
    std::unordered_map<std::ptrdiff_t, ExactPoint2> points;
  };

  // Each edge that lies along an edge of the receiving piece (its two ends
  // on that edge's side plane) gets the line of that edge's segment in the
  // map (when the map has one), so that it and the edge meet with no exact
  // evaluation; other edges get none.
  ImageMap::Ring project(const View& view, const ShadowPolygon& polygon, const Vec3& light, ShadowPoints& shared,
                         CutPoints& shared_cuts, BoxCuts& screen_cuts) const {
    // Homogeneous corners (n, d > 0): the cut is linear in them.
    struct H {
      ExactVector3 n;
      ExactFT d;
      const ShadowCorner* corner;  // null once cut
    };
    std::vector<H> corners;
    const ExactPoint3 l = exact(light);
    for (std::size_t k = 0; k < polygon.corners.size(); ++k) {
      H h{ExactVector3(0, 0, 0), 0, &polygon.corners[k]};
      polygon.shadow(k, l, h.n, h.d);
      corners.push_back(h);
    }
    const ExactFT near(scene_.camera.near);
    auto kept = [&](const H& h) {
      return view.parent < 0 ? view.camera.depth(h.n, h.d) - near * h.d
                             : view.through_n * (h.n - (view.through_at - CGAL::ORIGIN) * h.d);
    };
    std::vector<H> cut;
    const std::size_t m = corners.size();
    for (std::size_t k = 0; k < m; ++k) {
      const H& a = corners[k];
      const H& b = corners[(k + 1) % m];
      const ExactFT va = kept(a), vb = kept(b);
      if (va >= 0) cut.push_back(a);
      if ((va > 0 && vb < 0) || (va < 0 && vb > 0)) {
        const ExactFT t = va / (va - vb);
        cut.push_back({a.n + (b.n - a.n) * t, a.d + (b.d - a.d) * t, nullptr});
      }
    }
    if (cut.size() < 3) return {};
    std::vector<ExactPoint2> screen;
    screen.reserve(cut.size());
    for (const H& h : cut)
      if (h.corner && h.corner->on_plane) {
        screen.push_back(view.projected(h.corner->original));
      } else if (h.corner && h.corner->scene_point) {
        auto it = shared.find(PointKey(h.corner->original));
        if (it == shared.end())
          it = shared.emplace(PointKey(h.corner->original), view.constructions.point(view.camera.project(h.n, h.d)))
                   .first;
        screen.push_back(it->second);
      } else if (h.corner) {  // a cut point, one object for every polygon it is a corner of
        const std::lock_guard<std::mutex> lock(shared_cuts.mutex);
        auto it = shared_cuts.points.find(h.corner->point.rep().id());
        if (it == shared_cuts.points.end())
          it = shared_cuts.points
                   .emplace(h.corner->point.rep().id(), view.constructions.point(view.camera.project(h.n, h.d)))
                   .first;
        screen.push_back(it->second);
      } else {
        screen.push_back(view.constructions.point(view.camera.project(h.n, h.d)));
      }
    // The lines of the edges along the piece's edges, by their ends' identities.
    // (With the fast kernel's rounded points, nothing is known to be on a line.)
    std::map<std::pair<std::ptrdiff_t, std::ptrdiff_t>, ImageMap::Line> along;
    const std::size_t n = polygon.piece.size();
    for (std::size_t k = 0; k < cut.size() && !view.constructions.fast(); ++k) {
      const H &a = cut[k], &b = cut[(k + 1) % cut.size()];
      if (!a.corner || !b.corner) continue;
      const std::uint32_t common = a.corner->planes & b.corner->planes & ~1u;
      for (std::size_t e = 0; e < n; ++e)
        if ((common & (1u << (1 + e))) && (polygon.piece_on_plane >> e & 1u) &&
            (polygon.piece_on_plane >> ((e + 1) % n) & 1u)) {
          // Only projections the view made (a corner behind the eye has none).
          const ExactPoint2 *pa = view.projected_if_made(polygon.piece[e]),
                            *pb = view.projected_if_made(polygon.piece[(e + 1) % n]);
          const auto line = pa && pb ? out_.map.line_of(*pa, *pb) : std::nullopt;
          if (line) along.emplace(std::make_pair(screen[k].rep().id(), screen[(k + 1) % cut.size()].rep().id()), *line);
          break;
        }
    }
    // `along` is keyed by identities: the points it names stay alive (in
    // `before`) while it is read, so that no new point takes one over.
    const std::vector<ExactPoint2> before = screen;
    screen = view.constructions.polygon(clean(clip_to_box(std::move(screen), 0, 0, view.camera.width(),
                                                          view.camera.height(), &screen_cuts)));
    ImageMap::Ring ring{std::move(screen), {}};
    if (along.empty() || ring.points.empty()) return ring;
    for (std::size_t k = 0; k < ring.points.size(); ++k) {
      const auto it = along.find({ring.points[k].rep().id(), ring.points[(k + 1) % ring.points.size()].rep().id()});
      ring.lines.push_back(it == along.end() ? std::nullopt : std::optional<ImageMap::Line>(it->second));
    }
    return ring;
  }

  const SceneMap& scene_map_;
  const Scene& scene_;
  DirectVisibility& out_;
  std::size_t lights_;
  bool quiet_;
  int threads_;
  std::map<int, View> views_;  // by the label they are seen through
  std::vector<View> queue_;
};

// The path of a label, from the eye outwards (docs/map-format.md).
std::vector<PathElement> path_of(const Scene& scene, DirectVisibility& vis, int label) {
  std::vector<PathElement> path;
  if (label < 0) return path;
  for (const int l : vis.labels.chain(label)) {
    const Label& info = vis.labels[l];
    const Face& face = scene.faces[info.face];
    PathElement e;
    e.face = face.source;
    e.object = scene.objects[face.object].name;
    e.event = info.event;
    if (vis.shadows) {
      std::vector<double> lit(scene.lights.size(), 1.0);
      for (std::size_t i = 0; i < info.unlit.size() && i < lit.size(); ++i)
        if (info.unlit[i]) lit[i] = 0.0;
      e.lit = std::move(lit);
    }
    path.push_back(std::move(e));
  }
  // Sight lines not followed: the last face's (the depth limit), and the
  // transmitted branch of a face that also reflects.
  const std::vector<int> chain = vis.labels.chain(label);
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const int base = vis.labels.base(chain[k]);
    const Material& m = material_of(scene, vis.labels[chain[k]].face);
    const bool last = k + 1 == chain.size();
    path[k].truncated = vis.untransmitted.count(base) > 0 ||
                        (last && (m.reflect > 0 || m.transmit > 0) && !vis.followed.count(base));
  }
  return path;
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
          {"culled_by_coverage", double(culled_by_coverage)},
          {"swaps", double(swaps)},
          {"cycles", double(cycles)},
          {"painted", double(painted)},
          {"cut_segments", double(map.cut_segments)},
          {"depth_splits", double(map.depth_splits)},
          {"faces_relabelled", double(map.faces_relabelled)},
          {"edges_removed", double(map.edges_removed)},
          {"paint_batches", double(map.batches)},
          {"located_points", double(map.located_points)},
          {"located_faces_visited", double(map.located_faces_visited)},
          {"located_edges_tested", double(map.located_edges_tested)},
          {"seconds_prepare", seconds_prepare},
          {"seconds_order", seconds_order},
          {"views", double(views)},
          {"seconds_paint", seconds_paint},
          {"seconds_shadows", seconds_shadows},
          {"seconds_output", seconds_output}};
}

DirectVisibility compute_direct_visibility(const SceneMap& scene, int width, int height,
                                           const VisibilityOptions& options) {
  DirectVisibility out(ImageMap(width, height), LabelTable(scene.scene().faces.size()));
  out.kernel = options.kernel;
  out.shadows = options.shadows;
  out.crease_angle = options.crease_angle;
  out.map.set_threads(options.threads);
  Effects(scene, width, height, out, options.quiet, options.threads).run();
  return out;
}

std::vector<double> direct_areas(const Scene& scene, const DirectVisibility& visibility) {
  std::vector<double> area(std::size_t(scene.source_count), 0.0);
  for (const auto& [label, a] : visibility.map.face_areas())
    if (label >= 0) area[std::size_t(scene.faces[std::size_t(visibility.labels[visibility.labels.chain(label).front()].face)].source)] += a;
  return area;
}

MapData direct_map_data(const SceneMap& scene_map, DirectVisibility& visibility, int width, int height) {
  const auto start = Clock::now();
  const Scene& scene = scene_map.scene();
  ImageMap& map = visibility.map;
  // Regions are maximal: faces with the same path merge (pieces of a split
  // non-planar polygon share a source index).
  std::map<std::string, long> path_ids;
  std::map<int, long> key_of;
  auto path_key = [&](int label) -> long {
    if (label < 0) return -1;
    auto it = key_of.find(label);
    if (it != key_of.end()) return it->second;
    std::string text;
    for (const auto& e : path_of(scene, visibility, label)) {
      text += std::to_string(e.face) + ':' + std::to_string(int(e.event)) + ':' + (e.truncated ? 't' : 'f');
      if (e.lit)
        for (double v : *e.lit) text += v > 0 ? '1' : '0';
      text += ';';
    }
    const long id = path_ids.emplace(text, long(path_ids.size())).first->second;
    return key_of.emplace(label, id).first->second;
  };
  // Regions thinner than the snap-rounding grid (2^-32 px) would round to
  // rings of zero area: they join a neighbour first (their area is below
  // what the written map resolves; `visible` takes areas from before).
  // The bound is a mean width of 2^-33 px (area below 2^-33 x perimeter):
  // a sliver wedge is then at most about 2^-31 px wide anywhere, within
  // the stability suite's 1e-9 px tolerance (2^-32 let stability seed 3741
  // move a 1.2e-9 px wide wedge to its neighbour).
  const std::size_t slivers = map.absorb_slivers(std::ldexp(1.0, -33));
  map.merge_equal(path_key);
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
    r.path = path_of(scene, visibility, face.label);
    // The first face's colour (docs/map-format.md): a mirror shows its own in flat shading.
    r.color = face.label < 0 ? scene.background
                             : material_of(scene, visibility.labels[visibility.labels.chain(face.label).front()].face).color;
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
  // Kinds follow the paths on the two sides (not which of a region's
  // labels the rounding kept): paths that differ only in which lights are
  // on meet at a `shadow` edge; paths that part after the eye, where they
  // part (`reflection`, `refraction`); else the eye's faces decide
  // (visible_edges.h).
  LabelTable& labels = visibility.labels;
  std::map<int, std::vector<std::pair<int, PathEvent>>> courses;  // by label: (source face, event) from the eye
  auto course = [&](int label) -> const std::vector<std::pair<int, PathEvent>>& {
    auto it = courses.find(label);
    if (it == courses.end()) {
      std::vector<std::pair<int, PathEvent>> c;
      for (const int l : labels.chain(label)) c.emplace_back(scene.faces[labels[l].face].source, labels[l].event);
      it = courses.emplace(label, std::move(c)).first;
    }
    return it->second;
  };
  std::vector<LabelledEdge> labelled;
  std::vector<std::optional<EdgeKind>> decided;
  auto eye_face = [&](int label) { return label < 0 ? label : labels[labels.chain(label).front()].face; };
  for (const auto& e : rounded.edges) {
    std::optional<EdgeKind> kind;
    if (e.left >= 0 && e.right >= 0) {
      const auto &a = course(e.left), &b = course(e.right);
      if (a == b) {
        kind = EdgeKind::shadow;
      } else {
        std::size_t k = 0;
        while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
        if (k > 0) {
          const PathEvent deeper = k < a.size() ? a[k].second : b[k].second;
          kind = deeper == PathEvent::refract ? EdgeKind::refraction : EdgeKind::reflection;
        }
      }
    }
    decided.push_back(kind);
    labelled.push_back({e.a, e.b, e.left < 0 ? e.left : eye_face(e.left), e.right < 0 ? e.right : eye_face(e.right)});
  }
  const CameraFrame camera(scene.camera, width, height);
  std::vector<std::optional<EdgeKind>> kinds =
      edge_kinds(scene_map, camera, labelled, visibility.crease_angle);
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (decided[i]) kinds[i] = *decided[i];
  std::vector<MapEdge> edges;
  std::size_t smooth = 0;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    const glm::dvec2 a = labelled[i].a, b = labelled[i].b;
    const auto side = [&](const glm::dvec2& p, const glm::dvec2& q) {
      const auto it = left_of.find({{p.x, p.y}, {q.x, q.y}});
      return it == left_of.end() ? -1 : it->second;
    };
    // Contract: left/right looking from a to b on screen with y down, the
    // mirror image of the y-up "left" of the rings.
    const int left = side(b, a), right = side(a, b);
    if (!kinds[i]) {
      // A smooth mesh edge is no edge, unless light and shadow meet along it
      // (a smooth surface's terminator): then it is a shadow edge.
      const auto lit = [&](int region) {
        const auto& path = out.regions[std::size_t(region)].path;
        return path.empty() ? std::nullopt : path[0].lit;
      };
      if (left < 0 || right < 0 || lit(left) == lit(right)) {
        ++smooth;
        continue;
      }
      kinds[i] = EdgeKind::shadow;
    }
    edges.push_back({a, b, left, right, *kinds[i]});
  }
  out.edges = std::move(edges);
  out.crease_angle = visibility.crease_angle;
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
  out.stats.push_back({"slivers_absorbed", double(slivers)});
  out.stats.push_back({"smooth_edges", double(smooth)});  // below the crease angle: not listed
  out.stats.push_back({"light_beams", double(visibility.shadow.beams)});
  out.stats.push_back({"light_candidates", double(visibility.shadow.candidates)});
  out.stats.push_back({"shadow_polygons", double(visibility.shadow.polygons)});
  out.stats.push_back({"light_covered_pieces", double(visibility.shadow.covered)});
  out.stats.push_back({"shadow_polygons_culled", double(visibility.shadow.culled)});
  out.stats.push_back({"shadow_unions", double(visibility.shadow.unions)});
  out.stats.push_back({"shadow_occluders_redundant", double(visibility.shadow.redundant)});
  out.flags.push_back({"valid", map.is_valid() && gmap.is_valid()});
  out.flags.push_back({"exact_kernel", visibility.kernel == Kernel::exact});
  // Whether shadows were computed (paths then carry `lit`); a scene without
  // lights has none to compute.
  out.flags.push_back({"shadows", visibility.shadows && !scene.lights.empty()});
  return out;
}

}  // namespace faisceau
