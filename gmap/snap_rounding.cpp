// Snap rounding of an exact planar map (see snap_rounding.h).
//
// Method.
//  1. Grid. Coordinates are counted in grid units (multiples of g, int64).
//     A coordinate x goes to the i with (i - 1/2) g <= x < (i + 1/2) g: the
//     interval approximation decides nearly always, exact comparisons with
//     the two bounds (doubles, exact) otherwise. The pixel of a vertex is
//     *hot*.
//  2. Hot pixels are sorted into square buckets of 2^s grid units, s chosen
//     so that a bucket holds about two hot pixels on average, and hashed.
//  3. For each edge, the buckets within a few grid units of it are walked
//     (column by column along the edge's major axis), and each hot pixel
//     found there, but the edge's own end pixels, is tested against the
//     edge: first with interval arithmetic (bounding boxes, then the four
//     corners of the closed pixel strictly on one side of the edge's line),
//     which rejects nearly all; the rest exactly (Epeck: the segment's
//     intersection with the closed square, then whether it lies entirely on
//     the square's excluded right or top side). Edges whose two ends share a
//     pixel collapse.
//  4. Each edge becomes the polyline through its hot pixels' centres, sorted
//     along the edge. Along a segment the pixel indices are monotone in x and
//     in y, so sorting by (sx i, sy j) lexicographically, with sx, sy the
//     signs of the rounded end points' differences, is the order along the
//     segment, without any construction.
//  5. The polylines' segments (fragments) are deduplicated. Several exact
//     edges may snap onto one fragment (a collapsed sliver between them):
//     they then form a stack e_1 .. e_n from left to right with one face
//     between consecutive ones, so that the labels read L0 | L1 | .. | Ln
//     with e_k = (L_{k-1} on the left, L_k on the right). The outer labels
//     L0 and Ln follow from the multiset of (left, right) pairs alone: a
//     label's count as a left label minus its count as a right label is +1
//     for L0, -1 for Ln and 0 for all others; all 0 means L0 = Ln.
//  6. Fragments with the same label on both sides are dropped (faces of
//     equal label merge; collapsed islands vanish into their surroundings).
//  7. Snap-rounded fragments meet only at their end points (Hobby;
//     Guibas-Marimont), and none passes through a grid point inside it: a
//     segment meeting the pixels of two grid points meets the pixel of every
//     grid point between them, the half-open pixel being convex. So the
//     faces follow from the combinatorics alone: the fragments around each
//     vertex sorted by angle (exact, in integers), face boundaries traced
//     (next = the clockwise neighbour of the twin), counter-clockwise
//     boundaries (positive area, exact) are faces, the others holes, each
//     assigned to the face just left of its leftmost vertex (a ray shot in -x
//     over horizontal strips of fragments, compared exactly by orientations).
//     Every half-edge knows the label on its left, so faces are labelled
//     without a search; disagreements, and components that break Euler's
//     formula (which fragments crossing each other would), are counted
//     (label_conflicts, topology_errors) and asserted zero.
//  8. Boundaries are split at repeated vertices into simple rings, as in
//     ImageMap::faces(); vertices of degree 2 between collinear fragments
//     are left out of rings and edges.
#include "gmap/snap_rounding.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/intersections.h>

namespace faisceau {
namespace {

using i64 = std::int64_t;
using i128 = __int128;
using u32 = std::uint32_t;

struct GridPoint {
  i64 x, y;
  bool operator==(const GridPoint& o) const { return x == o.x && y == o.y; }
  bool operator!=(const GridPoint& o) const { return !(*this == o); }
  bool operator<(const GridPoint& o) const { return x < o.x || (x == o.x && y < o.y); }
};

// (b - a) x (c - a), exact: coordinates below 2^52 in magnitude.
int orientation(const GridPoint& a, const GridPoint& b, const GridPoint& c) {
  const i128 d = i128(b.x - a.x) * (c.y - a.y) - i128(b.y - a.y) * (c.x - a.x);
  return d > 0 ? 1 : d < 0 ? -1 : 0;
}

// Coordinates, in grid units, stay below 2^52 in magnitude: the pixel bounds
// (2 i +- 1) g / 2 are then exact doubles, and the integer predicates exact.
constexpr double kMaxUnits = 0x1p52;

class Grid {
 public:
  explicit Grid(double g) : g_(g), inv_(1 / g), half_(g / 2) {
    int e = 0;
    if (!(g > 0) || !std::isfinite(g) || std::frexp(g, &e) != 0.5)
      throw std::invalid_argument("snap_round: the grid spacing must be a positive power of two");
  }
  double inverse() const { return inv_; }
  // (i - 1/2) g, exact.
  double lower(i64 i) const { return double(2 * i - 1) * half_; }
  double coordinate(i64 i) const { return double(i) * g_; }

  // The i with (i - 1/2) g <= x < (i + 1/2) g, for x in [lo, hi] (grid
  // units; the exact value is asked for only when the interval straddles a
  // pixel border).
  template <class Exact>
  i64 round(double lo, double hi, const Exact& exact) const {
    if (!(std::fabs(lo) < kMaxUnits - 4 && std::fabs(hi) < kMaxUnits - 4))
      throw std::invalid_argument("snap_round: a coordinate is too large (or not finite) for the grid");
    i64 i = i64(std::floor(lo + 0.5));  // lo + 0.5 is exact below 2^52
    if (lo >= double(i) - 0.5 && hi < double(i) + 0.5) return i;
    const ExactFT x = exact();
    while (x < ExactFT(lower(i))) --i;
    while (!(x < ExactFT(lower(i + 1)))) ++i;
    return i;
  }

 private:
  double g_, inv_, half_;
};

// An input edge as the rounding sees it.
struct EdgeInfo {
  GridPoint pa, pb;           // the hot pixels of its ends
  double ax0, ax1, ay0, ay1;  // interval of a, grid units
  double bx0, bx1, by0, by1;  // interval of b, grid units
};

struct BucketKey {
  i64 x, y;
  bool operator==(const BucketKey& o) const { return x == o.x && y == o.y; }
};
struct BucketHash {
  std::size_t operator()(const BucketKey& k) const {
    std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ull ^ (std::uint64_t(k.y) + 0x632BE59BD9B4E019ull);
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    return std::size_t(h);
  }
};

// Hot pixels by bucket.
class HotPixels {
 public:
  explicit HotPixels(std::vector<GridPoint> pixels) : pixels_(std::move(pixels)) {
    std::sort(pixels_.begin(), pixels_.end());
    pixels_.erase(std::unique(pixels_.begin(), pixels_.end()), pixels_.end());
    if (!pixels_.empty()) {
      i64 y0 = pixels_.front().y, y1 = y0;
      for (const GridPoint& p : pixels_) {
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
      }
      const double area = (double(pixels_.back().x - pixels_.front().x) + 1) * (double(y1 - y0) + 1);
      const double side = std::sqrt(2 * area / double(pixels_.size()));
      shift_ = std::clamp(int(std::floor(std::log2(std::max(side, 1.0)))), 2, 60);
    }
    size_ = std::ldexp(1.0, shift_);
    std::stable_sort(pixels_.begin(), pixels_.end(), [&](const GridPoint& p, const GridPoint& q) {
      const BucketKey a = bucket(p), b = bucket(q);
      return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    buckets_.reserve(pixels_.size());
    for (std::size_t k = 0; k < pixels_.size();) {
      const BucketKey key = bucket(pixels_[k]);
      std::size_t end = k + 1;
      while (end < pixels_.size() && bucket(pixels_[end]) == key) ++end;
      buckets_.emplace(key, std::make_pair(u32(k), u32(end)));
      k = end;
    }
  }

  std::size_t size() const { return pixels_.size(); }
  const GridPoint& operator[](std::size_t k) const { return pixels_[k]; }
  double bucket_size() const { return size_; }
  // Floor division by 2^shift (arithmetic shift, as every supported
  // compiler does it, and C++20 requires).
  BucketKey bucket(const GridPoint& p) const { return {p.x >> shift_, p.y >> shift_}; }

  // The pixel indices [begin, end) in bucket (bx, by).
  std::pair<u32, u32> in_bucket(i64 bx, i64 by) const {
    const auto it = buckets_.find({bx, by});
    return it == buckets_.end() ? std::make_pair(0u, 0u) : it->second;
  }

 private:
  std::vector<GridPoint> pixels_;
  int shift_ = 2;
  double size_ = 4;
  std::unordered_map<BucketKey, std::pair<u32, u32>, BucketHash> buckets_;
};

// Calls visit(bx, by) once for every bucket meeting the segment u -> v
// (grid units) thickened by `margin` (in the max norm), and a few more.
template <class Visit>
void walk_buckets(double ux, double uy, double vx, double vy, double margin, double size, const Visit& visit) {
  const bool swapped = std::fabs(vy - uy) > std::fabs(vx - ux);
  if (swapped) {
    std::swap(ux, uy);
    std::swap(vx, vy);
  }
  if (ux > vx) {
    std::swap(ux, vx);
    std::swap(uy, vy);
  }
  const double slope = vx > ux ? (vy - uy) / (vx - ux) : 0.0;
  const i64 c0 = i64(std::floor((ux - margin) / size)), c1 = i64(std::floor((vx + margin) / size));
  for (i64 c = c0; c <= c1; ++c) {
    const double xa = std::clamp(double(c) * size - margin, ux, vx);
    const double xb = std::clamp(double(c + 1) * size + margin, ux, vx);
    const double ya = uy + (xa - ux) * slope, yb = uy + (xb - ux) * slope;
    const i64 r0 = i64(std::floor((std::min(ya, yb) - margin) / size));
    const i64 r1 = i64(std::floor((std::max(ya, yb) + margin) / size));
    for (i64 r = r0; r <= r1; ++r) swapped ? visit(r, c) : visit(c, r);
  }
}

using Interval = CGAL::Interval_nt<false>;  // under Protect_FPU_rounding

// False when intervals prove that segment e misses the closed pixel of p
// (grid units; the caller holds the rounding mode upwards).
bool may_meet(const EdgeInfo& e, const GridPoint& p) {
  const double px = double(p.x), py = double(p.y);
  if (std::max(e.ax1, e.bx1) < px - 0.5 || std::min(e.ax0, e.bx0) > px + 0.5) return false;
  if (std::max(e.ay1, e.by1) < py - 0.5 || std::min(e.ay0, e.by0) > py + 0.5) return false;
  const Interval ax(e.ax0, e.ax1), ay(e.ay0, e.ay1), bx(e.bx0, e.bx1), by(e.by0, e.by1);
  const Interval dx = bx - ax, dy = by - ay;
  const Interval cross = dx * (Interval(py) - ay) - dy * (Interval(px) - ax);
  // The pixel's corners reach (|dx| + |dy|) / 2 from its centre along the
  // (unnormalised) normal of the line.
  const double reach = ((CGAL::abs(dx) + CGAL::abs(dy)) * Interval(0.5)).sup();
  return !(cross.inf() > reach || cross.sup() < -reach);
}

// Whether segment [a, b] meets the half-open pixel of p, exactly.
bool meets(const ExactPoint2& a, const ExactPoint2& b, const GridPoint& p, const Grid& grid) {
  const double x0 = grid.lower(p.x), x1 = grid.lower(p.x + 1);
  const double y0 = grid.lower(p.y), y1 = grid.lower(p.y + 1);
  const Exact::Iso_rectangle_2 box(ExactPoint2(x0, y0), ExactPoint2(x1, y1));
  const Exact::Segment_2 s(a, b);
  if (!CGAL::do_intersect(s, box)) return false;
  const auto hit = CGAL::intersection(s, box);
  if (!hit) return false;
  if (const ExactPoint2* q = boost::get<ExactPoint2>(&*hit)) return q->x() < x1 && q->y() < y1;
  const Exact::Segment_2* t = boost::get<Exact::Segment_2>(&*hit);
  if (t == nullptr) return false;
  const ExactPoint2 &q = t->source(), &r = t->target();
  // A piece of positive length misses the half-open square only if it lies
  // on its right side or on its top side.
  return !((q.x() == x1 && r.x() == x1) || (q.y() == y1 && r.y() == y1));
}

// A rounded segment with its labels, oriented p < q.
struct Fragment {
  GridPoint p, q;
  int left, right;
};

// A distinct rounded segment with the labels on its outer sides (left of
// p -> q, right); `equal`: the stack only says both sides are equal.
struct Piece {
  GridPoint p, q;
  int left, right;
  bool equal, conflict;
};

// The outer labels of a stack of fragments (see the method, point 5).
Piece outer_labels(std::vector<Fragment>::const_iterator first, std::vector<Fragment>::const_iterator last) {
  Piece piece{first->p, first->q, first->left, first->right, false, false};
  if (last - first == 1) return piece;
  std::vector<std::pair<int, int>> balance;  // label, #left - #right
  auto add = [&](int label, int d) {
    for (auto& b : balance)
      if (b.first == label) {
        b.second += d;
        return;
      }
    balance.emplace_back(label, d);
  };
  for (auto f = first; f != last; ++f) {
    add(f->left, 1);
    add(f->right, -1);
  }
  int plus = 0, minus = 0, other = 0;
  for (const auto& b : balance) {
    if (b.second == 1) {
      ++plus;
      piece.left = b.first;
    } else if (b.second == -1) {
      ++minus;
      piece.right = b.first;
    } else if (b.second != 0) {
      ++other;
    }
  }
  if (plus == 0 && minus == 0 && other == 0) {
    piece.equal = true;
  } else if (!(plus == 1 && minus == 1 && other == 0)) {
    piece.conflict = true;
    piece.left = first->left;
    piece.right = first->right;
  }
  return piece;
}

constexpr u32 kNone = std::numeric_limits<u32>::max();

// The planar map of non-crossing segments between grid points: half-edges
// 2k (p -> q of segment k) and 2k + 1 (its twin), each with the label on its
// left; the faces are the cycles of `next`.
class PlanarMap {
 public:
  PlanarMap(const std::vector<Piece>& pieces, std::size_t keep_count, const std::vector<bool>& keep) {
    // Vertices, sorted.
    vertices_.reserve(2 * keep_count);
    for (std::size_t k = 0; k < pieces.size(); ++k)
      if (keep[k]) {
        vertices_.push_back(pieces[k].p);
        vertices_.push_back(pieces[k].q);
      }
    std::sort(vertices_.begin(), vertices_.end());
    vertices_.erase(std::unique(vertices_.begin(), vertices_.end()), vertices_.end());
    auto index = [&](const GridPoint& p) {
      return u32(std::lower_bound(vertices_.begin(), vertices_.end(), p) - vertices_.begin());
    };
    origin_.reserve(2 * keep_count);
    left_.reserve(2 * keep_count);
    for (std::size_t k = 0; k < pieces.size(); ++k)
      if (keep[k]) {
        origin_.push_back(index(pieces[k].p));
        origin_.push_back(index(pieces[k].q));
        left_.push_back(pieces[k].left);
        left_.push_back(pieces[k].right);
      }
    const std::size_t nh = origin_.size(), nv = vertices_.size();
    // Half-edges around each vertex, counter-clockwise from +x.
    first_out_.assign(nv + 1, 0);
    for (const u32 v : origin_) ++first_out_[v + 1];
    for (std::size_t v = 0; v < nv; ++v) first_out_[v + 1] += first_out_[v];
    around_.resize(nh);
    {
      std::vector<u32> fill(first_out_.begin(), first_out_.end() - 1);
      for (u32 h = 0; h < nh; ++h) around_[fill[origin_[h]]++] = h;
    }
    for (std::size_t v = 0; v < nv; ++v) {
      const GridPoint& o = vertices_[v];
      std::sort(around_.begin() + first_out_[v], around_.begin() + first_out_[v + 1], [&](u32 a, u32 b) {
        const GridPoint da{point(target(a)).x - o.x, point(target(a)).y - o.y};
        const GridPoint db{point(target(b)).x - o.x, point(target(b)).y - o.y};
        const bool ha = da.y < 0 || (da.y == 0 && da.x < 0), hb = db.y < 0 || (db.y == 0 && db.x < 0);
        if (ha != hb) return hb;
        return i128(da.x) * db.y - i128(da.y) * db.x > 0;
      });
    }
    position_.resize(nh);
    for (std::size_t v = 0; v < nv; ++v)
      for (u32 k = first_out_[v]; k < first_out_[v + 1]; ++k) position_[around_[k]] = k;
    // next(h): at h's target, the half-edge just clockwise of h's twin.
    next_.resize(nh);
    for (u32 h = 0; h < nh; ++h) {
      const u32 t = h ^ 1u, v = origin_[t];
      const u32 k = position_[t] == first_out_[v] ? first_out_[v + 1] - 1 : position_[t] - 1;
      next_[h] = around_[k];
    }
    // Cycles: area, leftmost vertex, label.
    cycle_.assign(nh, kNone);
    for (u32 h = 0; h < nh; ++h) {
      if (cycle_[h] != kNone) continue;
      const u32 c = u32(cycle_first_.size());
      cycle_first_.push_back(h);
      i128 twice = 0;
      u32 lowest = origin_[h];
      u32 e = h;
      do {
        cycle_[e] = c;
        const GridPoint &a = point(origin_[e]), &b = point(target(e));
        twice += i128(a.x) * b.y - i128(b.x) * a.y;
        lowest = std::min(lowest, origin_[e]);  // vertices are sorted: the lowest index is leftmost
        if (left_[e] != left_[h]) ++label_conflicts_;
        e = next_[e];
      } while (e != h);
      cycle_area_sign_.push_back(twice > 0 ? 1 : twice < 0 ? -1 : 0);
      cycle_leftmost_.push_back(lowest);
    }
    check_euler();
  }

  std::size_t half_edges() const { return origin_.size(); }
  std::size_t vertex_count() const { return vertices_.size(); }
  std::size_t cycles() const { return cycle_first_.size(); }
  const GridPoint& point(u32 v) const { return vertices_[v]; }
  u32 origin(u32 h) const { return origin_[h]; }
  u32 target(u32 h) const { return origin_[h ^ 1u]; }
  u32 next(u32 h) const { return next_[h]; }
  int left(u32 h) const { return left_[h]; }
  u32 cycle(u32 h) const { return cycle_[h]; }
  u32 cycle_first(u32 c) const { return cycle_first_[c]; }
  bool outer(u32 c) const { return cycle_area_sign_[c] > 0; }
  u32 degree(u32 v) const { return first_out_[v + 1] - first_out_[v]; }
  std::size_t label_conflicts() const { return label_conflicts_; }
  std::size_t topology_errors() const { return topology_errors_; }

  // Vertex v has two fragments, in line: it is left out of rings and edges.
  bool passing(u32 v) const {
    if (degree(v) != 2) return false;
    const u32 a = around_[first_out_[v]], b = around_[first_out_[v] + 1];
    return orientation(point(target(a)), point(v), point(target(b))) == 0;
  }
  // The other half-edge out of a passing vertex v, coming in by h.
  u32 straight_on(u32 h) const {
    const u32 v = target(h), a = around_[first_out_[v]], b = around_[first_out_[v] + 1];
    return a == (h ^ 1u) ? b : a;
  }

  // For every cycle, the cycle of the face it bounds: itself when it turns
  // counter-clockwise, else (a hole, or the outer boundary of the screen)
  // the outer cycle of the face around it, kNone for the unbounded face.
  std::vector<u32> faces_of_cycles() const {
    std::vector<u32> face(cycles(), kNone);
    std::vector<bool> done(cycles(), false);
    Strips strips(*this);
    std::vector<u32> chain;
    for (u32 c = 0; c < cycles(); ++c) {
      // Follow holes leftwards until a face (or nothing) is found.
      u32 d = c;
      chain.clear();
      u32 found = kNone;
      while (true) {
        if (done[d]) {
          found = face[d];
          break;
        }
        if (outer(d)) {
          found = d;
          break;
        }
        chain.push_back(d);
        const u32 h = strips.left_of(cycle_leftmost_[d]);
        if (h == kNone) {
          found = kNone;
          break;
        }
        d = cycle(h);
      }
      for (const u32 e : chain) {
        face[e] = found;
        done[e] = true;
      }
      if (outer(c)) {
        face[c] = c;
        done[c] = true;
      }
    }
    return face;
  }

 private:
  // Fragments by horizontal strip, for shooting rays in -x.
  class Strips {
   public:
    explicit Strips(const PlanarMap& m) : m_(m) {
      const std::size_t n = m.half_edges() / 2;
      if (n == 0) return;
      i64 y0 = m.point(0).y, y1 = y0;
      for (const GridPoint& p : m.vertices_) {
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
      }
      y0_ = y0;
      const i64 count = std::clamp<i64>(i64(std::sqrt(double(n))), 1, 4096);
      height_ = (y1 - y0) / count + 1;
      strips_ = std::size_t((y1 - y0) / height_ + 1);
      first_.assign(strips_ + 1, 0);
      auto range = [&](u32 k, std::size_t& a, std::size_t& b) {
        const i64 ya = m.point(m.origin(2 * k)).y, yb = m.point(m.target(2 * k)).y;
        a = strip(std::min(ya, yb));
        b = strip(std::max(ya, yb));
      };
      for (u32 k = 0; k < n; ++k) {
        std::size_t a, b;
        range(k, a, b);
        for (std::size_t s = a; s <= b; ++s) ++first_[s + 1];
      }
      for (std::size_t s = 0; s < strips_; ++s) first_[s + 1] += first_[s];
      members_.resize(first_[strips_]);
      std::vector<std::size_t> fill(first_.begin(), first_.end() - 1);
      for (u32 k = 0; k < n; ++k) {
        std::size_t a, b;
        range(k, a, b);
        for (std::size_t s = a; s <= b; ++s) members_[fill[s]++] = k;
      }
    }

    // The half-edge whose left face holds the points just left of vertex
    // v, which must be the leftmost vertex of its component; kNone when
    // nothing is there (the unbounded face).
    u32 left_of(u32 v) const {
      if (strips_ == 0) return kNone;
      const GridPoint& p = m_.point(v);
      // The best hit so far: a vertex, or the inside of a segment crossing
      // the line y = p.y (lower end s, upper end t).
      bool have = false, at_vertex = false;
      u32 best_vertex = kNone, best_segment = kNone;
      auto lower_upper = [&](u32 k, u32& s, u32& t) {
        s = m_.origin(2 * k);
        t = m_.target(2 * k);
        if (m_.point(s).y > m_.point(t).y) std::swap(s, t);
      };
      // x at y = p.y of candidate (vertex w) greater than of the best?
      auto vertex_beats = [&](u32 w) {
        if (!have) return true;
        if (at_vertex) return m_.point(w).x > m_.point(best_vertex).x;
        u32 s, t;
        lower_upper(best_segment, s, t);
        return orientation(m_.point(s), m_.point(t), m_.point(w)) < 0;  // right of an upward segment
      };
      auto segment_beats = [&](u32 k) {
        if (!have) return true;
        u32 s, t;
        lower_upper(k, s, t);
        if (at_vertex) return orientation(m_.point(s), m_.point(t), m_.point(best_vertex)) > 0;
        u32 bs, bt;
        lower_upper(best_segment, bs, bt);
        // Non-crossing segments: one lies on one side of the other's line.
        const int o1 = orientation(m_.point(bs), m_.point(bt), m_.point(s));
        const int o2 = orientation(m_.point(bs), m_.point(bt), m_.point(t));
        if (o1 <= 0 && o2 <= 0 && (o1 | o2) != 0) return true;   // right of the best
        if (o1 >= 0 && o2 >= 0 && (o1 | o2) != 0) return false;  // left of it
        const int q1 = orientation(m_.point(s), m_.point(t), m_.point(bs));
        const int q2 = orientation(m_.point(s), m_.point(t), m_.point(bt));
        return q1 >= 0 && q2 >= 0;  // the best is left of it
      };
      const std::size_t strip_index = strip(p.y);
      for (std::size_t i = first_[strip_index]; i < first_[strip_index + 1]; ++i) {
        const u32 k = members_[i];
        u32 s, t;
        lower_upper(k, s, t);
        const GridPoint &ps = m_.point(s), &pt = m_.point(t);
        if (pt.y < p.y || ps.y > p.y) continue;
        if (ps.y == p.y || pt.y == p.y) {
          // A vertex on the line (the nearer end of a horizontal segment).
          u32 w = ps.y == p.y ? s : t;
          if (ps.y == pt.y && pt.x > ps.x) w = t;
          if (m_.point(w).x < p.x && vertex_beats(w)) {
            have = at_vertex = true;
            best_vertex = w;
          }
          continue;
        }
        if (orientation(ps, pt, p) < 0 && segment_beats(k)) {
          have = true;
          at_vertex = false;
          best_segment = k;
        }
      }
      if (!have) return kNone;
      if (at_vertex) {
        // The sector around the vertex holding the direction +x: left of
        // its last half-edge counter-clockwise from +x.
        return m_.around_[m_.first_out_[best_vertex + 1] - 1];
      }
      // The half-edge pointing down has +x on its left.
      u32 s, t;
      lower_upper(best_segment, s, t);
      return m_.origin(2 * best_segment) == t ? 2 * best_segment : 2 * best_segment + 1;
    }

   private:
    std::size_t strip(i64 y) const { return std::size_t((y - y0_) / height_); }
    const PlanarMap& m_;
    i64 y0_ = 0, height_ = 1;
    std::size_t strips_ = 0;
    std::vector<std::size_t> first_;
    std::vector<u32> members_;
  };

  // Each connected component with V vertices, E edges and C cycles must
  // have V - E + C = 2 (a planar embedding) and exactly one cycle that does
  // not turn counter-clockwise.
  void check_euler() {
    const std::size_t nv = vertices_.size();
    std::vector<u32> parent(nv);
    for (u32 v = 0; v < nv; ++v) parent[v] = v;
    auto find = [&](u32 v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (u32 h = 0; h < origin_.size(); h += 2) {
      const u32 a = find(origin_[h]), b = find(origin_[h + 1]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
    std::vector<i64> euler(nv, 0), holes(nv, 0);
    for (u32 v = 0; v < nv; ++v) euler[find(v)] += 1;
    for (u32 h = 0; h < origin_.size(); h += 2) euler[find(origin_[h])] -= 1;
    for (u32 c = 0; c < cycles(); ++c) {
      const u32 root = find(origin_[cycle_first_[c]]);
      euler[root] += 1;
      if (!outer(c)) holes[root] += 1;
    }
    for (u32 v = 0; v < nv; ++v)
      if (find(v) == v && (euler[v] != 2 || holes[v] != 1)) ++topology_errors_;
  }

  std::vector<GridPoint> vertices_;
  std::vector<u32> origin_;
  std::vector<int> left_;
  std::vector<u32> first_out_, around_, position_, next_;
  std::vector<u32> cycle_, cycle_first_, cycle_leftmost_;
  std::vector<signed char> cycle_area_sign_;
  std::size_t label_conflicts_ = 0, topology_errors_ = 0;
};

}  // namespace

RoundedMap snap_round(const std::vector<ExactEdge>& edges, int outside_label, double spacing) {
  const Grid grid(spacing);
  RoundedMap out;
  SnapStats& stats = out.stats;

  // 1. Vertices to pixels.
  std::vector<EdgeInfo> info(edges.size());
  std::vector<GridPoint> vertices;
  vertices.reserve(2 * edges.size());
  const double s = grid.inverse();  // a power of two: exact scaling
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const ExactEdge& e = edges[k];
    EdgeInfo& i = info[k];
    // Interval approximations without building lazy numbers.
    const auto& a = e.a.approx();
    const auto& b = e.b.approx();
    i.ax0 = a.x().inf() * s, i.ax1 = a.x().sup() * s;
    i.ay0 = a.y().inf() * s, i.ay1 = a.y().sup() * s;
    i.bx0 = b.x().inf() * s, i.bx1 = b.x().sup() * s;
    i.by0 = b.y().inf() * s, i.by1 = b.y().sup() * s;
    i.pa = {grid.round(i.ax0, i.ax1, [&] { return e.a.x(); }), grid.round(i.ay0, i.ay1, [&] { return e.a.y(); })};
    i.pb = {grid.round(i.bx0, i.bx1, [&] { return e.b.x(); }), grid.round(i.by0, i.by1, [&] { return e.b.y(); })};
    vertices.push_back(i.pa);
    vertices.push_back(i.pb);
  }
  const HotPixels hot(std::move(vertices));
  stats.hot_pixels = hot.size();

  // 2-3. Candidate hot pixels of each edge, filtered by intervals.
  std::vector<std::pair<u32, u32>> maybe;  // edge, hot pixel; in edge order
  {
    CGAL::Protect_FPU_rounding<true> upwards;
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const EdgeInfo& e = info[k];
      if (e.pa == e.pb) continue;
      const double widths = std::max({e.ax1 - e.ax0, e.ay1 - e.ay0, e.bx1 - e.bx0, e.by1 - e.by0});
      const double far = std::max({std::fabs(e.ax0), std::fabs(e.ay0), std::fabs(e.bx0), std::fabs(e.by0), 1.0});
      const double margin = 2 + widths + far * 0x1p-40;
      walk_buckets(e.ax0, e.ay0, e.bx0, e.by0, margin, hot.bucket_size(), [&](i64 bx, i64 by) {
        const auto range = hot.in_bucket(bx, by);
        for (u32 h = range.first; h < range.second; ++h) {
          const GridPoint& p = hot[h];
          if (p == e.pa || p == e.pb) continue;
          if (may_meet(e, p)) maybe.emplace_back(u32(k), h);
        }
      });
    }
  }
  stats.candidates = maybe.size();
  std::vector<std::pair<u32, GridPoint>> detours;  // in edge order
  for (const auto& [k, h] : maybe)
    if (meets(edges[k].a, edges[k].b, hot[h], grid)) detours.emplace_back(k, hot[h]);

  // 4. Polylines, cut into fragments.
  std::vector<Fragment> fragments;
  fragments.reserve(edges.size() + detours.size());
  auto add_fragment = [&](GridPoint p, GridPoint q, int left, int right) {
    if (q < p) {
      std::swap(p, q);
      std::swap(left, right);
    }
    fragments.push_back({p, q, left, right});
  };
  std::vector<GridPoint> line;
  std::size_t next_detour = 0;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const EdgeInfo& e = info[k];
    const std::size_t first = next_detour;
    while (next_detour < detours.size() && detours[next_detour].first == k) ++next_detour;
    if (e.pa == e.pb) {
      ++stats.collapsed_edges;
      continue;
    }
    if (first == next_detour) {
      add_fragment(e.pa, e.pb, edges[k].left, edges[k].right);
      continue;
    }
    ++stats.detours;
    const i64 sx = e.pb.x > e.pa.x ? 1 : e.pb.x < e.pa.x ? -1 : 0;
    const i64 sy = e.pb.y > e.pa.y ? 1 : e.pb.y < e.pa.y ? -1 : 0;
    line.clear();
    for (std::size_t d = first; d < next_detour; ++d) line.push_back(detours[d].second);
    std::sort(line.begin(), line.end(), [&](const GridPoint& p, const GridPoint& q) {
      return sx * p.x < sx * q.x || (sx * p.x == sx * q.x && sy * p.y < sy * q.y);
    });
    GridPoint from = e.pa;
    for (const GridPoint& p : line) {
      add_fragment(from, p, edges[k].left, edges[k].right);
      from = p;
    }
    add_fragment(from, e.pb, edges[k].left, edges[k].right);
  }
  info = std::vector<EdgeInfo>();

  // 5. Distinct segments and the labels on their outer sides.
  std::stable_sort(fragments.begin(), fragments.end(), [](const Fragment& a, const Fragment& b) {
    return a.p < b.p || (a.p == b.p && a.q < b.q);
  });
  std::vector<Piece> pieces;
  pieces.reserve(fragments.size());
  for (auto it = fragments.begin(); it != fragments.end();) {
    auto end = it + 1;
    while (end != fragments.end() && end->p == it->p && end->q == it->q) ++end;
    if (end - it > 1) ++stats.shared_segments;
    pieces.push_back(outer_labels(it, end));
    stats.label_conflicts += pieces.back().conflict;
    it = end;
  }
  fragments = std::vector<Fragment>();

  // 6. Same label on both sides: no edge.
  std::vector<bool> keep(pieces.size());
  std::size_t kept = 0;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    keep[k] = !pieces[k].equal && pieces[k].left != pieces[k].right;
    kept += keep[k];
  }
  stats.edges_merged = pieces.size() - kept;

  // 7. Faces.
  const PlanarMap map(pieces, kept, keep);
  pieces = std::vector<Piece>();
  stats.label_conflicts += map.label_conflicts();
  stats.topology_errors = map.topology_errors();
  const std::vector<u32> face_of = map.faces_of_cycles();
  std::vector<u32> face_index(map.cycles(), kNone);  // outer cycle -> output face
  std::vector<std::vector<u32>> holes_of;             // output face -> its hole cycles
  for (u32 c = 0; c < map.cycles(); ++c)
    if (map.outer(c)) {
      face_index[c] = u32(out.faces.size());
      out.faces.push_back({map.left(map.cycle_first(c)), {}});
      holes_of.emplace_back();
    }
  for (u32 c = 0; c < map.cycles(); ++c) {
    if (map.outer(c)) continue;
    const int label = map.left(map.cycle_first(c));
    if (face_of[c] == kNone) {
      stats.label_conflicts += label != outside_label;
    } else {
      const u32 f = face_index[face_of[c]];
      stats.label_conflicts += label != out.faces[f].label;
      holes_of[f].push_back(c);
    }
  }
  CGAL_assertion_msg(stats.label_conflicts == 0, "snap_round: inconsistent face labels");
  CGAL_assertion_msg(stats.topology_errors == 0, "snap_round: snapped segments cross");

  // 8. Rings and edges.
  auto coordinates = [&](u32 v) {
    const GridPoint& p = map.point(v);
    return glm::dvec2(grid.coordinate(p.x), grid.coordinate(p.y));
  };
  std::vector<int> on_stack(map.vertex_count(), -1);  // vertex -> position on the stack
  std::vector<u32> stack, loop;
  std::vector<std::vector<glm::dvec2>> holes;
  auto emit = [&](bool outer, RoundedFace& face) {
    if (loop.size() < 3) return;
    i128 twice = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const GridPoint &a = map.point(loop[i]), &b = map.point(loop[(i + 1) % loop.size()]);
      twice += i128(a.x) * b.y - i128(b.x) * a.y;
    }
    std::vector<glm::dvec2> ring;
    ring.reserve(loop.size());
    for (const u32 v : loop)
      if (!map.passing(v)) ring.push_back(coordinates(v));
    (outer && twice > 0 ? face.rings : holes).push_back(std::move(ring));
  };
  auto rings = [&](u32 c, bool outer, RoundedFace& face) {
    stack.clear();
    const u32 first = map.cycle_first(c);
    u32 h = first;
    do {
      const u32 v = map.origin(h);
      if (on_stack[v] >= 0) {
        const std::size_t from = std::size_t(on_stack[v]);
        loop.assign(stack.begin() + std::ptrdiff_t(from), stack.end());
        for (std::size_t k = from + 1; k < stack.size(); ++k) on_stack[stack[k]] = -1;
        stack.resize(from + 1);
        emit(outer, face);
      } else {
        on_stack[v] = int(stack.size());
        stack.push_back(v);
      }
      h = map.next(h);
    } while (h != first);
    loop.assign(stack.begin(), stack.end());
    for (const u32 v : stack) on_stack[v] = -1;
    emit(outer, face);
  };
  for (u32 c = 0; c < map.cycles(); ++c) {
    if (!map.outer(c)) continue;
    RoundedFace& face = out.faces[face_index[c]];
    holes.clear();
    rings(c, true, face);
    for (const u32 hole : holes_of[face_index[c]]) rings(hole, false, face);
    CGAL_assertion(face.rings.size() == 1);
    for (auto& ring : holes) face.rings.push_back(std::move(ring));
  }
  // Edges: chains of fragments through passing vertices, each once.
  for (u32 h = 0; h < map.half_edges(); ++h) {
    if (map.passing(map.origin(h))) continue;
    u32 e = h;
    while (map.passing(map.target(e))) e = map.straight_on(e);
    const u32 a = map.origin(h), b = map.target(e);
    if (!(map.point(a) < map.point(b))) continue;
    out.edges.push_back({coordinates(a), coordinates(b), map.left(h), map.left(h ^ 1u)});
  }
  return out;
}

}  // namespace faisceau
