#include "gmap/image_map.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include <CGAL/Arr_observer.h>
#include <CGAL/Arr_point_location_result.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Polygon_2_algorithms.h>

#include "gmap/image_arrangement.h"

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

// Faces created by a split keep the label of the face they came from, and
// new vertices enter an index by the identity of their point, so that a
// point the caller passes again (the same exact object, e.g. a mesh vertex
// shared by neighbouring faces) is found without an exact comparison.
class Bookkeeper : public CGAL::Arr_observer<Arrangement> {
 public:
  explicit Bookkeeper(Arrangement& arr) : CGAL::Arr_observer<Arrangement>(arr) {}
  void after_split_face(Face_handle f, Face_handle new_f, bool) override { new_f->set_data(f->data()); }
  void after_create_edge(Halfedge_handle e) override {
    e->set_data(current);
    e->twin()->set_data(current);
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

  EdgeData current;  // what edges created now lie on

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
RingHit locate_in_ccb(Ccb_halfedge_circulator c, const ExactPoint2& p) {
  RingHit hit;
  const auto first = c;
  do {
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

  // Grid lines at i·cell for 0 <= i < nx, and the border at i = nx.
  void reset(double cell, int nx, int ny, int width, int height) {
    cell_ = cell;
    nx_ = nx;
    ny_ = ny;
    corners_.assign(std::size_t(nx + 1) * (ny + 1), Vertex_handle());
    auto index = [&](const ExactFT& c, int n, int size) {
      if (c == ExactFT(size)) return n;
      const int i = int(std::lround(CGAL::to_double(c) / cell));
      return i >= 0 && i < n && ExactFT(i * cell) == c ? i : -1;
    };
    for (auto v = arr_->vertices_begin(); v != arr_->vertices_end(); ++v) {
      const int i = index(v->point().x(), nx, width), j = index(v->point().y(), ny, height);
      if (i >= 0 && j >= 0) corners_[std::size_t(j) * (nx + 1) + i] = v;
    }
    CGAL_assertion(std::find(corners_.begin(), corners_.end(), Vertex_handle()) == corners_.end());
  }

  // A vertex near the points to come (the other end of the segment being
  // inserted): the search starts around it, then around the grid corner.
  Vertex_handle hint;

  result_type locate(const ExactPoint2& p) const {
    using R = CGAL::Arr_point_location_result<Arrangement>;
    const Vertex_handle known = book_->identical(p);
    if (known != Vertex_handle()) return R::make_result(Vertex_const_handle(known));
    std::vector<Face_handle> queue;
    std::unordered_set<const void*> seen;
    auto push = [&](Face_handle f) {
      if (!f->is_unbounded() && seen.insert(&*f).second) queue.push_back(f);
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
  Vertex_handle corner(const ExactPoint2& p) const {
    const int i = std::clamp(int(std::lround(CGAL::to_double(p.x()) / cell_)), 0, nx_);
    const int j = std::clamp(int(std::lround(CGAL::to_double(p.y()) / cell_)), 0, ny_);
    return corners_[std::size_t(j) * (nx_ + 1) + i];
  }

  Arrangement* arr_;
  const Bookkeeper* book_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<Vertex_handle> corners_;
};

// The key of segment a-b in EdgeData.
EdgeData segment_key(const ExactPoint2& a, const ExactPoint2& b) {
  const std::ptrdiff_t i = identity(a), j = identity(b);
  return {false, std::min(i, j), std::max(i, j)};
}
bool on_segment(const EdgeData& d, const EdgeData& key) { return d.s0 == key.s0 && d.s1 == key.s1 && d.s0 != 0; }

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

struct ImageMap::Impl {
  Arrangement arr;
  Bookkeeper book{arr};
  GridLocator locator{arr, book};

  Vertex_handle vertex_at(const ExactPoint2& p) {
    const Vertex_handle v = book.identical(p);
    if (v != Vertex_handle()) return v;
    const auto located = locator.locate(p);
    const Vertex_const_handle* found = boost::get<Vertex_const_handle>(&located);
    CGAL_assertion(found != nullptr);
    return arr.non_const_handle(*found);
  }

  // Inserts segment a-b unless a chain of edges from these very points
  // already covers it (the common case of an edge shared by two mesh
  // faces, perhaps cut by the grid or other edges since).
  void insert(const ExactPoint2& a, const ExactPoint2& b) {
    Vertex_handle v = book.identical(a), previous;
    while (v != Vertex_handle()) {
      const Halfedge_handle h = next_along(v, previous, a, b);
      if (h == Halfedge_handle()) break;
      previous = v;
      v = h->target();
      if (v->point().rep().identical(b.rep())) return;
    }
    // Keep the endpoints alive: their identities name the segment's edges.
    anchors.push_back(a);
    anchors.push_back(b);
    book.current = segment_key(a, b);
    locator.hint = book.identical(b);
    if (locator.hint == Vertex_handle()) locator.hint = book.identical(a);
    CGAL::insert(arr, Segment(a, b), locator);
    locator.hint = Vertex_handle();
    book.current = EdgeData();
  }
  std::vector<ExactPoint2> anchors;

  // The next halfedge from v along the segment a -> b (b not reached yet;
  // `previous` the vertex the walk came from), or none.
  Halfedge_handle next_along(Vertex_handle v, Vertex_handle previous, const ExactPoint2& a,
                             const ExactPoint2& b) {
    if (v->is_isolated()) return Halfedge_handle();
    const Halfedge_handle direct = edge_to(v, b);
    if (direct != Halfedge_handle()) return direct;
    // An edge created by inserting a-b itself lies on it: no test needed.
    const EdgeData key = segment_key(a, b);
    {
      auto around = v->incident_halfedges();
      const auto first = around;
      do {
        const Halfedge_handle out = around->twin();
        if (on_segment(out->data(), key) && out->target() != previous) return out;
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

  // The halfedges along the polygon's boundary, each directed so that the
  // polygon is on its left (the polygon is counter-clockwise).
  std::vector<Halfedge_handle> boundary(const std::vector<ExactPoint2>& polygon) {
    std::vector<Halfedge_handle> out;
    const std::size_t n = polygon.size();
    for (std::size_t k = 0; k < n; ++k) {
      const ExactPoint2& a = polygon[k];
      const ExactPoint2& b = polygon[(k + 1) % n];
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
    return out;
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
    for (const Halfedge_handle h : redundant) arr.remove_edge(h, false, false);
    for (const Vertex_handle v : touched) {
      if (v->is_isolated()) {
        book.forget(v);
        arr.remove_isolated_vertex(v);
      } else if (v->degree() == 2) {
        const Halfedge_handle e1 = v->incident_halfedges();                     // ends at v
        const Halfedge_handle e2 = std::next(v->incident_halfedges())->twin();  // starts at v
        const ExactPoint2& a = e1->source()->point();
        const ExactPoint2& c = e2->target()->point();
        // Two edges on one inserted segment are collinear: no test needed.
        const bool one_segment = on_segment(e1->data(), e2->data());
        if (one_segment || (filtered_orientation(a, v->point(), c) == CGAL::ZERO && CGAL::collinear(a, v->point(), c))) {
          book.forget(v);
          arr.merge_edge(e1, e2, Segment(a, c));
        }
      }
    }
    return redundant.size();
  }
};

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

ImageMap::ImageMap(int width, int height, double cell) : impl_(std::make_unique<Impl>()) {
  Arrangement& arr = impl_->arr;
  arr.unbounded_face()->set_data(kOutside);
  // The screen border and the construction grid, by one sweep. Grid lines
  // sit at integer multiples of the cell size (exact doubles).
  const int nx = std::max(1, int(std::ceil(width / cell))), ny = std::max(1, int(std::ceil(height / cell)));
  cell_ = cell;
  cells_x_ = nx;
  cells_y_ = ny;
  width_ = width;
  height_ = height;
  std::vector<Segment> lines;
  const ExactFT w(width), h(height);
  lines.emplace_back(ExactPoint2(0, 0), ExactPoint2(w, 0));
  lines.emplace_back(ExactPoint2(w, 0), ExactPoint2(w, h));
  lines.emplace_back(ExactPoint2(w, h), ExactPoint2(0, h));
  lines.emplace_back(ExactPoint2(0, h), ExactPoint2(0, 0));
  for (int i = 1; i < nx; ++i)
    if (i * cell < width) lines.emplace_back(ExactPoint2(i * cell, 0), ExactPoint2(i * cell, h));
  for (int j = 1; j < ny; ++j)
    if (j * cell < height) lines.emplace_back(ExactPoint2(0, j * cell), ExactPoint2(w, j * cell));
  CGAL::insert(arr, lines.begin(), lines.end());
  for (auto e = arr.halfedges_begin(); e != arr.halfedges_end(); ++e) e->set_data({true, 0, 0});
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if (!f->is_unbounded()) f->set_data(kBackground);
  impl_->locator.reset(cell, nx, ny, width, height);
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

bool ImageMap::paint(const std::vector<ExactPoint2>& input, const Compare& compare) {
  if (paint_recorder()) paint_recorder()(input, compare(kBackground).label);
  Impl& m = *impl_;
  ++counters_.paints;
  std::vector<ExactPoint2> polygon = input;
  // Convex with no three consecutive vertices collinear: any three tell the
  // orientation (CGAL's polygon orientation starts from the leftmost vertex,
  // an exact evaluation whenever an edge is vertical).
  if (CGAL::orientation(polygon[0], polygon[1], polygon[2]) == CGAL::CLOCKWISE)
    std::reverse(polygon.begin(), polygon.end());
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) m.insert(polygon[k], polygon[(k + 1) % n]);
  counters_.cut_segments += n;

  std::map<int, Comparison> verdicts;
  auto verdict = [&](int existing) -> const Comparison& {
    auto it = verdicts.find(existing);
    if (it == verdicts.end()) it = verdicts.emplace(existing, compare(existing)).first;
    return it->second;
  };

  // Where the new face crosses a face it overlaps, the exact line of equal
  // depth splits the map first, only across the faces it crosses.
  std::vector<Halfedge_handle> wall = m.boundary(polygon);
  std::vector<Face_handle> faces = m.inside(wall);
  std::map<int, std::vector<Face_handle>> crossed;
  for (const Face_handle f : faces) {
    const Comparison& c = verdict(f->data());
    if (c.label == f->data()) continue;
    if (c.kind == Comparison::crossing && sign_over(f, c.nearer_where) == CGAL::ZERO)
      crossed[f->data()].push_back(f);
  }
  // Every split line is found before any is inserted: an insertion splits
  // faces, and a face handle kept in `crossed` then names only part of its
  // former face, which would cut the next line short.
  std::vector<std::pair<ExactPoint2, ExactPoint2>> splits;
  for (const auto& [other, where] : crossed) {
    ExactPoint2 p, q;
    if (clip_line(clip_to_faces(polygon, where), verdicts[other].nearer_where, p, q)) {
      splits.emplace_back(p, q);
      crossings_.insert({verdicts[other].label, other});
    }
  }
  for (const auto& [p, q] : splits) {
    m.insert(p, q);
    ++counters_.depth_splits;
  }
  if (!crossed.empty()) {
    wall = m.boundary(polygon);
    faces = m.inside(wall);
  }

  bool changed = false;
  for (const Face_handle f : faces) {
    const int existing = f->data();
    const Comparison& c = verdict(existing);
    if (c.label == existing) continue;
    const bool wins = c.kind == Comparison::nearer ||
                      (c.kind == Comparison::crossing && sign_over(f, c.nearer_where) == CGAL::POSITIVE);
    if (!wins) continue;
    f->set_data(c.label);
    ++counters_.faces_relabelled;
    changed = true;
  }

  // Keep faces maximal: remove every edge inside or around the polygon with
  // the same label on both sides.
  std::vector<Halfedge_handle> edges = wall;
  for (const Face_handle f : faces) {
    auto visit = [&](Ccb_halfedge_circulator c) {
      const auto first = c;
      do edges.push_back(c);
      while (++c != first);
    };
    visit(f->outer_ccb());
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) visit(*hole);
  }
  counters_.edges_removed += m.remove_redundant(edges, [](int a, int b) { return a == b; });
  return changed;
}

bool ImageMap::cell_shows(int i, int j, int label) const {
  Impl& m = *impl_;
  // From the face at the cell's centre (exact doubles, off every grid line),
  // over the edges the grid does not fix.
  const double x0 = i * cell_, x1 = std::min((i + 1) * cell_, double(width_));
  const double y0 = j * cell_, y1 = std::min((j + 1) * cell_, double(height_));
  const auto located = m.locator.locate(ExactPoint2((x0 + x1) / 2, (y0 + y1) / 2));
  Face_handle start;
  if (const auto* f = boost::get<Face_const_handle>(&located)) start = m.arr.non_const_handle(*f);
  else if (const auto* h = boost::get<Halfedge_const_handle>(&located)) start = m.arr.non_const_handle(*h)->face();
  else start = m.arr.non_const_handle(*boost::get<Vertex_const_handle>(&located))->incident_halfedges()->face();
  std::vector<Face_handle> faces{start};
  std::unordered_set<const void*> seen{&*start};
  for (std::size_t k = 0; k < faces.size(); ++k) {
    if (faces[k]->data() == label) return true;
    auto visit = [&](Ccb_halfedge_circulator c) {
      const auto first = c;
      do
        if (!c->data().fixed && seen.insert(&*c->twin()->face()).second) faces.push_back(c->twin()->face());
      while (++c != first);
    };
    visit(faces[k]->outer_ccb());
    for (auto hole = faces[k]->inner_ccbs_begin(); hole != faces[k]->inner_ccbs_end(); ++hole) visit(*hole);
  }
  return false;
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
