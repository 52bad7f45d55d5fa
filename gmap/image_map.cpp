#include "gmap/image_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>
#include <deque>
#include <tuple>
#include <unordered_set>

#include <glm/geometric.hpp>

#include <CGAL/Arr_observer.h>
#include <CGAL/Arr_point_location_result.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Polygon_2_algorithms.h>

#include "gmap/construction_grid.h"
#include "gmap/image_arrangement.h"
#include "gmap/parallel.h"

namespace faisceau {
namespace {

// The orientation of (a, b, c) when the interval approximations decide it,
// else ZERO meaning "undecided" -- never an exact evaluation, which a true
// zero (collinear points) would force.
CGAL::Sign filtered_orientation(const ExactPoint2& a, const ExactPoint2& b, const ExactPoint2& c) {
  CGAL::Protect_FPU_rounding<true> upward;  // sound interval bounds
  const CGAL::Uncertain<CGAL::Orientation> o =
      CGAL::orientation(CGAL::approx(a), CGAL::approx(b), CGAL::approx(c));
  return CGAL::is_certain(o) ? CGAL::Sign(CGAL::get_certain(o)) : CGAL::ZERO;
}

// True when intervals show t - v pointing away from b - v (the edge back
// along the line), so that no exact test is spent on it.
bool backwards(const ExactPoint2& v, const ExactPoint2& t, const ExactPoint2& b) {
  CGAL::Protect_FPU_rounding<true> upward;
  const auto pv = CGAL::approx(v), pt = CGAL::approx(t), pb = CGAL::approx(b);
  const auto dot = (pt.x() - pv.x()) * (pb.x() - pv.x()) + (pt.y() - pv.y()) * (pb.y() - pv.y());
  return dot.sup() < 0;
}

// The identity of an exact point's representation: equal for copies of one
// point object, stable for its lifetime (unlike its interval approximation,
// which tightens once the exact value has been computed).
std::ptrdiff_t identity(const ExactPoint2& p) { return p.rep().id(); }

// Faces created by a split keep the label of the face they came from (and,
// while a paint is being resolved, its cover: the polygons over it), and
// new vertices enter an index by the identity of their point, so that a
// point the caller passes again (the same exact object, e.g. a mesh vertex
// shared by neighbouring faces) is found without an exact comparison.
class Bookkeeper : public CGAL::Arr_observer<Arrangement> {
 public:
  explicit Bookkeeper(Arrangement& arr) : CGAL::Arr_observer<Arrangement>(arr) {}
  void after_split_face(Face_handle f, Face_handle new_f, bool) override {
    new_f->set_data(f->data());
    const auto it = cover_of.find(&*f);
    if (it == cover_of.end()) return;
    cover_of.emplace(&*new_f, it->second);
    covered.push_back(new_f);
    dirty.push_back(f);
    dirty.push_back(new_f);
  }
  void after_split_edge(Halfedge_handle e1, Halfedge_handle e2) override {
    e2->set_data(e1->data());
    e2->twin()->set_data(e1->data());
  }
  void after_create_vertex(Vertex_handle v) override { vertices[identity(v->point())] = v; }

  Vertex_handle identical(const ExactPoint2& p) const {
    const auto it = vertices.find(identity(p));
    return it == vertices.end() ? Vertex_handle() : it->second;
  }
  // Before the arrangement removes v.
  void forget(Vertex_handle v) { vertices.erase(identity(v->point())); }

  // While a paint is resolved: each face under the polygons, with the
  // index of its cover (faces split from one share it), and the faces
  // whose label is to be worked out (again).
  std::unordered_map<const void*, std::uint32_t> cover_of;
  std::vector<Face_handle> covered, dirty;

 private:
  std::unordered_map<std::ptrdiff_t, Vertex_handle> vertices;
};

// Where p lies against a ring of halfedges: the crossing number of a ray
// to +x (exact), or the edge or vertex p is on.
struct RingHit {
  bool inside = false;
  Halfedge_handle on_edge;
  Vertex_handle on_vertex;
};
RingHit locate_in_ccb(Ccb_halfedge_circulator c, const ExactPoint2& p, std::size_t& edges_tested) {
  RingHit hit;
  const auto first = c;
  do {
    ++edges_tested;
    const ExactPoint2& a = c->source()->point();
    const ExactPoint2& b = c->target()->point();
    const bool a_above = CGAL::compare_y(a, p) == CGAL::LARGER;
    const bool b_above = CGAL::compare_y(b, p) == CGAL::LARGER;
    const CGAL::Orientation o = CGAL::orientation(a, b, p);
    if (o == CGAL::COLLINEAR && CGAL::collinear_are_ordered_along_line(a, p, b)) {
      if (equal_points(p, a)) hit.on_vertex = c->source();
      else if (equal_points(p, b)) hit.on_vertex = c->target();
      else hit.on_edge = c;
      return hit;
    }
    // Edge crossing the horizontal line through p, to the right of p.
    if (a_above != b_above && ((o == CGAL::LEFT_TURN) == b_above)) hit.inside = !hit.inside;
  } while (++c != first);
  return hit;
}

// Point location from the construction grid: starts at the faces around
// the grid corner nearest to p (a vertex never removed) and searches
// breadth-first over neighbouring faces, which the grid keeps small, with
// exact point-in-ring tests. CGAL's own strategies were tried: the walk
// along a vertical line loops on this map (vertical grid edges), the
// landmarks walk misplaced points, the trapezoidal map crashed.
class GridLocator {
 public:
  using Point_2 = ExactPoint2;
  using result_type = CGAL::Arr_point_location_result<Arrangement>::Type;

  GridLocator(Arrangement& arr, const Bookkeeper& book) : arr_(&arr), book_(&book) {}

  // The grid's corners, once its lines are in the map: the vertices at
  // double coordinates (the grid's, and any that happen to be there).
  // Points are looked for in the cells of the box x0..x1, y0..y1 (a tile).
  void reset(const ConstructionGrid& grid, double x0, double y0, double x1, double y1) {
    grid_ = &grid;
    box_ = {x0, y0, x1, y1};
    corners_.clear();
    for (auto v = arr_->vertices_begin(); v != arr_->vertices_end(); ++v) {
      const auto x = CGAL::to_interval(v->point().x()), y = CGAL::to_interval(v->point().y());
      if (x.first == x.second && y.first == y.second) corners_.emplace(std::make_pair(x.first, y.first), v);
    }
  }
  void reset(const ConstructionGrid& grid) { reset(grid, 0, 0, grid.width(), grid.height()); }

  // A vertex near the points to come (the other end of the segment being
  // inserted): the search starts around it, then around the grid corner.
  Vertex_handle hint;

  // What point location cost: points searched for (not found by
  // identity), faces they visited, ring edges tested.
  mutable std::size_t points = 0, faces_visited = 0, edges_tested = 0;

  result_type locate(const ExactPoint2& p) const {
    using R = CGAL::Arr_point_location_result<Arrangement>;
    const Vertex_handle known = book_->identical(p);
    if (known != Vertex_handle()) return R::make_result(Vertex_const_handle(known));
    ++points;
    std::vector<Face_handle> queue;
    std::unordered_set<const void*> seen;
    auto push = [&](Face_handle f) {
      if (!f->is_unbounded() && seen.insert(&*f).second) queue.push_back(f);
    };
    auto locate_in_ccb = [&](Ccb_halfedge_circulator c, const ExactPoint2& q) {
      return faisceau::locate_in_ccb(c, q, edges_tested);
    };
    for (const Vertex_handle start : {hint, corner(p)}) {
      if (start == Vertex_handle() || start->is_isolated()) continue;
      auto around = start->incident_halfedges();
      const auto first = around;
      do push(around->face());
      while (++around != first);
    }
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const Face_handle f = queue[i];
      ++faces_visited;
      const RingHit outer = locate_in_ccb(f->outer_ccb(), p);
      if (outer.on_vertex != Vertex_handle()) return R::make_result(Vertex_const_handle(outer.on_vertex));
      if (outer.on_edge != Halfedge_handle()) return R::make_result(Halfedge_const_handle(outer.on_edge));
      bool in_hole = false;
      if (outer.inside) {
        for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end() && !in_hole; ++hole) {
          const RingHit h = locate_in_ccb(*hole, p);
          if (h.on_vertex != Vertex_handle()) return R::make_result(Vertex_const_handle(h.on_vertex));
          if (h.on_edge != Halfedge_handle()) return R::make_result(Halfedge_const_handle(h.on_edge));
          in_hole = h.inside;
        }
        if (!in_hole) return R::make_result(Face_const_handle(f));
      }
      // Not here: try the neighbours (through holes too).
      auto visit = [&](Ccb_halfedge_circulator c) {
        const auto c0 = c;
        do push(c->twin()->face());
        while (++c != c0);
      };
      visit(f->outer_ccb());
      for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) visit(*hole);
    }
    CGAL_assertion(false);
    return R::make_result(Face_const_handle(arr_->unbounded_face()));
  }

 private:
  // The corner of p's grid cell nearest to p.
  Vertex_handle corner(const ExactPoint2& p) const {
    // Inside the box: a point on its right or upper side is in a cell of it.
    const double x = std::clamp(CGAL::to_double(p.x()), box_.x0, std::nextafter(box_.x1, box_.x0));
    const double y = std::clamp(CGAL::to_double(p.y()), box_.y0, std::nextafter(box_.y1, box_.y0));
    const ConstructionGrid::Cell& c = grid_->cells()[grid_->cell_at(x, y)];
    const double cx = x - c.x0 < c.x1 - x ? c.x0 : c.x1, cy = y - c.y0 < c.y1 - y ? c.y0 : c.y1;
    const auto it = corners_.find({cx, cy});
    CGAL_assertion(it != corners_.end());
    return it == corners_.end() ? Vertex_handle() : it->second;
  }

  struct PairHash {
    std::size_t operator()(const std::pair<double, double>& p) const {
      return std::hash<double>()(p.first) * 0x9E3779B97F4A7C15ull ^ std::hash<double>()(p.second);
    }
  };
  Arrangement* arr_;
  const Bookkeeper* book_;
  const ConstructionGrid* grid_ = nullptr;
  ConstructionGrid::Cell box_{0, 0, 0, 0};
  std::unordered_map<std::pair<double, double>, Vertex_handle, PairHash> corners_;
};

// A segment by the identities of its endpoints, in either direction.
using SegmentKey = std::pair<std::ptrdiff_t, std::ptrdiff_t>;
SegmentKey segment_key(const ExactPoint2& a, const ExactPoint2& b) {
  const std::ptrdiff_t i = identity(a), j = identity(b);
  return {std::min(i, j), std::max(i, j)};
}
struct SegmentKeyHash {
  std::size_t operator()(const SegmentKey& k) const {
    return std::hash<std::ptrdiff_t>()(k.first) * 0x9E3779B97F4A7C15ull ^ std::hash<std::ptrdiff_t>()(k.second);
  }
};

// Does the edge lie on the segment whose supporting line is `line`? The
// pieces of an inserted segment keep its line object.
bool on_line(Halfedge_handle h, const Exact::Line_2& line) { return h->curve().line().rep().identical(line.rep()); }

// The outgoing halfedge of v whose target is the identical point `b`.
Halfedge_handle edge_to(Vertex_handle v, const ExactPoint2& b) {
  if (v->is_isolated()) return Halfedge_handle();
  auto around = v->incident_halfedges();  // halfedges whose target is v
  const auto first = around;
  do
    if (around->source()->point().rep().identical(b.rep())) return around->twin();
  while (++around != first);
  return Halfedge_handle();
}

}  // namespace

namespace {

// The sign of d over face f, from its outer boundary's vertices: POSITIVE
// or NEGATIVE when all nonzero values agree, ZERO when they differ (the
// line d = 0 crosses f) or all vanish.
CGAL::Sign sign_over(Face_handle f, const ScreenAffine& d) {
  bool positive = false, negative = false;
  auto c = f->outer_ccb();
  const auto first = c;
  do {
    const CGAL::Sign s = sign_at(d, c->target()->point());
    positive |= s == CGAL::POSITIVE;
    negative |= s == CGAL::NEGATIVE;
  } while (++c != first);
  return positive == negative ? CGAL::ZERO : positive ? CGAL::POSITIVE : CGAL::NEGATIVE;
}

// The segment where the line d = 0 crosses the convex polygon, if it cuts
// its interior.
bool clip_line(const std::vector<ExactPoint2>& polygon, const ScreenAffine& d, ExactPoint2& p,
               ExactPoint2& q) {
  std::vector<ExactPoint2> hits;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n && hits.size() < 2; ++k) {
    const ExactPoint2& a = polygon[k];
    const ExactPoint2& b = polygon[(k + 1) % n];
    const ExactFT da = d(a), db = d(b);
    const CGAL::Sign sa = sign_at(d, a), sb = sign_at(d, b);
    if (sa == CGAL::ZERO) {
      if (hits.empty() || !equal_points(hits.back(), a)) hits.push_back(a);
    } else if (sb != CGAL::ZERO && sa != sb) {
      hits.push_back(lerp2(a, b, da / (da - db)));
    }
  }
  if (hits.size() < 2 || equal_points(hits[0], hits[1])) return false;
  p = hits[0];
  q = hits[1];
  return true;
}

// The polygon cut down to the box around the outer boundaries of `faces`
// (box corners are doubles: exact, and outside the faces).
std::vector<ExactPoint2> clip_to_faces(const std::vector<ExactPoint2>& polygon,
                                       const std::vector<Face_handle>& faces) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Face_handle f : faces) {
    auto c = f->outer_ccb();
    const auto first = c;
    do {
      const auto ix = CGAL::to_interval(c->target()->point().x());
      const auto iy = CGAL::to_interval(c->target()->point().y());
      x0 = std::min(x0, ix.first);
      x1 = std::max(x1, ix.second);
      y0 = std::min(y0, iy.first);
      y1 = std::max(y1, iy.second);
    } while (++c != first);
  }
  return clip_to_box(polygon, x0, y0, x1, y1);
}

}  // namespace

struct ImageMap::Impl {
  using Ring = ImageMap::Ring;
  using Shape = std::vector<Ring>;  // rings with the shape on their left
  Impl(int width, int height) : grid(width, height) {}

  // The rectangle of corners c (counter-clockwise) as fixed edges around
  // background, the outside around it.
  void frame(const std::array<ExactPoint2, 4>& c) {
    frame(c, {Exact::Line_2(c[0], c[1]), Exact::Line_2(c[1], c[2]), Exact::Line_2(c[2], c[3]), Exact::Line_2(c[3], c[0])});
  }
  // The same with the sides on these line objects.
  void frame(const std::array<ExactPoint2, 4>& c, const std::array<Exact::Line_2, 4>& sides) {
    arr.unbounded_face()->set_data(kOutside);
    std::vector<Segment> border;
    for (int k = 0; k < 4; ++k) border.push_back(on(sides[std::size_t(k)], c[std::size_t(k)], c[(std::size_t(k) + 1) % 4]));
    CGAL::insert(arr, border.begin(), border.end());
    for (auto e = arr.halfedges_begin(); e != arr.halfedges_end(); ++e) e->set_data({true});
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
      if (!f->is_unbounded()) f->set_data(kBackground);
  }
  // Fixed lines (the construction grid's), by one sweep; their
  // coordinates are doubles (exact).
  void fix_lines(const std::vector<ConstructionGrid::Line>& grid_lines) {
    std::vector<Segment> segments;
    for (const ConstructionGrid::Line& l : grid_lines)
      segments.emplace_back(ExactPoint2(l.x0, l.y0), ExactPoint2(l.x1, l.y1));
    CGAL::insert(arr, segments.begin(), segments.end());
    for (auto e = arr.halfedges_begin(); e != arr.halfedges_end(); ++e) e->set_data({true});
  }
  LineFacts facts;  // points known on lines (SegmentTraits reads them)
  SegmentTraits traits{&facts};
  Arrangement arr{&traits};
  Bookkeeper book{arr};
  GridLocator locator{arr, book};
  ConstructionGrid grid;

  // The supporting line of every segment inserted, by its endpoints'
  // identities (kept alive in `anchors`, so that identities are not
  // reused). The segment traits copy a curve's line into its pieces when
  // they split it, so an edge lies on an inserted segment iff it has that
  // very line object: walking along a segment, or merging two of its
  // pieces, needs no exact collinearity test.
  std::unordered_map<SegmentKey, Exact::Line_2, SegmentKeyHash> lines;
  std::vector<ExactPoint2> anchors;

  // Segment a-b on its shared line (made, and the line computed, once), or
  // on `known`, a line the caller knows it lies on: its ends are then known
  // to be on that line.
  Segment segment(const ExactPoint2& a, const ExactPoint2& b, const std::optional<Exact::Line_2>& known = {}) {
    const SegmentKey key = segment_key(a, b);
    const auto it = lines.find(key);
    if (it != lines.end()) return on(it->second, a, b);
    anchors.push_back(a);
    anchors.push_back(b);
    if (known) {
      lines.emplace(key, *known);
      facts.add(a, *known);
      facts.add(b, *known);
      return on(*known, a, b);
    }
    Segment s(a, b);
    lines.emplace(key, s.line());
    return s;
  }
  // Segment a-c on `line`, which holds both (the constructor that checks
  // it would evaluate exactly in builds with assertions).
  static Segment on(const Exact::Line_2& line, const ExactPoint2& a, const ExactPoint2& c) {
    return Segment(line, a, c, CGAL::compare_xy(a, c) == CGAL::SMALLER, line.is_vertical(), false);
  }
  const Exact::Line_2* line_of(const ExactPoint2& a, const ExactPoint2& b) const {
    const auto it = lines.find(segment_key(a, b));
    return it == lines.end() ? nullptr : &it->second;
  }

  Vertex_handle vertex_at(const ExactPoint2& p) {
    const Vertex_handle v = book.identical(p);
    if (v != Vertex_handle()) return v;
    const auto located = locator.locate(p);
    const Vertex_const_handle* found = boost::get<Vertex_const_handle>(&located);
    CGAL_assertion(found != nullptr);
    return arr.non_const_handle(*found);
  }

  // Is segment a-b already covered by a chain of edges from these very
  // points (the common case of an edge shared by two mesh faces, perhaps
  // cut by the grid or other edges since)?
  bool present(const ExactPoint2& a, const ExactPoint2& b) {
    Vertex_handle v = book.identical(a), previous;
    while (v != Vertex_handle()) {
      const Halfedge_handle h = next_along(v, previous, a, b);
      if (h == Halfedge_handle()) return false;
      previous = v;
      v = h->target();
      if (v->point().rep().identical(b.rep())) return true;
    }
    return false;
  }

  // Inserts segment a-b (on `known`, when given) unless present, by a walk
  // from a point near it (an endpoint already in the map, else `near`).
  void insert(const ExactPoint2& a, const ExactPoint2& b, Vertex_handle near = Vertex_handle(),
              const std::optional<Exact::Line_2>& known = {}) {
    if (present(a, b)) return;
    const Segment s = segment(a, b, known);
    locator.hint = book.identical(b);
    if (locator.hint == Vertex_handle()) locator.hint = book.identical(a);
    if (locator.hint == Vertex_handle()) locator.hint = near;
    CGAL::insert(arr, s, locator);
    locator.hint = Vertex_handle();
  }

  // Inserts the edges of the polygons not present yet, all in one plane
  // sweep (with the map's edges): cheaper than one walk each when there
  // are many. Edges on a known line (along an edge of the map, which they
  // overlap) are inserted one at a time after it: CGAL 5.5's sweep can fail
  // on chains of overlapping curves (an assertion in Surface_sweep_2_impl.h
  // on stability seeds, depending on the input's order; in Release, a
  // corrupt map), which insertion through a segment's zone never builds.
  // Returns the number of segments inserted.
  std::size_t insert_by_sweep(const std::vector<Shape>& shapes) {
    std::vector<Segment> segments;
    std::vector<std::tuple<ExactPoint2, ExactPoint2, Exact::Line_2>> along;
    std::unordered_set<SegmentKey, SegmentKeyHash> seen;
    for (const Shape& shape : shapes)
      for (const Ring& ring : shape)
        for (std::size_t k = 0; k < ring.points.size(); ++k) {
          const ExactPoint2& a = ring.points[k];
          const ExactPoint2& b = ring.points[(k + 1) % ring.points.size()];
          if (!seen.insert(segment_key(a, b)).second || present(a, b)) continue;
          if (!ring.lines.empty() && ring.lines[k]) along.emplace_back(a, b, *ring.lines[k]);
          else segments.push_back(segment(a, b));
        }
    if (!segments.empty()) CGAL::insert(arr, segments.begin(), segments.end());
    for (const auto& [a, b, line] : along) insert(a, b, Vertex_handle(), line);
    return segments.size() + along.size();
  }

  // The next halfedge from v along the segment a -> b (b not reached yet;
  // `previous` the vertex the walk came from), or none.
  Halfedge_handle next_along(Vertex_handle v, Vertex_handle previous, const ExactPoint2& a,
                             const ExactPoint2& b) {
    if (v->is_isolated()) return Halfedge_handle();
    const Halfedge_handle direct = edge_to(v, b);
    if (direct != Halfedge_handle()) return direct;
    // An edge on a-b's line object lies on its line: no collinearity test,
    // only which way it goes (segments built on a known line share it, so
    // both ways may be there).
    if (const Exact::Line_2* line = line_of(a, b)) {
      const SegmentTraits::Compare_xy_2 compare_xy;
      const CGAL::Comparison_result toward = compare_xy(v->point(), b);
      auto around = v->incident_halfedges();
      const auto first = around;
      do {
        const Halfedge_handle out = around->twin();
        if (on_line(out, *line) && out->target() != previous &&
            compare_xy(v->point(), out->target()->point()) == toward)
          return out;
      } while (++around != first);
    }
    // Candidates: outgoing edges that intervals cannot show off the line.
    std::vector<Halfedge_handle> maybe;
    auto around = v->incident_halfedges();
    const auto first = around;
    do {
      const Halfedge_handle out = around->twin();
      if (filtered_orientation(a, b, out->target()->point()) == CGAL::ZERO) maybe.push_back(out);
    } while (++around != first);
    for (const Halfedge_handle out : maybe) {
      const ExactPoint2& t = out->target()->point();
      if (backwards(v->point(), t, b)) continue;
      if (CGAL::collinear(a, b, t) && CGAL::collinear_are_ordered_along_line(v->point(), t, b) &&
          !equal_points(t, v->point()))
        return out;
    }
    return Halfedge_handle();
  }

  // The halfedges along a shape's rings, each directed so that the shape
  // is on its left (as its rings are).
  std::vector<Halfedge_handle> boundary(const Shape& shape) {
    std::vector<Halfedge_handle> out;
    for (const Ring& ring : shape) boundary(ring, out);
    return out;
  }
  void boundary(const Ring& ring, std::vector<Halfedge_handle>& out) {
    const std::size_t n = ring.points.size();
    for (std::size_t k = 0; k < n; ++k) {
      const ExactPoint2& a = ring.points[k];
      const ExactPoint2& b = ring.points[(k + 1) % n];
      Vertex_handle v = vertex_at(a), previous;
      for (;;) {
        const Halfedge_handle h = next_along(v, previous, a, b);
        CGAL_assertion(h != Halfedge_handle());  // a -> b was inserted
        out.push_back(h);
        previous = v;
        v = h->target();
        if (equal_points(v->point(), b)) break;
      }
    }
  }

  // Faces inside the polygon: those left of its boundary and all reachable
  // from them without crossing it.
  std::vector<Face_handle> inside(const std::vector<Halfedge_handle>& boundary) {
    std::unordered_set<const void*> wall;
    for (const auto& h : boundary) {
      wall.insert(&*h);
      wall.insert(&*h->twin());
    }
    std::vector<Face_handle> faces;
    std::unordered_set<const void*> seen;
    for (const auto& h : boundary)
      if (seen.insert(&*h->face()).second) faces.push_back(h->face());
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const Face_handle f = faces[i];
      auto visit_ccb = [&](Ccb_halfedge_circulator c) {
        const auto first = c;
        do {
          if (!wall.count(&*c)) {
            const Face_handle g = c->twin()->face();
            if (seen.insert(&*g).second) faces.push_back(g);
          }
        } while (++c != first);
      };
      CGAL_assertion(!f->is_unbounded());  // the polygon is inside the screen
      if (!f->is_unbounded()) visit_ccb(f->outer_ccb());
      for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) visit_ccb(*hole);
    }
    return faces;
  }

  // Removes the edges among `edges` whose two faces are `same`, then the
  // vertices left isolated or in the middle of a straight edge. Returns the
  // number of edges removed.
  template <class Same>
  std::size_t remove_redundant(const std::vector<Halfedge_handle>& edges, const Same& same) {
    std::unordered_set<const void*> seen;
    std::vector<Halfedge_handle> redundant;
    for (const Halfedge_handle h : edges) {
      if (!seen.insert(&*h).second || !seen.insert(&*h->twin()).second) continue;
      if (!h->data().fixed && same(h->face()->data(), h->twin()->face()->data())) redundant.push_back(h);
    }
    std::unordered_set<const void*> touched_set;
    std::vector<Vertex_handle> touched;
    for (const Halfedge_handle h : redundant)
      for (const Vertex_handle v : {h->source(), h->target()})
        if (touched_set.insert(&*v).second) touched.push_back(v);
    // CGAL merges the face across the removed halfedge into the face along
    // it, walking the former's boundary and moving its holes and isolated
    // vertices: remove each edge from the side of the larger face, so that
    // each edge is walked O(log n) times (a face of 10^5 edges absorbing
    // its neighbours one by one was quadratic).
    std::unordered_map<const void*, std::size_t> size_of;  // boundary edges + holes + isolated vertices
    const auto size = [&](Face_handle f) -> std::size_t {
      if (!f->has_outer_ccb()) return std::numeric_limits<std::size_t>::max();
      const auto known = size_of.find(&*f);
      if (known != size_of.end()) return known->second;
      std::size_t n = f->number_of_holes() + f->number_of_isolated_vertices();
      auto c = f->outer_ccb();
      const auto first = c;
      do ++n;
      while (++c != first);
      return size_of[&*f] = n;
    };
    for (const Halfedge_handle h : redundant) {
      const Face_handle a = h->face(), b = h->twin()->face();
      if (a == b) {
        arr.remove_edge(h, false, false);
        continue;
      }
      const std::size_t sa = size(a), sb = size(b);
      const Face_handle kept = arr.remove_edge(sa >= sb ? h : h->twin(), false, false);
      size_of.erase(&*a);
      size_of.erase(&*b);
      if (kept->has_outer_ccb()) size_of[&*kept] = sa + sb;  // a bound: enough to choose sides
    }
    straighten(touched);
    return redundant.size();
  }

  // Removes the vertices among `vertices` left isolated, or in the middle
  // of a straight edge (two edges in line, and nothing else).
  void straighten(const std::vector<Vertex_handle>& vertices) {
    for (const Vertex_handle v : vertices) {
      if (v->is_isolated()) {
        book.forget(v);
        arr.remove_isolated_vertex(v);
      } else if (v->degree() == 2) {
        const Halfedge_handle e1 = v->incident_halfedges();                     // ends at v
        const Halfedge_handle e2 = std::next(v->incident_halfedges())->twin();  // starts at v
        const ExactPoint2& a = e1->source()->point();
        const ExactPoint2& c = e2->target()->point();
        // Two edges on one inserted segment are collinear: no test needed.
        const bool one_segment = e1->curve().line().rep().identical(e2->curve().line().rep());
        if (one_segment) {
          book.forget(v);
          arr.merge_edge(e1, e2, on(e1->curve().line(), a, c));
        } else if (filtered_orientation(a, v->point(), c) == CGAL::ZERO && CGAL::collinear(a, v->point(), c)) {
          book.forget(v);
          arr.merge_edge(e1, e2, Segment(a, c));
        }
      }
    }
  }

  // Paints shapes in one batch: their edges by one sweep, then resolve.
  template <class Compare>
  bool paint_shapes(const std::vector<Shape>& shapes, const Compare& compare, Counters& counters,
                    std::set<std::pair<int, int>>& crossings) {
    counters.cut_segments += insert_by_sweep(shapes);
    std::map<std::pair<std::size_t, int>, Comparison> verdicts;
    return resolve(shapes, [&](std::size_t k, int existing) -> const Comparison& {
      auto it = verdicts.find({k, existing});
      if (it == verdicts.end()) it = verdicts.emplace(std::make_pair(k, existing), compare(k, existing)).first;
      return it->second;
    }, counters, crossings);
  }

  // The labels of the faces under `polygons` (counter-clockwise, their
  // edges in the map), painted one after the other, polygon k's verdicts
  // being verdict(k, label): each face is relabelled once, with what the
  // verdicts of the polygons over it reach in order; where a polygon and
  // what it meets cross in depth, the exact line of equal depth splits the
  // faces first. Then edges with one label on both sides go.
  bool resolve(const std::vector<Shape>& polygons,
               const std::function<const Comparison&(std::size_t, int)>& verdict, Counters& counters,
               std::set<std::pair<int, int>>& crossings, bool merge = true) {
    struct Cover {
      int label;                           // the face's label before this paint
      std::vector<std::uint32_t> polygons;  // over it, in painting order
    };
    std::vector<Cover> covers;
    std::vector<Halfedge_handle> edges;
    for (std::size_t k = 0; k < polygons.size(); ++k) {
      const std::vector<Halfedge_handle> wall = boundary(polygons[k]);
      edges.insert(edges.end(), wall.begin(), wall.end());
      for (const Face_handle f : inside(wall)) {
        const auto [it, added] = book.cover_of.emplace(&*f, std::uint32_t(covers.size()));
        if (added) {
          covers.push_back({f->data(), {}});
          book.covered.push_back(f);
        }
        covers[it->second].polygons.push_back(std::uint32_t(k));
      }
    }
    book.dirty = book.covered;
    bool changed = false;
    for (int round = 0; !book.dirty.empty(); ++round) {
      CGAL_assertion(round < 64);
      // Each dirty face's label; or, where a verdict crosses over it, the
      // split to make first.
      std::map<std::pair<std::uint32_t, int>, std::vector<Face_handle>> crossed;
      std::unordered_set<const void*> done;
      std::vector<Face_handle> dirty;
      dirty.swap(book.dirty);
      for (const Face_handle f : dirty) {
        if (!done.insert(&*f).second) continue;
        const Cover& cover = covers[book.cover_of.at(&*f)];
        int label = cover.label;
        bool split = false;
        for (const std::uint32_t k : cover.polygons) {
          const Comparison& c = verdict(k, label);
          if (c.label == label || c.kind == Comparison::farther) continue;
          if (c.kind == Comparison::nearer) {
            label = c.label;
            continue;
          }
          const CGAL::Sign s = sign_over(f, c.nearer_where);
          if (s == CGAL::POSITIVE) label = c.label;
          if (s != CGAL::ZERO) continue;
          crossed[{k, label}].push_back(f);
          split = true;
          break;
        }
        if (split || label == f->data()) continue;
        f->set_data(label);
        ++counters.faces_relabelled;
        changed = true;
      }
      // Every split line is found before any is inserted: an insertion
      // splits faces, and a face handle kept in `crossed` then names only
      // part of its former face, which would cut the next line short.
      struct Split {
        ExactPoint2 p, q;
        Vertex_handle near;  // a vertex of a face the split crosses: point location starts there
      };
      std::vector<Split> splits;
      for (const auto& [key, where] : crossed) {
        const Comparison& c = verdict(key.first, key.second);
        ExactPoint2 p, q;
        CGAL_assertion(polygons[key.first].size() == 1);  // verdicts cross only over convex polygons
        if (clip_line(clip_to_faces(polygons[key.first][0].points, where), c.nearer_where, p, q)) {
          splits.push_back({p, q, where.front()->outer_ccb()->target()});
          crossings.insert({c.label, key.second});
        }
        // Split or not, these faces are looked at again.
        book.dirty.insert(book.dirty.end(), where.begin(), where.end());
      }
      for (const Split& split : splits) {
        insert(split.p, split.q, split.near);
        ++counters.depth_splits;
      }
    }
    // Keep faces maximal: remove every edge inside or around the polygons
    // with the same label on both sides.
    if (!merge) {
      book.cover_of.clear();
      book.covered.clear();
      return changed;
    }
    for (const Face_handle f : book.covered) {
      auto visit = [&](Ccb_halfedge_circulator c) {
        const auto first = c;
        do edges.push_back(c);
        while (++c != first);
      };
      visit(f->outer_ccb());
      for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) visit(*hole);
    }
    book.cover_of.clear();
    book.covered.clear();
    counters.edges_removed += remove_redundant(edges, [](int a, int b) { return a == b; });
    return changed;
  }
};


ImageMap::ImageMap(int width, int height)
    : impl_(std::make_unique<Impl>(width, height)), width_(width), height_(height) {
  impl_->frame({ExactPoint2(0, 0), ExactPoint2(width, 0), ExactPoint2(width, height), ExactPoint2(0, height)});
  impl_->locator.reset(impl_->grid);
}

const ConstructionGrid& ImageMap::grid() const { return impl_->grid; }

ImageMap::Counters ImageMap::counters() const {
  Counters c = counters_;
  c.located_points = impl_->locator.points;
  c.located_faces_visited = impl_->locator.faces_visited;
  c.located_edges_tested = impl_->locator.edges_tested;
  return c;
}

void ImageMap::set_grid(ConstructionGrid grid) {
  CGAL_precondition(counters_.paints == 0);
  CGAL_precondition(grid.width() == width_ && grid.height() == height_);
  impl_->grid = std::move(grid);
  impl_->fix_lines(impl_->grid.lines());
  impl_->locator.reset(impl_->grid);
}

ImageMap::~ImageMap() = default;
ImageMap::ImageMap(ImageMap&&) noexcept = default;
ImageMap& ImageMap::operator=(ImageMap&&) noexcept = default;

namespace {
ImageMap::PaintRecorder& paint_recorder() {
  static ImageMap::PaintRecorder recorder;
  return recorder;
}
}  // namespace

void ImageMap::record_paints(PaintRecorder recorder) { paint_recorder() = std::move(recorder); }

namespace {
// Is a convex polygon clockwise? Any three consecutive corners not on one
// line tell (CGAL's polygon orientation starts from the leftmost corner, an
// exact evaluation whenever an edge is vertical); corners on a line, as a
// cut point on an edge, are passed over.
bool clockwise(const std::vector<ExactPoint2>& p) {
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    const CGAL::Orientation o = CGAL::orientation(p[k], p[(k + 1) % n], p[(k + 2) % n]);
    if (o != CGAL::COLLINEAR) return o == CGAL::CLOCKWISE;
  }
  return false;
}
ImageMap::Ring counter_clockwise(const std::vector<ExactPoint2>& polygon) {
  ImageMap::Ring ring{polygon, {}};
  if (clockwise(polygon)) std::reverse(ring.points.begin(), ring.points.end());
  return ring;
}
// The same for a ring with lines: reversed, edge k is edge n - 2 - k was.
ImageMap::Ring counter_clockwise(ImageMap::Ring ring) {
  if (!clockwise(ring.points)) return ring;
  const std::size_t n = ring.points.size();
  std::reverse(ring.points.begin(), ring.points.end());
  if (!ring.lines.empty()) {
    std::vector<std::optional<ImageMap::Line>> lines(n);
    for (std::size_t k = 0; k < n; ++k) lines[k] = ring.lines[(2 * n - 2 - k) % n];
    ring.lines = std::move(lines);
  }
  return ring;
}
}  // namespace

ImageMap::Comparison::Kind ImageMap::kind_over(const std::vector<ExactPoint2>& polygon,
                                               const ScreenAffine& nearer_where) {
  bool positive = false, negative = false;
  for (const auto& v : polygon) {
    const CGAL::Sign s = sign_at(nearer_where, v);
    positive |= s == CGAL::POSITIVE;
    negative |= s == CGAL::NEGATIVE;
  }
  return positive && negative ? Comparison::crossing : positive ? Comparison::nearer : Comparison::farther;
}

bool ImageMap::paint(const std::vector<ExactPoint2>& input, const Compare& compare) {
  if (paint_recorder()) paint_recorder()(input, compare(kBackground).label);
  Impl& m = *impl_;
  ++counters_.paints;
  const std::vector<Impl::Shape> polygons{{counter_clockwise(input)}};
  const std::vector<ExactPoint2>& polygon = polygons[0][0].points;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) m.insert(polygon[k], polygon[(k + 1) % n]);
  counters_.cut_segments += n;
  std::map<int, Comparison> verdicts;
  return m.resolve(polygons, [&](std::size_t, int existing) -> const Comparison& {
    auto it = verdicts.find(existing);
    if (it == verdicts.end()) it = verdicts.emplace(existing, compare(existing)).first;
    return it->second;
  }, counters_, crossings_);
}

namespace {
// Tiles (ImageMap::paint_tiles): the construction grid's lines of depth 0
// and 1 cut the screen along their sides, and no face of the map crosses
// them, so each tile is an arrangement of its own, painted on its own
// thread, and the tiles joined along those lines are the map one
// arrangement would have made.
constexpr int kTileDepth = 2;
constexpr int kTileSide = ImageMap::kTileSide;
static_assert(kTileSide == 1 << kTileDepth);

ExactFT coordinate(const ExactPoint2& p, int axis) { return axis == 0 ? p.x() : p.y(); }

// Splits convex rings along axis-parallel lines at double coordinates. A
// point where an edge crosses a line is made once per edge and line, so
// that the parts on both sides, and a neighbouring polygon's parts along a
// shared edge, share its object (no exact test finds them equal later).
// The parts' edges keep line objects as one arrangement's pieces would: a
// cut edge's pieces its line, an edge along the cutting line that line's
// (the tiles' sides are made on it): the maps walk and overlap them with no
// exact collinearity test.
class RingSplitter {
 public:
  using Points = std::vector<ExactPoint2>;
  struct EdgeLine {
    Exact::Line_2 line;
    ExactPoint2 a, b;  // the edge (its key's objects, to keep alive)
  };
  using Lines = std::unordered_map<SegmentKey, EdgeLine, SegmentKeyHash>;
  // The parts of `ring` with coordinate `axis` at most and at least c, in
  // its orientation; a part of fewer than 3 corners (the ring touching the
  // line) is left empty. `along` is the line {axis = c}.
  void split(const Points& ring, int axis, double c, const Exact::Line_2& along, Points& below, Points& above) {
    below.clear();
    above.clear();
    const std::size_t n = ring.size();
    double lo = INFINITY, hi = -INFINITY;
    for (const ExactPoint2& p : ring) {
      const auto i = CGAL::to_interval(coordinate(p, axis));
      lo = std::min(lo, i.first);
      hi = std::max(hi, i.second);
    }
    if (hi < c || lo > c) {  // wholly on one side, as intervals show
      (hi < c ? below : above) = ring;
      return;
    }
    const ExactFT at(c);
    side_.resize(n);
    for (std::size_t k = 0; k < n; ++k) side_[k] = CGAL::compare(coordinate(ring[k], axis), at);
    below_on_.clear();
    above_on_.clear();
    for (std::size_t k = 0; k < n; ++k) {
      const ExactPoint2 &p = ring[k], &q = ring[(k + 1) % n];
      const CGAL::Comparison_result sp = side_[k], sq = side_[(k + 1) % n];
      if (sp != CGAL::LARGER) below.push_back(p), below_on_.push_back(sp == CGAL::EQUAL);
      if (sp != CGAL::SMALLER) above.push_back(p), above_on_.push_back(sp == CGAL::EQUAL);
      if (sp != CGAL::EQUAL && sq != CGAL::EQUAL && sp != sq) {
        const ExactPoint2 x = crossing(p, q, axis, c);
        const Exact::Line_2 line = line_of(p, q);
        lines_.try_emplace(segment_key(p, x), EdgeLine{line, p, x});
        lines_.try_emplace(segment_key(x, q), EdgeLine{line, x, q});
        below.push_back(x), below_on_.push_back(true);
        above.push_back(x), above_on_.push_back(true);
      }
    }
    for (auto [part, on] : {std::pair{&below, &below_on_}, std::pair{&above, &above_on_}}) {
      if (part->size() < 3) {
        part->clear();
        continue;
      }
      for (std::size_t k = 0; k < part->size(); ++k) {
        const std::size_t next = (k + 1) % part->size();
        if ((*on)[k] && (*on)[next]) {
          const ExactPoint2 &u = (*part)[k], &v = (*part)[next];
          lines_.try_emplace(segment_key(u, v), EdgeLine{along, u, v});
        }
      }
    }
  }
  const Lines& lines() const { return lines_; }

 private:
  struct Key {
    SegmentKey edge;
    int axis;
    double c;
    bool operator==(const Key& o) const { return edge == o.edge && axis == o.axis && c == o.c; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return SegmentKeyHash()(k.edge) ^ (std::hash<double>()(k.c) * 31 + std::size_t(k.axis));
    }
  };
  // Where p-q crosses the line, made from the edge's lower end whichever
  // way the ring runs (the points it joins stay alive in the rings split).
  ExactPoint2 crossing(const ExactPoint2& p, const ExactPoint2& q, int axis, double c) {
    const auto [it, added] = made_.try_emplace(Key{segment_key(p, q), axis, c});
    if (added) {
      const bool forward = CGAL::compare_xy(p, q) == CGAL::SMALLER;
      const ExactPoint2& a = forward ? p : q;
      const ExactPoint2& b = forward ? q : p;
      const int other = 1 - axis;
      const ExactFT t = (ExactFT(c) - coordinate(a, axis)) / (coordinate(b, axis) - coordinate(a, axis));
      const ExactFT v = coordinate(a, other) + t * (coordinate(b, other) - coordinate(a, other));
      it->second = axis == 0 ? ExactPoint2(ExactFT(c), v) : ExactPoint2(v, ExactFT(c));
    }
    return it->second;
  }
  // The line of edge p-q: the one a split gave it, else made (and kept)
  // from its lower end.
  Exact::Line_2 line_of(const ExactPoint2& p, const ExactPoint2& q) {
    const auto it = lines_.find(segment_key(p, q));
    if (it != lines_.end()) return it->second.line;
    const bool forward = CGAL::compare_xy(p, q) == CGAL::SMALLER;
    const Exact::Line_2 line = forward ? Exact::Line_2(p, q) : Exact::Line_2(q, p);
    lines_.emplace(segment_key(p, q), EdgeLine{line, p, q});
    return line;
  }
  std::vector<CGAL::Comparison_result> side_;
  std::vector<char> below_on_, above_on_;  // per corner of the part: on the cutting line
  std::unordered_map<Key, ExactPoint2, KeyHash> made_;
  Lines lines_;
};

// Union-find over point objects: equal points of different tiles become one.
class PointMerger {
 public:
  const ExactPoint2& find(const ExactPoint2& p) const {
    const ExactPoint2* r = &p;
    for (auto it = to_.find(identity(*r)); it != to_.end(); it = to_.find(identity(*r))) r = &it->second;
    return *r;
  }
  void unite(const ExactPoint2& keep, const ExactPoint2& drop) {
    const ExactPoint2 &a = find(keep), &b = find(drop);
    if (!a.rep().identical(b.rep())) to_.emplace(identity(b), a);
  }
  bool empty() const { return to_.empty(); }

 private:
  std::unordered_map<std::ptrdiff_t, ExactPoint2> to_;
};
}  // namespace

// Painting in tiles, and joining them.
struct ImageMap::Tiled {
  // (On cache lines of its own: the threads count into theirs all the time.)
  struct alignas(64) Tile {
    double x0, y0, x1, y1;
    std::unique_ptr<Impl> map;
    std::vector<Impl::Shape> shapes;
    std::vector<std::size_t> index;  // the batch's polygon each shape is a part of
    Counters counters;
    std::set<std::pair<int, int>> crossings;
    bool changed = false;
  };

  static bool applies(const Impl& m, std::size_t paints) {
    if (paints > 0 || m.grid.min_depth() < kTileDepth) return false;
    for (auto f = m.arr.faces_begin(); f != m.arr.faces_end(); ++f)
      if (!f->is_unbounded() && f->data() != kBackground) return false;
    return true;
  }

  // The lines of the tiles' sides, one object each: x = i W / side
  // (vertical[i]) and y = j H / side (horizontal[j]), i, j from 0 to side.
  struct Sides {
    std::vector<Exact::Line_2> vertical, horizontal;
    Sides(double width, double height) {
      for (int k = 0; k <= kTileSide; ++k) {
        const double x = width * k / kTileSide, y = height * k / kTileSide;
        vertical.emplace_back(ExactPoint2(x, 0), ExactPoint2(x, 1));
        horizontal.emplace_back(ExactPoint2(0, y), ExactPoint2(1, y));
      }
    }
    const Exact::Line_2& line(int axis, int k) const { return axis == 0 ? vertical[std::size_t(k)] : horizontal[std::size_t(k)]; }
  };

  // The parts of the polygons each tile lists, in tile row j, column i
  // (index j * side + i), in its order, and the lines of their edges.
  static void cut(const std::vector<Impl::Shape>& polygons, const std::vector<std::vector<std::size_t>>& lists,
                  double width, double height, const Sides& sides, std::vector<Tile>& tiles,
                  RingSplitter& splitter) {
    RingSplitter::Points rest, strip, below, above;
    // Each polygon's parts, by tile.
    std::vector<std::vector<std::pair<int, RingSplitter::Points>>> parts(polygons.size());
    std::vector<char> listed(polygons.size(), 0);
    for (const auto& list : lists)
      for (const std::size_t k : list) listed[k] = 1;
    for (std::size_t k = 0; k < polygons.size(); ++k) {
      if (!listed[k]) continue;
      rest = polygons[k][0].points;
      // Band k along `axis` (of `extent`): the part of `from` below its
      // upper line, `from` keeping the rest (the last band takes it all).
      const auto take = [&](RingSplitter::Points& from, int axis, double extent, int k, RingSplitter::Points& band) {
        if (k + 1 < kTileSide) {
          splitter.split(from, axis, extent * (k + 1) / kTileSide, sides.line(axis, k + 1), band, above);
          from.swap(above);
        } else {
          band.swap(from);
          from.clear();
        }
      };
      for (int i = 0; i < kTileSide && !rest.empty(); ++i) {
        take(rest, 0, width, i, strip);
        for (int j = 0; j < kTileSide && !strip.empty(); ++j) {
          take(strip, 1, height, j, below);
          if (!below.empty()) parts[k].emplace_back(j * kTileSide + i, below);
        }
      }
    }
    for (std::size_t n = 0; n < tiles.size(); ++n)
      for (const std::size_t k : lists[n])
        for (const auto& [tile, ring] : parts[k])
          if (tile == int(n)) {
            tiles[n].shapes.push_back({Ring{ring, {}}});
            tiles[n].index.push_back(k);
          }
  }

  // Paints `polygons` (counter-clockwise) into the fresh map `m` in tiles
  // on `threads` threads; m becomes the joined map.
  static bool paint(std::unique_ptr<Impl>& m, const std::vector<Impl::Shape>& polygons,
                    const std::vector<std::vector<std::size_t>>& lists, const BatchCompare& compare, int threads,
                    Counters& counters, std::set<std::pair<int, int>>& crossings) {
    const double width = m->grid.width(), height = m->grid.height();
    // The tiles' corners, one object each, shared by the tiles around them.
    std::vector<ExactPoint2> corner;
    for (int j = 0; j <= kTileSide; ++j)
      for (int i = 0; i <= kTileSide; ++i)
        corner.emplace_back(width * i / kTileSide, height * j / kTileSide);
    const auto corner_at = [&](int i, int j) -> const ExactPoint2& {
      return corner[std::size_t(j * (kTileSide + 1) + i)];
    };
    std::vector<Tile> tiles(kTileSide * kTileSide);
    for (int j = 0; j < kTileSide; ++j)
      for (int i = 0; i < kTileSide; ++i) {
        Tile& t = tiles[std::size_t(j * kTileSide + i)];
        t.x0 = width * i / kTileSide, t.x1 = width * (i + 1) / kTileSide;
        t.y0 = height * j / kTileSide, t.y1 = height * (j + 1) / kTileSide;
      }
    const Sides sides(width, height);
    RingSplitter splitter;
    cut(polygons, lists, width, height, sides, tiles, splitter);
    parallel_for(tiles.size(), threads, [&](std::size_t n) {
      Tile& t = tiles[n];
      const int i = int(n) % kTileSide, j = int(n) / kTileSide;
      t.map = std::make_unique<Impl>(int(width), int(height));
      Impl& tm = *t.map;
      tm.grid = m->grid;
      tm.frame({corner_at(i, j), corner_at(i + 1, j), corner_at(i + 1, j + 1), corner_at(i, j + 1)},
               {sides.line(1, j), sides.line(0, i + 1), sides.line(1, j + 1), sides.line(0, i)});
      // The parts' edges on the lines the splits gave them.
      for (const Impl::Shape& shape : t.shapes)
        for (const Ring& ring : shape)
          for (std::size_t k = 0; k < ring.points.size(); ++k) {
            const ExactPoint2 &a = ring.points[k], &b = ring.points[(k + 1) % ring.points.size()];
            const auto it = splitter.lines().find(segment_key(a, b));
            if (it != splitter.lines().end() && tm.lines.emplace(it->first, it->second.line).second) {
              tm.anchors.push_back(a);
              tm.anchors.push_back(b);
            }
          }
      std::vector<ConstructionGrid::Line> inside;
      for (const ConstructionGrid::Line& l : tm.grid.lines()) {
        const bool vertical = l.x0 == l.x1;
        if (vertical ? l.x0 > t.x0 && l.x0 < t.x1 && l.y0 >= t.y0 && l.y1 <= t.y1
                     : l.y0 > t.y0 && l.y0 < t.y1 && l.x0 >= t.x0 && l.x1 <= t.x1)
          inside.push_back(l);
      }
      tm.fix_lines(inside);
      tm.locator.reset(tm.grid, t.x0, t.y0, t.x1, t.y1);
      if (t.shapes.empty()) return;
      t.changed = tm.paint_shapes(t.shapes, [&](std::size_t k, int existing) { return compare(t.index[k], existing); },
                                  t.counters, t.crossings);
    });
    m = join(tiles, corner, sides, std::move(m->grid));
    // The cut edges' lines, for later paints along them (a shadow on a face).
    for (const auto& [key, edge] : splitter.lines())
      if (m->lines.emplace(key, edge.line).second) {
        m->anchors.push_back(edge.a);
        m->anchors.push_back(edge.b);
      }
    bool changed = false;
    for (const Tile& t : tiles) {
      changed |= t.changed;
      counters.cut_segments += t.counters.cut_segments;
      counters.depth_splits += t.counters.depth_splits;
      counters.faces_relabelled += t.counters.faces_relabelled;
      counters.edges_removed += t.counters.edges_removed;
      m->locator.points += t.map->locator.points;
      m->locator.faces_visited += t.map->locator.faces_visited;
      m->locator.edges_tested += t.map->locator.edges_tested;
      crossings.insert(t.crossings.begin(), t.crossings.end());
    }
    return changed;
  }

  // The tiles' arrangements as one: their inner edges as they are, each
  // tile side the points of both tiles along it, then one sweep of curves
  // that do not cross.
  static std::unique_ptr<Impl> join(std::vector<Tile>& tiles, const std::vector<ExactPoint2>& corner,
                                    const Sides& lines_of_sides, ConstructionGrid grid) {
    const double width = grid.width(), height = grid.height();
    auto whole = std::make_unique<Impl>(int(width), int(height));
    whole->grid = std::move(grid);
    // Each tile's border from its lower-left corner, counter-clockwise,
    // cut at its corners: sides bottom, right, top, left.
    const auto sides_of = [&](const Tile& t, std::size_t n) {
      const int i = int(n) % kTileSide, j = int(n) / kTileSide;
      const ExactPoint2* c[4] = {&corner[std::size_t(j * (kTileSide + 1) + i)],
                                 &corner[std::size_t(j * (kTileSide + 1) + i + 1)],
                                 &corner[std::size_t((j + 1) * (kTileSide + 1) + i + 1)],
                                 &corner[std::size_t((j + 1) * (kTileSide + 1) + i)]};
      std::vector<ExactPoint2> ring;  // clockwise: the outside's hole
      auto h = *t.map->arr.unbounded_face()->inner_ccbs_begin();
      const auto first = h;
      do ring.push_back(h->source()->point());
      while (++h != first);
      std::reverse(ring.begin(), ring.end());
      const auto start = std::find_if(ring.begin(), ring.end(), [&](const ExactPoint2& p) {
        return p.rep().identical(c[0]->rep());
      });
      CGAL_assertion(start != ring.end());
      std::rotate(ring.begin(), start, ring.end());
      ring.push_back(ring.front());
      std::array<std::vector<ExactPoint2>, 4> sides;
      int s = 0;
      for (std::size_t k = 0; k < ring.size(); ++k) {
        sides[std::size_t(s)].push_back(ring[k]);
        if (k > 0 && s < 3 && ring[k].rep().identical(c[s + 1]->rep())) sides[std::size_t(++s)].push_back(ring[k]);
      }
      return sides;
    };
    std::vector<std::array<std::vector<ExactPoint2>, 4>> sides(tiles.size());
    for (std::size_t n = 0; n < tiles.size(); ++n) sides[n] = sides_of(tiles[n], n);

    PointMerger merger;
    std::vector<Segment> segments;
    std::unordered_map<SegmentKey, bool, SegmentKeyHash> fixed;
    // Side s of tile n lies on grid line `axis` = c; a seam's points are
    // both tiles' (the lower or left tile's side, the other's reversed),
    // merged in order along the line.
    const auto lay = [&](const std::vector<ExactPoint2>& points, int axis, int k) {
      const Exact::Line_2& line = lines_of_sides.line(axis, k);
      for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        const ExactPoint2 &a = merger.find(points[k]), &b = merger.find(points[k + 1]);
        segments.push_back(Impl::on(line, a, b));
        fixed[segment_key(a, b)] = true;
      }
    };
    const auto merged = [&](const std::vector<ExactPoint2>& a, std::vector<ExactPoint2> b, int along) {
      std::reverse(b.begin(), b.end());
      std::vector<ExactPoint2> out;
      std::size_t i = 0, k = 0;
      while (i < a.size() || k < b.size()) {
        if (k == b.size() || (i < a.size() && a[i].rep().identical(b[k].rep()))) {
          if (k < b.size()) ++k;
          out.push_back(a[i++]);
          continue;
        }
        if (i == a.size()) {
          out.push_back(b[k++]);
          continue;
        }
        const CGAL::Comparison_result r = CGAL::compare(coordinate(a[i], along), coordinate(b[k], along));
        if (r == CGAL::EQUAL) {
          merger.unite(a[i], b[k++]);
          out.push_back(a[i++]);
        } else if (r == CGAL::SMALLER) {
          out.push_back(a[i++]);
        } else {
          out.push_back(b[k++]);
        }
      }
      return out;
    };
    for (int j = 0; j < kTileSide; ++j)
      for (int i = 0; i < kTileSide; ++i) {
        const std::size_t n = std::size_t(j * kTileSide + i);
        // Bottom and left: the screen's border, or laid with the tile below or to the left.
        if (j == 0) lay(sides[n][0], 1, j);
        if (i == 0) {
          std::vector<ExactPoint2> up(sides[n][3].rbegin(), sides[n][3].rend());
          lay(up, 0, i);
        }
        // Right and top: the border, or the seam with the next tile.
        if (i + 1 < kTileSide) lay(merged(sides[n][1], sides[n + 1][3], 1), 0, i + 1);
        else lay(sides[n][1], 0, i + 1);
        if (j + 1 < kTileSide) {
          std::vector<ExactPoint2> left_to_right(sides[n][2].rbegin(), sides[n][2].rend());
          std::vector<ExactPoint2> above = sides[n + kTileSide][0];
          std::reverse(above.begin(), above.end());
          lay(merged(left_to_right, above, 0), 1, j + 1);
        } else {
          std::vector<ExactPoint2> left_to_right(sides[n][2].rbegin(), sides[n][2].rend());
          lay(left_to_right, 1, j + 1);
        }
      }
    // Inner edges, their faces' labels by directed endpoint objects.
    std::unordered_map<SegmentKey, int, SegmentKeyHash> left_label;  // (source, target) -> the face on its left
    std::vector<ExactPoint2> isolated;
    for (Tile& t : tiles) {
      Arrangement& arr = t.map->arr;
      for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
        const Halfedge_handle h = e;
        if (h->face()->is_unbounded() || h->twin()->face()->is_unbounded()) continue;
        const ExactPoint2 &a = merger.find(h->source()->point()), &b = merger.find(h->target()->point());
        segments.push_back(Impl::on(h->curve().line(), a, b));
        fixed[segment_key(a, b)] = h->data().fixed;
        left_label[{identity(a), identity(b)}] = h->face()->data();
        left_label[{identity(b), identity(a)}] = h->twin()->face()->data();
      }
      for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v)
        if (v->is_isolated()) isolated.push_back(merger.find(v->point()));
      for (const auto& [key, line] : t.map->lines) whole->lines.emplace(key, line);
      whole->anchors.insert(whole->anchors.end(), t.map->anchors.begin(), t.map->anchors.end());
      whole->facts.merge(t.map->facts);
    }
    Arrangement& arr = whole->arr;
    arr.unbounded_face()->set_data(kOutside);
    CGAL::insert_non_intersecting_curves(arr, segments.begin(), segments.end());
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
      const auto it = fixed.find(segment_key(e->source()->point(), e->target()->point()));
      CGAL_assertion(it != fixed.end());
      const EdgeData data{it != fixed.end() && it->second};
      e->set_data(data);
      e->twin()->set_data(data);
    }
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
      if (f->is_unbounded()) continue;
      int label = kBackground;
      bool found = false;
      auto c = f->outer_ccb();
      const auto first = c;
      do {
        const auto it = left_label.find({identity(c->source()->point()), identity(c->target()->point())});
        if (it != left_label.end()) label = it->second, found = true;
      } while (!found && ++c != first);
      CGAL_assertion(found);
      f->set_data(label);
    }
    whole->locator.reset(whole->grid);
    for (const ExactPoint2& p : isolated) CGAL::insert_point(arr, p, whole->locator);
    return whole;
  }
};

bool ImageMap::paint_batch(const std::vector<std::vector<ExactPoint2>>& input, const BatchCompare& compare) {
  if (input.empty()) return false;
  if (paint_recorder())
    for (std::size_t k = 0; k < input.size(); ++k) paint_recorder()(input[k], compare(k, kBackground).label);
  Impl& m = *impl_;
  ++counters_.batches;
  counters_.paints += input.size();
  std::vector<Impl::Shape> polygons;
  polygons.reserve(input.size());
  for (const auto& p : input) polygons.push_back({counter_clockwise(p)});
  return m.paint_shapes(polygons, compare, counters_, crossings_);
}

ConstructionGrid::Cell ImageMap::tile(int n) const {
  const double w = width_, h = height_;
  const int i = n % kTileSide, j = n / kTileSide;
  return {w * i / kTileSide, h * j / kTileSide, w * (i + 1) / kTileSide, h * (j + 1) / kTileSide};
}

bool ImageMap::tileable() const { return Tiled::applies(*impl_, counters_.paints); }

bool ImageMap::paint_tiles(const std::vector<std::vector<ExactPoint2>>& input,
                           const std::vector<std::vector<std::size_t>>& tiles, const BatchCompare& compare) {
  CGAL_precondition(tileable() && tiles.size() == std::size_t(kTiles));
  if (input.empty()) return false;
  if (paint_recorder())
    for (std::size_t k = 0; k < input.size(); ++k) paint_recorder()(input[k], compare(k, kBackground).label);
  ++counters_.batches;
  counters_.paints += input.size();
  std::vector<Impl::Shape> polygons;
  polygons.reserve(input.size());
  for (const auto& p : input) polygons.push_back({counter_clockwise(p)});
  return Tiled::paint(impl_, polygons, tiles, compare, threads_, counters_, crossings_);
}

bool ImageMap::paint_shapes(const std::vector<std::vector<Ring>>& shapes, const BatchCompare& compare) {
  if (shapes.empty()) return false;
  ++counters_.batches;
  counters_.paints += shapes.size();
  return impl_->paint_shapes(shapes, [&](std::size_t k, int existing) {
    Comparison c = compare(k, existing);
    CGAL_assertion(c.kind != Comparison::crossing);
    return c;
  }, counters_, crossings_);
}

std::optional<ImageMap::Line> ImageMap::line_of(const ExactPoint2& a, const ExactPoint2& b) const {
  const Exact::Line_2* line = impl_->line_of(a, b);
  return line ? std::optional<Line>(*line) : std::nullopt;
}

std::vector<ImageMap::Ring> ImageMap::union_of(const std::vector<Ring>& polygons, int width, int height) {
  if (polygons.size() == 1) return {counter_clockwise(polygons[0])};
  // By winding numbers. Counter-clockwise, each polygon winds once around
  // its inside; the union is where the sum of their windings is positive.
  // An edge two polygons share by its very points, traversed both ways,
  // adds nothing to that sum: only what is left (for the shadow of a mesh
  // patch, its outline) goes into the map, each edge with its net count,
  // and a face's winding number follows from its neighbour's across an
  // edge by that count.
  std::vector<Ring> rings;
  rings.reserve(polygons.size());
  for (const Ring& p : polygons) rings.push_back(counter_clockwise(p));
  struct Net {
    ExactPoint2 a, b;  // a: the end with the lower identity
    std::optional<Line> line;
    int count = 0;     // times traversed a -> b, less times b -> a
  };
  std::unordered_map<SegmentKey, Net, SegmentKeyHash> nets;
  for (const Ring& r : rings)
    for (std::size_t k = 0; k < r.points.size(); ++k) {
      const ExactPoint2& p = r.points[k];
      const ExactPoint2& q = r.points[(k + 1) % r.points.size()];
      const bool forward = identity(p) < identity(q);
      auto [it, added] = nets.emplace(segment_key(p, q), Net{forward ? p : q, forward ? q : p, {}, 0});
      if (added && !r.lines.empty()) it->second.line = r.lines[k];
      it->second.count += forward ? 1 : -1;
    }
  std::vector<const Net*> left;
  for (const auto& [key, net] : nets)
    if (net.count != 0) left.push_back(&net);
  if (left.empty()) return painted_union(rings, width, height);
  // Segments known to share a line (one line object, or one line x = c or
  // y = c with c a double: a face's edge that several shadows run along,
  // the screen border) may overlap: each such group is cut at all their
  // ends into pieces with summed counts, so that the sweep meets no
  // overlap (its handling of chains of overlaps is what we spare).
  std::deque<Net> pieces;  // stable addresses for `left`
  {
    auto double_line = [](const Net& n, int axis, double& v) {
      const auto a = CGAL::to_interval(axis == 0 ? n.a.x() : n.a.y()), b = CGAL::to_interval(axis == 0 ? n.b.x() : n.b.y());
      if (a.first != a.second || b.first != b.second || a.first != b.first) return false;
      v = a.first;
      return true;
    };
    std::map<std::tuple<int, std::ptrdiff_t, double>, std::vector<const Net*>> groups;
    for (const Net* n : left) {
      double v;
      if (double_line(*n, 0, v)) groups[{0, 0, v}].push_back(n);
      else if (double_line(*n, 1, v)) groups[{1, 0, v}].push_back(n);
      else if (n->line) groups[{2, n->line->rep().id(), 0.0}].push_back(n);
    }
    const SegmentTraits::Compare_xy_2 compare_xy;
    std::unordered_set<const Net*> merged;
    for (auto& [key, group] : groups) {
      if (group.size() < 2) continue;
      // Each segment's count along the group's direction (lexicographic xy).
      std::vector<ExactPoint2> ends;
      for (const Net* n : group) {
        ends.push_back(n->a);
        ends.push_back(n->b);
        merged.insert(n);
      }
      std::sort(ends.begin(), ends.end(),
                [&](const ExactPoint2& p, const ExactPoint2& q) { return compare_xy(p, q) == CGAL::SMALLER; });
      ends.erase(std::unique(ends.begin(), ends.end(),
                             [&](const ExactPoint2& p, const ExactPoint2& q) { return compare_xy(p, q) == CGAL::EQUAL; }),
                 ends.end());
      for (std::size_t k = 0; k + 1 < ends.size(); ++k) {
        int count = 0;
        for (const Net* n : group) {
          const bool up = compare_xy(n->a, n->b) == CGAL::SMALLER;
          const ExactPoint2 &lo = up ? n->a : n->b, &hi = up ? n->b : n->a;
          if (compare_xy(lo, ends[k]) != CGAL::LARGER && compare_xy(ends[k + 1], hi) != CGAL::LARGER)
            count += up ? n->count : -n->count;
        }
        if (count == 0) continue;
        pieces.push_back(Net{ends[k], ends[k + 1], group.front()->line, count});
      }
    }
    if (!merged.empty()) {
      left.erase(std::remove_if(left.begin(), left.end(), [&](const Net* n) { return merged.count(n) > 0; }),
                 left.end());
      for (const Net& n : pieces) left.push_back(&n);
      if (left.empty()) return painted_union(rings, width, height);
    }
  }
  // The same order on every run (the map does not depend on hashing).
  std::sort(left.begin(), left.end(), [](const Net* x, const Net* y) {
    return identity(x->a) < identity(y->a) || (identity(x->a) == identity(y->a) && identity(x->b) < identity(y->b));
  });
  ImageMap map(width, height);
  Impl& m = *map.impl_;
  std::vector<Segment> segments;
  for (const Net* n : left) segments.push_back(m.segment(n->a, n->b, n->line));
  CGAL::insert(m.arr, segments.begin(), segments.end());
  // Each halfedge's net count, from the segments on its line that hold it:
  // the segments on its line object, or, on a line x = c or y = c for a
  // double c (the screen border, where shadows are cut), the segments on
  // that line, whatever the line object the map kept there.
  std::unordered_map<std::ptrdiff_t, std::vector<const Net*>> on_line;
  std::map<std::pair<int, double>, std::vector<const Net*>> on_double_line;
  auto double_line = [](const ExactPoint2& p, const ExactPoint2& q, int axis, double& v) {
    const auto a = CGAL::to_interval(axis == 0 ? p.x() : p.y()), b = CGAL::to_interval(axis == 0 ? q.x() : q.y());
    if (a.first != a.second || b.first != b.second || a.first != b.first) return false;
    v = a.first;
    return true;
  };
  for (const Net* n : left) {
    on_line[m.lines.at(segment_key(n->a, n->b)).rep().id()].push_back(n);
    double v;
    for (int axis = 0; axis < 2; ++axis)
      if (double_line(n->a, n->b, axis, v)) on_double_line[{axis, v}].push_back(n);
  }
  const SegmentTraits::Compare_xy_2 compare_xy;
  auto count = [&](Halfedge_handle h) {
    const ExactPoint2 &s = h->source()->point(), &t = h->target()->point();
    const std::vector<const Net*>* candidates = nullptr;
    double v;
    for (int axis = 0; axis < 2 && !candidates; ++axis)
      if (double_line(s, t, axis, v)) {
        const auto it = on_double_line.find({axis, v});
        if (it != on_double_line.end()) candidates = &it->second;
      }
    if (!candidates) {
      const auto it = on_line.find(h->curve().line().rep().id());
      if (it == on_line.end()) return 0;
      candidates = &it->second;
    }
    const CGAL::Comparison_result way = compare_xy(s, t);
    int c = 0;
    for (const Net* n : *candidates) {
      const bool up = compare_xy(n->a, n->b) == CGAL::SMALLER;
      const ExactPoint2 &lo = up ? n->a : n->b, &hi = up ? n->b : n->a;
      const ExactPoint2 &first = way == CGAL::SMALLER ? s : t, &last = way == CGAL::SMALLER ? t : s;
      if (compare_xy(lo, first) == CGAL::LARGER || compare_xy(last, hi) == CGAL::LARGER) continue;
      c += (compare_xy(n->a, n->b) == way) ? n->count : -n->count;
    }
    return c;
  };
  std::unordered_map<const void*, int> counts;
  for (auto h = m.arr.halfedges_begin(); h != m.arr.halfedges_end(); ++h) counts[&*h] = count(h);
  // Closed polygons balance at every vertex; a count lost where segments
  // on different line objects overlap would not: then paint instead.
  for (auto v = m.arr.vertices_begin(); v != m.arr.vertices_end(); ++v) {
    if (v->is_isolated()) continue;
    int balance = 0;
    auto around = v->incident_halfedges();
    const auto first = around;
    do balance += counts.at(&*around);
    while (++around != first);
    if (balance != 0) return painted_union(rings, width, height);
  }
  // Winding numbers from the outside (0) across every edge.
  constexpr int kIn = 0, kOut = 1;
  std::unordered_map<const void*, int> winding{{&*m.arr.unbounded_face(), 0}};
  std::vector<Face_handle> queue{m.arr.unbounded_face()};
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const Face_handle f = queue[i];
    const int w = winding.at(&*f);
    if (!f->is_unbounded()) f->set_data(w > 0 ? kIn : kOut);
    auto visit = [&](Ccb_halfedge_circulator c) {
      const auto c0 = c;
      do {
        const Face_handle g = c->twin()->face();
        if (winding.emplace(&*g, w - counts.at(&*c)).second) queue.push_back(g);
      } while (++c != c0);
    };
    if (!f->is_unbounded()) visit(f->outer_ccb());
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) visit(*hole);
  }
  return map.boundary_of([](int label) { return label == kIn; });
}

std::vector<ImageMap::Ring> ImageMap::painted_union(const std::vector<Ring>& rings, int width, int height) {
  constexpr int kIn = 0;
  ImageMap map(width, height);
  std::vector<glm::dvec2> corners;
  for (const auto& p : rings)
    for (const auto& v : p.points) corners.emplace_back(CGAL::to_double(v.x()), CGAL::to_double(v.y()));
  map.set_grid(ConstructionGrid(width, height, std::move(corners), 64, 0));
  std::vector<Impl::Shape> shapes;
  shapes.reserve(rings.size());
  for (const Ring& p : rings) shapes.push_back({p});
  Impl& m = *map.impl_;
  // One segment at a time: this is the fallback for rings whose collinear
  // overlaps are not all known, on which CGAL's sweep can fail (see
  // insert_by_sweep).
  for (const Ring& r : rings)
    for (std::size_t k = 0; k < r.points.size(); ++k)
      m.insert(r.points[k], r.points[(k + 1) % r.points.size()], Vertex_handle(),
               r.lines.empty() ? std::nullopt : r.lines[k]);
  const Comparison in{Comparison::nearer, {}, kIn};
  // The faces inside are labelled, not merged: the boundary walk goes
  // round the edges between them.
  m.resolve(shapes, [&](std::size_t, int) -> const Comparison& { return in; }, map.counters_, map.crossings_, false);
  ++map.counters_.paints;
  return map.boundary_of([](int label) { return label == kIn; });
}

std::vector<ImageMap::Ring> ImageMap::boundary_of(const std::function<bool(int)>& inside) const {
  std::vector<Ring> rings;
  Arrangement& arr = impl_->arr;
  std::unordered_set<const void*> done;
  // From each halfedge with the union on its left and not on its right,
  // on to the next such halfedge around its target.
  auto on_boundary = [&](Halfedge_handle h) { return inside(h->face()->data()) && !inside(h->twin()->face()->data()); };
  for (auto e = arr.halfedges_begin(); e != arr.halfedges_end(); ++e) {
    const Halfedge_handle first = e;
    if (!on_boundary(first) || done.count(&*first)) continue;
    // Start at a corner: where the halfedge before it lies on another line.
    Halfedge_handle start = first;
    for (;;) {
      Halfedge_handle before = start->prev();
      while (!on_boundary(before)) before = before->twin()->prev();
      if (!on_line(before, start->curve().line()) || before == first) break;
      start = before;
    }
    Ring ring;
    Halfedge_handle h = start;
    ring.points.push_back(h->source()->point());
    ring.lines.emplace_back(h->curve().line());
    do {
      done.insert(&*h);
      Halfedge_handle next = h->next();
      while (!on_boundary(next)) next = next->twin()->next();
      // A vertex between two pieces of one inserted segment is no corner.
      if (next != start && !on_line(next, h->curve().line())) {
        ring.points.push_back(h->target()->point());
        ring.lines.emplace_back(next->curve().line());
      }
      h = next;
    } while (h != start);
    if (ring.points.size() >= 3) rings.push_back(std::move(ring));
  }
  return rings;
}

std::size_t ImageMap::absorb_slivers(double width) {
  Impl& m = *impl_;
  const auto at = [](const ExactPoint2& p) {
    const auto x = CGAL::to_interval(p.x()), y = CGAL::to_interval(p.y());
    return glm::dvec2(0.5 * (x.first + x.second), 0.5 * (y.first + y.second));
  };
  std::vector<std::pair<Face_handle, int>> relabel;
  std::unordered_map<int, double> shared;  // neighbour label -> boundary length shared with it
  for (auto f = m.arr.faces_begin(); f != m.arr.faces_end(); ++f) {
    if (f->data() == kOutside || !f->has_outer_ccb()) continue;
    double twice_area = 0, perimeter = 0;
    shared.clear();
    const auto walk = [&](auto ccb) {
      const glm::dvec2 origin = at(ccb->source()->point());
      const auto first = ccb;
      do {
        const glm::dvec2 a = at(ccb->source()->point()) - origin, b = at(ccb->target()->point()) - origin;
        twice_area += a.x * b.y - a.y * b.x;
        const double length = glm::length(b - a);
        perimeter += length;
        const int across = ccb->twin()->face()->data();
        if (across != kOutside && ccb->twin()->face() != Face_handle(f)) shared[across] += length;
      } while (++ccb != first);
    };
    walk(f->outer_ccb());
    for (auto h = f->holes_begin(); h != f->holes_end(); ++h) walk(*h);
    if (!(std::fabs(twice_area) / 2 < width * perimeter) || shared.empty()) continue;
    const auto longest = std::max_element(shared.begin(), shared.end(), [](const auto& a, const auto& b) {
      return a.second < b.second || (a.second == b.second && a.first > b.first);  // ties: the lower label
    });
    if (longest->first != f->data()) relabel.emplace_back(f, longest->first);
  }
  for (const auto& [f, label] : relabel) f->set_data(label);
  return relabel.size();
}

void ImageMap::merge_equal(const std::function<long(int)>& key) {
  Impl& m = *impl_;
  std::vector<Halfedge_handle> edges;
  for (auto e = m.arr.edges_begin(); e != m.arr.edges_end(); ++e) {
    // The grid has done its work: only the screen border stays fixed.
    if (e->data().fixed && e->face()->data() != kOutside && e->twin()->face()->data() != kOutside) {
      e->set_data(EdgeData());
      e->twin()->set_data(EdgeData());
    }
    edges.push_back(e);
  }
  auto same = [&](int a, int b) { return a != kOutside && b != kOutside && key(a) == key(b); };
  counters_.edges_removed += m.remove_redundant(edges, same);
  // However the edges were inserted (one segment, or pieces of one line
  // inserted apart), no vertex is left between two edges in line.
  std::vector<Vertex_handle> vertices;
  for (auto v = m.arr.vertices_begin(); v != m.arr.vertices_end(); ++v)
    if (v->degree() == 2) vertices.push_back(v);
  m.straighten(vertices);
}

void ImageMap::relabel(const std::function<int(int)>& relabel) {
  Impl& m = *impl_;
  for (auto f = m.arr.faces_begin(); f != m.arr.faces_end(); ++f)
    if (f->data() != kOutside) f->set_data(relabel(f->data()));
  std::vector<Halfedge_handle> edges;
  for (auto e = m.arr.edges_begin(); e != m.arr.edges_end(); ++e) edges.push_back(e);
  counters_.edges_removed += m.remove_redundant(edges, [](int a, int b) { return a == b; });
}

std::set<int> ImageMap::labels() const {
  std::set<int> out;
  for (auto f = impl_->arr.faces_begin(); f != impl_->arr.faces_end(); ++f)
    if (f->data() != kOutside) out.insert(f->data());
  return out;
}

std::vector<ImageMap::LabelBox> ImageMap::label_boxes() const {
  std::vector<LabelBox> out;
  for (auto f = impl_->arr.faces_begin(); f != impl_->arr.faces_end(); ++f) {
    if (f->data() == kOutside) continue;
    LabelBox b{f->data(), INFINITY, INFINITY, -INFINITY, -INFINITY};
    auto c = f->outer_ccb();
    const auto first = c;
    do {
      const auto ix = CGAL::to_interval(c->target()->point().x());
      const auto iy = CGAL::to_interval(c->target()->point().y());
      b.x0 = std::min(b.x0, ix.first);
      b.x1 = std::max(b.x1, ix.second);
      b.y0 = std::min(b.y0, iy.first);
      b.y1 = std::max(b.y1, iy.second);
    } while (++c != first);
    out.push_back(b);
  }
  return out;
}

std::vector<std::pair<int, double>> ImageMap::face_areas() const {
  const auto shoelace = [](auto ccb) {
    // Differences from the first vertex rounded from their exact values
    // (evaluated exactly only where intervals are too wide: a sliver's
    // width is far below the ulp of its coordinates).
    const ExactPoint2& o = ccb->source()->point();
    const auto difference = [](const Exact::FT& p, const Exact::FT& q) {
      const auto a = CGAL::to_interval(p), b = CGAL::to_interval(q);
      const double d = 0.5 * (a.first + a.second) - 0.5 * (b.first + b.second);
      const double error = (a.second - a.first) + (b.second - b.first);
      return error <= 1e-10 * std::fabs(d) ? d : CGAL::to_double(p - q);
    };
    const auto from_origin = [&](const ExactPoint2& p) {
      if (p.rep().identical(o.rep())) return glm::dvec2(0, 0);
      return glm::dvec2(difference(p.x(), o.x()), difference(p.y(), o.y()));
    };
    double twice = 0;
    const auto first = ccb;
    glm::dvec2 a = from_origin(ccb->source()->point());
    do {
      const glm::dvec2 b = from_origin(ccb->target()->point());
      twice += a.x * b.y - a.y * b.x;
      a = b;
    } while (++ccb != first);
    return twice / 2;
  };
  std::vector<std::pair<int, double>> out;
  for (auto f = impl_->arr.faces_begin(); f != impl_->arr.faces_end(); ++f) {
    if (f->data() == kOutside || !f->has_outer_ccb()) continue;
    double area = shoelace(f->outer_ccb());
    for (auto h = f->holes_begin(); h != f->holes_end(); ++h) area += shoelace(*h);  // holes turn the other way
    out.emplace_back(f->data(), std::fabs(area));
  }
  return out;
}

std::size_t ImageMap::face_count() const { return impl_->arr.number_of_faces(); }
std::size_t ImageMap::edge_count() const { return impl_->arr.number_of_edges(); }
std::size_t ImageMap::vertex_count() const { return impl_->arr.number_of_vertices(); }

std::vector<ImageMap::Edge> ImageMap::edges() const {
  std::vector<Edge> out;
  for (auto e = impl_->arr.edges_begin(); e != impl_->arr.edges_end(); ++e)
    out.push_back({e->source()->point(), e->target()->point(), e->face()->data(), e->twin()->face()->data()});
  return out;
}

bool ImageMap::is_valid() const {
  const Arrangement& arr = impl_->arr;
  if (!arr.is_valid()) return false;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if ((f->data() == kOutside) != (&*f == &*arr.unbounded_face())) return false;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    if (!e->data().fixed && e->face()->data() == e->twin()->face()->data()) return false;
  return true;
}

}  // namespace faisceau
