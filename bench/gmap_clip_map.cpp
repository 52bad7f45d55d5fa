#include "bench/gmap_clip_map.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include <CGAL/Cell_attribute.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Linear_cell_complex_for_generalized_map.h>

namespace faisceau {
namespace {

// Per dart: its orientation bit, whether its edge is fixed (screen border,
// construction grid), on the polygon being painted, and the inserted
// segment it lies on (by the identities of its endpoints, as ImageMap's
// EdgeData: walking along a segment then needs no collinearity test).
struct DartInfo {
  bool positive = false;
  bool fixed = false;
  bool wall = false;
  std::ptrdiff_t s0 = 0, s1 = 0;
  // The supporting line of that segment, from its own endpoints: crossings
  // are intersections of two such lines, as in the arrangement's segment
  // traits, never of lines through points constructed before.
  Exact::Line_2 line;
};

// Per face: its label, and the last traversal that visited it (instead of
// a hash set of visited faces per traversal).
struct FaceInfo {
  int label = 0;
  std::uint64_t visited = 0;
};

struct Items {
  template <class Refs>
  struct Dart_wrapper {
    typedef DartInfo Dart_info;
    typedef CGAL::Cell_attribute_with_point<Refs> Vertex_attribute;
    typedef CGAL::Cell_attribute<Refs, FaceInfo> Face_attribute;
    typedef std::tuple<Vertex_attribute, void, Face_attribute> Attributes;
  };
};
using Lcc = CGAL::Linear_cell_complex_for_generalized_map<2, 2, CGAL::Linear_cell_complex_traits<2, Exact>, Items>;
using Dart = Lcc::Dart_handle;  // CGAL 5.5 name
using VertexAttr = Lcc::Attribute_handle<0>::type;
using FaceAttr = Lcc::Attribute_handle<2>::type;
using Key = std::pair<std::ptrdiff_t, std::ptrdiff_t>;

// What an edge inserted by a walk lies on.
struct Carrier {
  Key key;
  Exact::Line_2 line;
  bool fixed = false;
};

// As gmap/image_map.cpp: the identity of a point object, shared by copies.
std::ptrdiff_t identity(const ExactPoint2& p) { return p.rep().id(); }
Key segment_key(const ExactPoint2& a, const ExactPoint2& b) {
  const std::ptrdiff_t i = identity(a), j = identity(b);
  return {std::min(i, j), std::max(i, j)};
}

// The first point the polygon edge u -> b meets on a face's boundary.
struct Hit {
  bool found = false;
  bool at_vertex = false;
  Dart edge;  // positive dart of the edge (crossed) or leaving the vertex (at_vertex)
  ExactPoint2 point;
};

}  // namespace

struct GMapClip::Impl {
  Lcc lcc;
  double cell = 0;
  int nx = 1, ny = 1;
  std::vector<Dart> anchors;  // per cell: positive dart at its lower-left corner along its bottom edge
  // Vertices by the identity of their point (a mesh vertex shared by
  // neighbouring faces is found without an exact comparison); the entry
  // holds the point too, so the identity is not reused while indexed.
  std::unordered_map<std::ptrdiff_t, std::pair<ExactPoint2, Dart>> index;
  // The painted polygons' points: edges name their segment by the
  // identities of its endpoints, which must not be reused.
  std::vector<ExactPoint2> alive;
  Counters counters;
  std::vector<Dart> around_buffer;

  // CGAL::orientation, counting the calls the interval filter cannot
  // decide (then evaluated exactly: always so for a true zero).
  CGAL::Orientation orientation(const ExactPoint2& p, const ExactPoint2& q, const ExactPoint2& r) {
    {
      CGAL::Protect_FPU_rounding<true> upward;  // sound interval bounds
      const CGAL::Uncertain<CGAL::Orientation> o = CGAL::orientation(CGAL::approx(p), CGAL::approx(q), CGAL::approx(r));
      if (CGAL::is_certain(o)) return CGAL::get_certain(o);
    }
    ++counters.exact_orientations;
    return CGAL::orientation(p, q, r);
  }

  Dart a0(Dart d) { return lcc.alpha<0>(d); }
  Dart a1(Dart d) { return lcc.alpha<1>(d); }
  Dart a2(Dart d) { return lcc.alpha<2>(d); }
  DartInfo& info(Dart d) { return lcc.info(d); }
  bool positive(Dart d) { return lcc.info(d).positive; }
  const ExactPoint2& point(Dart d) { return lcc.point(d); }
  VertexAttr vertex(Dart d) { return lcc.attribute<0>(d); }
  FaceAttr face(Dart d) { return lcc.attribute<2>(d); }
  int& label(Dart d) { return lcc.info<2>(d).label; }
  // A new traversal; then first_visit(d) is true once per face.
  std::uint64_t traversal = 0;
  void new_traversal() { ++traversal; }
  bool first_visit(Dart d) {
    std::uint64_t& v = lcc.info<2>(d).visited;
    if (v == traversal) return false;
    v = traversal;
    return true;
  }
  // The next positive dart along the face on the left of positive dart d.
  Dart next(Dart d) { return a1(a0(d)); }

  // The darts of d's vertex (alternating alpha1, alpha2; a path on the border).
  const std::vector<Dart>& around(Dart d) {
    std::vector<Dart>& out = around_buffer;
    out.clear();
    out.push_back(d);
    bool open = false;
    for (Dart x = d;;) {
      const Dart y = a1(x);
      CGAL_assertion(y != x);
      if (y == d) break;
      out.push_back(y);
      const Dart z = a2(y);
      if (z == y) {
        open = true;
        break;
      }
      if (z == d) break;
      out.push_back(z);
      x = z;
    }
    if (open)
      for (Dart x = d;;) {
        const Dart y = a2(x);
        if (y == x) break;
        out.push_back(y);
        const Dart z = a1(y);
        if (z == y) break;
        out.push_back(z);
        x = z;
      }
    return out;
  }

  // New darts take the bits of their alpha0 partner (flipped orientation):
  // after a split, for the darts at the new vertex.
  void inherit_from_alpha0(Dart at_new_vertex) {
    const std::vector<Dart>& darts = around(at_new_vertex);
    for (const Dart n : darts) {
      const DartInfo& from = info(a0(n));
      info(n) = {!from.positive, from.fixed, false, from.s0, from.s1, from.line};
    }
  }

  Dart split(Dart edge, const ExactPoint2& p) {
    const Dart r = lcc.insert_point_in_cell_1(edge, p);
    inherit_from_alpha0(r);
    ++counters.edges_cut;
    return r;
  }

  void set_edge(Dart d, bool positive_d, const Carrier& on) {
    const Dart e[4] = {d, a0(d), a2(d), a0(a2(d))};
    const bool p[4] = {positive_d, !positive_d, !positive_d, positive_d};
    for (int k = 0; k < 4; ++k) info(e[k]) = {p[k], on.fixed, false, on.key.first, on.key.second, on.line};
  }

  // A new edge from the corner of du (positive, at u, its sector toward z)
  // to the corner of dz (positive, at z, its sector toward u), inside their
  // common face. Returns its positive dart at u.
  Dart connect(Dart du, Dart dz, const Carrier& on) {
    const Dart r = lcc.insert_cell_1_in_cell_2(du, a1(dz));  // r: at z, alpha1-linked to a1(dz)
    const Dart at_u = a2(a0(r));
    set_edge(at_u, true, on);
    ++counters.edges_inserted;
    return at_u;
  }

  // A dangling edge from the corner of du (positive) to the new point p.
  // The free end's two darts are alpha1-linked (as remove_cell<1> leaves
  // them), so the face stays one cycle. Returns its positive dart at u.
  // CGAL 5.5 would split the face's attribute as if the face were split
  // (GMap insert_cell_1_in_cell_2 degroups whenever alpha2 is not free):
  // attributes are set here instead.
  Dart dangle(Dart du, const ExactPoint2& p, const Carrier& on) {
    const Dart tip = lcc.insert_dangling_cell_1_in_cell_2(du, p, false);
    lcc.basic_link_alpha<1>(tip, a2(tip));
    lcc.set_attribute<0>(tip, lcc.create_vertex_attribute(p));
    const Dart at_u = a2(a0(tip));
    set_edge(at_u, true, on);
    remember(tip);
    ++counters.edges_inserted;
    return at_u;
  }

  void remember(Dart d) { index[identity(point(d))] = {point(d), d}; }
  Dart indexed(const ExactPoint2& p) {
    const auto it = index.find(identity(p));
    return it == index.end() ? Dart() : it->second.second;
  }

  // Does d's edge lie on the segment or line named `key`? Then a point of
  // it is known collinear with the segment: no exact test (whose filter
  // cannot certify a true zero) is spent on it.
  bool on(Dart d, const Key& key) { return key.first != 0 && info(d).s0 == key.first && info(d).s1 == key.second; }
  static Key key_of(const DartInfo& i) { return {i.s0, i.s1}; }

  // Is b strictly inside the sector of positive dart d (from its edge
  // counter-clockwise to the next edge of its face at that vertex)? b lies
  // on the line `key` (that of the segment walked).
  bool in_sector(Dart d, const ExactPoint2& b, const Key& key) {
    const ExactPoint2& u = point(d);
    const Dart other = a1(d);
    if (other == a2(d)) return true;  // a dangling end: all around but the edge
    const ExactPoint2& v = point(a0(d));
    const ExactPoint2& w = point(a0(other));
    const CGAL::Orientation ov = on(d, key) ? CGAL::COLLINEAR : orientation(u, v, b);
    const CGAL::Orientation ow = on(other, key) ? CGAL::COLLINEAR : orientation(u, w, b);
    const CGAL::Orientation turn = on(other, key_of(info(d))) ? CGAL::COLLINEAR : orientation(u, v, w);
    if (turn == CGAL::LEFT_TURN) return ov == CGAL::LEFT_TURN && ow == CGAL::RIGHT_TURN;
    return ov == CGAL::LEFT_TURN || ow == CGAL::RIGHT_TURN;
  }

  // The positive dart at d's vertex whose sector holds direction b (no
  // edge leaves the vertex towards b; b on the line `key`).
  Dart sector(Dart d, const ExactPoint2& b, const Key& key) {
    const std::vector<Dart>& darts = around(d);  // around() reuses one buffer: nothing below calls it
    for (const Dart e : darts)
      if (positive(e) && in_sector(e, b, key)) return e;
    CGAL_assertion(false);
    return Dart();
  }

  // The positive dart leaving vertex u (dart d) along the segment towards
  // b, whose target vertex is B when attached, or none. `came_from`: the
  // vertex the walk has just left.
  Dart along(Dart d, const ExactPoint2& b, VertexAttr B, const Key& key, VertexAttr came_from) {
    const std::vector<Dart>& darts = around(d);  // around() reuses one buffer: nothing below calls it
    for (const Dart e : darts) {
      if (!positive(e)) continue;
      const VertexAttr t = vertex(a0(e));
      if (t == came_from) continue;
      if (t == B || on(e, key)) return e;
    }
    const ExactPoint2& u = point(d);
    for (const Dart e : darts) {
      if (!positive(e) || vertex(a0(e)) == came_from) continue;
      const ExactPoint2& v = point(a0(e));
      if (orientation(u, v, b) == CGAL::COLLINEAR && CGAL::angle(v, u, b) == CGAL::ACUTE) return e;
    }
    return Dart();
  }

  // The first point of the face of positive dart d met by the segment
  // (u, b] (u excluded; u's vertex U, or none when u is not a vertex; b's
  // B; the segment's key).
  Hit first_hit(Dart d, const ExactPoint2& u, VertexAttr U, const ExactPoint2& b, VertexAttr B, const Carrier& segment) {
    const Key& key = segment.key;
    ++counters.faces_walked;
    Hit best;
    auto closer = [&](const ExactPoint2& x) {
      return !best.found || CGAL::has_smaller_distance_to_point(u, x, best.point);
    };
    Dart e = d;
    do {
      const Dart f = a0(e);
      const VertexAttr P = vertex(e), Q = vertex(f);
      if (P != U && Q != U) {
        ++counters.edges_scanned;
        const ExactPoint2& p = point(e);
        const ExactPoint2& q = point(f);
        // On the segment's line: the edge, or the face's edge before it.
        const bool edge_on_line = on(e, key);
        const CGAL::Orientation op =
            edge_on_line || on(a1(e), key) || P == B ? CGAL::COLLINEAR : orientation(u, b, p);
        if (op == CGAL::COLLINEAR) {
          // (A vertex the boundary passes twice is met once.)
          const bool again = best.found && best.at_vertex && vertex(best.edge) == P;
          if (!again && (P == B || CGAL::collinear_are_strictly_ordered_along_line(u, p, b)) && closer(p))
            best = {true, true, e, p};
        } else {
          const CGAL::Orientation oq = on(a1(f), key) || Q == B ? CGAL::COLLINEAR : orientation(u, b, q);
          if (oq != CGAL::COLLINEAR && oq != op) {
            const CGAL::Orientation ou = orientation(p, q, u), ob = orientation(p, q, b);
            // u on the face's side (left) of the edge: an edge with this
            // face on both sides (a fictive one) is crossed from one of them.
            if (ou == CGAL::LEFT_TURN && ob == CGAL::RIGHT_TURN) {
              const auto x = CGAL::intersection(segment.line, info(e).line);
              const ExactPoint2* hit = boost::get<ExactPoint2>(&*x);
              CGAL_assertion(hit != nullptr);
              if (closer(*hit)) best = {true, false, e, *hit};
            }
          }
        }
      }
      e = next(e);
    } while (e != d);
    return best;
  }

  // Makes the hit a vertex; returns its positive dart in the face the
  // segment arrives from, its sector holding direction `from`.
  Dart attach_hit(const Hit& h, const ExactPoint2& from, const Key& key) {
    if (h.at_vertex) return sector(h.edge, from, key);
    // Cut the edge: the piece from x on, on this face's side, is straight on.
    split(h.edge, h.point);
    return a1(a0(h.edge));
  }

  // Walks the segment a -> b from vertex dart du (at a), inserting what is
  // not yet in the map; b is the vertex B (attached) or inside a face (B
  // none: a dangling edge ends there). Appends the positive darts of its
  // pieces (the polygon on their left); returns a dart at b.
  Dart walk(Dart du, const ExactPoint2& b, VertexAttr B, const Carrier& segment, std::vector<Dart>& walls) {
    const Key& key = segment.key;
    VertexAttr came_from;
    Dart cur = du;
    while (vertex(cur) != B) {
      const ExactPoint2& u = point(cur);
      const Dart straight = along(cur, b, B, key, came_from);
      if (straight != Dart()) {
        ++counters.edges_followed;
        walls.push_back(straight);
        came_from = vertex(cur);
        cur = a0(straight);
        continue;
      }
      const Dart d = sector(cur, b, key);
      const Hit h = first_hit(d, u, vertex(cur), b, B, segment);
      if (!h.found) {
        CGAL_assertion(B == VertexAttr());
        const Dart w = dangle(d, b, segment);
        walls.push_back(w);
        return a0(w);
      }
      const Dart dz = attach_hit(h, u, key);
      const Dart w = connect(d, dz, segment);
      walls.push_back(w);
      came_from = vertex(cur);
      cur = a0(w);
    }
    return cur;
  }

  // Where p is: on a vertex or an edge (a dart of it) or inside a face (a
  // positive dart of it), searching the faces of the cells around p.
  struct Location {
    enum { vertex, edge, face } kind;
    Dart dart;
  };
  // Is p in the face of positive dart f (on its boundary: where)?
  bool in_face(Dart f, const ExactPoint2& p, Location& where) {
    ++counters.faces_walked;
    bool inside = false;
    Dart e = f;
    do {
      ++counters.edges_scanned;
      const ExactPoint2& a = point(e);
      const ExactPoint2& b = point(a0(e));
      const CGAL::Orientation o = orientation(a, b, p);
      if (o == CGAL::COLLINEAR && CGAL::collinear_are_ordered_along_line(a, p, b)) {
        where = p == a ? Location{Location::vertex, e} : p == b ? Location{Location::vertex, a0(e)} : Location{Location::edge, e};
        return true;
      }
      const bool a_above = CGAL::compare_y(a, p) == CGAL::LARGER;
      const bool b_above = CGAL::compare_y(b, p) == CGAL::LARGER;
      if (a_above != b_above && ((o == CGAL::LEFT_TURN) == b_above)) inside = !inside;
      e = next(e);
    } while (e != f);
    where = {Location::face, f};
    return inside;
  }

  // The face the previous vertex of this paint was found in, tried first
  // (a small polygon is often inside one face); none between paints.
  Dart last_face;

  Location locate(const ExactPoint2& p) {
    ++counters.located;
    Location where{Location::face, Dart()};
    if (last_face != Dart() && in_face(last_face, p, where)) return where;
    std::vector<Dart> faces;
    new_traversal();
    const auto ix = CGAL::to_interval(p.x()), iy = CGAL::to_interval(p.y());
    for (int j = cell_index(iy.first, ny); j <= cell_index(iy.second, ny); ++j)
      for (int i = cell_index(ix.first, nx); i <= cell_index(ix.second, nx); ++i) faces_in_cell(i, j, faces);
    for (const Dart f : faces)
      if (in_face(f, p, where)) {
        if (where.kind == Location::face) last_face = f;
        return where;
      }
    CGAL_assertion(false);
    return where;
  }

  int cell_index(double v, int n) const {
    if (cell <= 0) return 0;
    return std::clamp(int(std::floor(v / cell)), 0, n - 1);
  }

  // One positive dart per face of cell (i, j): those reachable from its
  // anchor without crossing a fixed edge (any edge, without a grid).
  void faces_in_cell(int i, int j, std::vector<Dart>& faces) {
    const std::size_t first = faces.size();
    const Dart start = anchors[std::size_t(j) * nx + i];
    if (first_visit(start)) faces.push_back(start);
    for (std::size_t k = first; k < faces.size(); ++k) {
      Dart e = faces[k];
      do {
        if (!info(e).fixed || anchors.size() == 1) {
          const Dart t = a0(a2(e));
          if (first_visit(t)) faces.push_back(t);
        }
        e = next(e);
      } while (e != faces[k]);
    }
  }

  // Makes p a vertex if it lies on a vertex or an edge; else returns the
  // face it is inside (`inside` set).
  Dart attach(const ExactPoint2& p, bool& inside) {
    inside = false;
    const Dart known = indexed(p);
    if (known != Dart()) return known;
    const Location where = locate(p);
    if (where.kind == Location::vertex) return where.dart;
    if (where.kind == Location::edge) {
      const Dart r = split(where.dart, p);
      remember(r);
      return r;
    }
    inside = true;
    return where.dart;
  }

  // Removes the edge of dart e, keeping the vertex index on live darts.
  void remove_edge(Dart e, std::vector<Dart>& touched) {
    for (const Dart end : {e, a0(e)}) {
      const Dart survivor = a1(end);
      const bool vertex_goes = survivor == a2(end);  // a dangling end
      auto it = index.find(identity(point(end)));
      if (vertex_goes) {
        if (it != index.end()) index.erase(it);
      } else {
        if (it != index.end()) it->second.second = survivor;
        touched.push_back(survivor);
      }
    }
    lcc.remove_cell<1>(e);
    ++counters.edges_removed;
  }

  // Removes the edges among `darts` with one label on two different faces,
  // then dangling edges and straight degree-2 vertices left by that.
  void remove_redundant(const std::vector<Dart>& darts) {
    std::vector<Dart> touched;
    for (const Dart e : darts) {
      if (!lcc.is_dart_used(e) || info(e).fixed) continue;
      const Dart t = a2(e);
      if (t == e || face(e) == face(t) || label(e) != label(t)) continue;
      remove_edge(e, touched);
    }
    for (std::size_t k = 0; k < touched.size(); ++k) {
      const Dart v = touched[k];
      if (!lcc.is_dart_used(v)) continue;
      const std::vector<Dart>& darts_here = around(v);  // around() reuses one buffer: nothing below calls it
      const bool border = std::any_of(darts_here.begin(), darts_here.end(), [&](Dart x) { return a2(x) == x; });
      if (!border && darts_here.size() == 2 && !info(v).fixed) {  // dangling: its edge goes
        remove_edge(v, touched);
        continue;
      }
      const std::size_t straight_count = border ? 2 : 4;
      if (darts_here.size() != straight_count) continue;
      // Degree 2: the two edges merge if they are straight on.
      const Dart e1 = v, e2 = a1(v);
      const bool one_segment = info(e1).s0 != 0 && info(e1).s0 == info(e2).s0 && info(e1).s1 == info(e2).s1;
      if (!one_segment && orientation(point(a0(e1)), point(v), point(a0(e2))) != CGAL::COLLINEAR) continue;
      index.erase(identity(point(v)));
      lcc.remove_cell<0>(v);
      ++counters.vertices_removed;
    }
  }

  // All darts of the faces given by one dart each.
  void darts_of(const std::vector<Dart>& faces, std::vector<Dart>& out) {
    for (const Dart f : faces) {
      Dart e = f;
      do {
        out.push_back(e);
        out.push_back(a1(e));
        e = next(e);
      } while (e != f);
    }
  }
};

GMapClip::GMapClip(int width, int height, double cell) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  Lcc& lcc = m.lcc;
  const ExactFT w(width), h(height);
  const Dart d0 = lcc.make_quadrangle(ExactPoint2(0, 0), ExactPoint2(w, 0), ExactPoint2(w, h), ExactPoint2(0, h));
  lcc.set_attribute<2>(d0, lcc.create_attribute<2>(FaceInfo{kBackground, 0}));
  // Orientation: the dart at (0, 0) towards (W, 0) is positive (the screen
  // on its left); the bits alternate from it.
  Dart start = d0;
  for (auto d = lcc.darts().begin(); d != lcc.darts().end(); ++d)
    if (lcc.point(d) == ExactPoint2(0, 0) && lcc.point(lcc.alpha<0>(d)) == ExactPoint2(w, 0)) start = d;
  std::vector<Dart> queue{start};
  std::unordered_set<const void*> seen{&*start};
  m.info(start).positive = true;
  for (std::size_t k = 0; k < queue.size(); ++k)
    for (const Dart n : {m.a0(queue[k]), m.a1(queue[k]), m.a2(queue[k])})
      if (seen.insert(&*n).second) {
        m.info(n).positive = !m.positive(queue[k]);
        queue.push_back(n);
      }
  // Each border side and grid line is named like a segment (negative
  // numbers, never an identity), so that points on it are known collinear.
  for (const Dart d : queue) {
    const ExactPoint2& p = lcc.point(d);
    const ExactPoint2& q = lcc.point(lcc.alpha<0>(d));
    const std::ptrdiff_t side = p.y() == q.y() ? (p.y() == 0 ? -1 : -3) : (p.x() == 0 ? -4 : -2);
    m.info(d).s0 = m.info(d).s1 = side;
    m.info(d).fixed = true;
    m.info(d).line = Exact::Line_2(p, q);
  }
  m.cell = cell;
  m.nx = cell > 0 ? std::max(1, int(std::ceil(width / cell))) : 1;
  m.ny = cell > 0 ? std::max(1, int(std::ceil(height / cell))) : 1;
  // The grid lines, walked in like polygon edges, fixed.
  std::vector<Dart> walls;
  auto line = [&](const ExactPoint2& a, const ExactPoint2& b, std::ptrdiff_t name) {
    bool inside = false;
    const Dart da = m.attach(a, inside);
    const Dart db = m.attach(b, inside);
    m.walk(da, b, m.vertex(db), {Key(name, name), Exact::Line_2(a, b), true}, walls);
  };
  m.anchors.assign(1, start);  // cell (0, 0) until the grid exists: the whole screen
  const int nx = m.nx, ny = m.ny;
  m.nx = m.ny = 1;
  for (int i = 1; i < nx; ++i) line(ExactPoint2(i * cell, 0), ExactPoint2(i * cell, h), -10 - i);
  for (int j = 1; j < ny; ++j) line(ExactPoint2(0, j * cell), ExactPoint2(w, j * cell), -10 - nx - j);
  m.nx = nx;
  m.ny = ny;
  m.index.clear();
  m.anchors.assign(std::size_t(nx) * ny, Dart());
  for (auto d = lcc.darts().begin(); d != lcc.darts().end(); ++d) {
    if (!m.positive(d)) continue;
    const ExactPoint2& p = lcc.point(d);
    const ExactPoint2& q = lcc.point(lcc.alpha<0>(d));
    const int i = int(std::lround(CGAL::to_double(p.x()) / (cell > 0 ? cell : 1)));
    const int j = int(std::lround(CGAL::to_double(p.y()) / (cell > 0 ? cell : 1)));
    if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
    if (p != ExactPoint2(cell > 0 ? i * cell : 0, cell > 0 ? j * cell : 0)) continue;
    if (q.y() == p.y() && q.x() > p.x()) m.anchors[std::size_t(j) * nx + i] = d;
  }
  CGAL_assertion(std::find(m.anchors.begin(), m.anchors.end(), Dart()) == m.anchors.end());
  CGAL_assertion(is_valid());
}

GMapClip::~GMapClip() = default;

bool GMapClip::paint(const std::vector<ExactPoint2>& input, int label) {
  Impl& m = *impl_;
  ++m.counters.paints;
  std::vector<ExactPoint2> polygon = input;
  if (m.orientation(polygon[0], polygon[1], polygon[2]) == CGAL::CLOCKWISE)
    std::reverse(polygon.begin(), polygon.end());
  const std::size_t n = polygon.size();

  // 1. The polygon's vertices on the map's vertices and edges become
  // vertices; those inside faces wait.
  std::vector<Dart> at(n), in_face(n);
  m.alive.insert(m.alive.end(), polygon.begin(), polygon.end());
  m.last_face = Dart();
  for (std::size_t k = 0; k < n; ++k) {
    bool inside = false;
    const Dart d = m.attach(polygon[k], inside);
    (inside ? in_face : at)[k] = d;
  }
  std::size_t first = std::find_if(at.begin(), at.end(), [](Dart d) { return d != Dart(); }) - at.begin();
  if (first == n) {
    // None on the map: the first polygon edge meeting its face's boundary
    // goes in from there, or the polygon is inside one face and a bridge
    // joins it to the boundary.
    for (std::size_t k = 0; k < n && first == n; ++k) {
      const ExactPoint2& a = polygon[k];
      const ExactPoint2& b = polygon[(k + 1) % n];
      const Carrier edge{segment_key(a, b), Exact::Line_2(a, b), false};
      const Hit h = m.first_hit(in_face[k], a, VertexAttr(), b, VertexAttr(), edge);
      if (!h.found) continue;
      const Dart dz = m.attach_hit(h, a, edge.key);
      at[k] = m.a0(m.dangle(dz, a, edge));
      first = k;
    }
    if (first == n) {
      first = std::min_element(polygon.begin(), polygon.end(),
                               [](const ExactPoint2& p, const ExactPoint2& q) { return CGAL::compare_xy(p, q) == CGAL::SMALLER; }) -
              polygon.begin();
      const ExactPoint2& s = polygon[first];
      double x_min = CGAL::to_interval(s.x()).first;
      Dart e = in_face[first];
      do {
        x_min = std::min(x_min, CGAL::to_interval(m.point(e).x()).first);
        e = m.next(e);
      } while (e != in_face[first]);
      const ExactPoint2 far_left(ExactFT(std::floor(x_min) - 1), s.y());
      const Carrier bridge{Key(0, 0), Exact::Line_2(s, far_left), false};
      const Hit h = m.first_hit(in_face[first], s, VertexAttr(), far_left, VertexAttr(), bridge);
      CGAL_assertion(h.found);
      const Dart dz = m.attach_hit(h, s, bridge.key);
      at[first] = m.a0(m.dangle(dz, s, bridge));
      ++m.counters.bridges;
    }
  }

  m.last_face = Dart();  // faces split from here on
  // 2. The edges, from a vertex on the map round the polygon.
  std::vector<Dart> walls;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = (first + j) % n, l = (k + 1) % n;
    const VertexAttr B = at[l] != Dart() ? m.vertex(at[l]) : VertexAttr();
    const Carrier edge{segment_key(polygon[k], polygon[l]), Exact::Line_2(polygon[k], polygon[l]), false};
    const Dart end = m.walk(at[k], polygon[l], B, edge, walls);
    if (at[l] == Dart()) at[l] = end;
  }

  // 3. The faces inside: left of the walls, and all reached from them
  // without crossing one.
  for (const Dart w : walls)
    for (const Dart d : {w, m.a0(w), m.a2(w), m.a0(m.a2(w))}) m.info(d).wall = true;
  std::vector<Dart> inside;
  m.new_traversal();
  for (const Dart w : walls)
    if (m.first_visit(w)) inside.push_back(w);
  for (std::size_t k = 0; k < inside.size(); ++k) {
    Dart e = inside[k];
    do {
      if (!m.info(e).wall) {
        const Dart t = m.a0(m.a2(e));
        if (t != m.a0(e) && m.first_visit(t)) inside.push_back(t);
      }
      e = m.next(e);
    } while (e != inside[k]);
  }
  bool changed = false;
  for (const Dart f : inside)
    if (m.label(f) == kBackground) {
      m.label(f) = label;
      ++m.counters.faces_relabelled;
      changed = true;
    }
  // 4. Faces stay maximal: edges of the faces inside and of their
  // neighbours across the walls, with one label on two faces, go.
  std::vector<Dart> outside;
  for (const Dart w : walls) {
    const Dart t = m.a0(m.a2(w));
    if (t != m.a0(w) && m.first_visit(t)) outside.push_back(t);
  }
  for (const Dart w : walls)
    for (const Dart d : {w, m.a0(w), m.a2(w), m.a0(m.a2(w))}) m.info(d).wall = false;
  std::vector<Dart> darts;
  m.darts_of(inside, darts);
  m.darts_of(outside, darts);
  m.remove_redundant(darts);
  CGAL_assertion(is_valid());
  return changed;
}

void GMapClip::merge_grid() {
  Impl& m = *impl_;
  std::vector<Dart> darts;
  for (auto d = m.lcc.darts().begin(); d != m.lcc.darts().end(); ++d) {
    if (m.a2(d) != d) m.info(d).fixed = false;  // the screen border stays
    darts.push_back(d);
  }
  m.remove_redundant(darts);
}

const GMapClip::Counters& GMapClip::counters() const { return impl_->counters; }

std::map<int, ExactFT> GMapClip::areas() const {
  Impl& m = *impl_;
  std::map<int, ExactFT> out;
  std::unordered_set<const void*> seen;
  for (auto d = m.lcc.darts().begin(); d != m.lcc.darts().end(); ++d) {
    if (!m.positive(d) || !seen.insert(&*m.face(d)).second) continue;
    // Shoelace from the face's first vertex (smaller numbers, same area).
    const ExactPoint2& o = m.point(d);
    ExactFT twice = 0;
    Dart e = d;
    do {
      const ExactPoint2& p = m.point(e);
      const ExactPoint2& q = m.point(m.a0(e));
      twice += (p.x() - o.x()) * (q.y() - o.y()) - (q.x() - o.x()) * (p.y() - o.y());
      e = m.next(e);
    } while (e != Dart(d));
    out.emplace(m.label(d), 0).first->second += twice / 2;  // explicit 0: a default Lazy_exact_nt is not zero
  }
  return out;
}

std::map<int, std::size_t> GMapClip::regions() const {
  Impl& m = *impl_;
  std::map<int, std::size_t> out;
  for (auto f = m.lcc.attributes<2>().begin(); f != m.lcc.attributes<2>().end(); ++f) ++out[f->info().label];
  return out;
}

std::size_t GMapClip::darts() const { return impl_->lcc.number_of_darts(); }
std::size_t GMapClip::faces() const { return impl_->lcc.attributes<2>().size(); }

bool GMapClip::is_valid() const {
  Impl& m = *impl_;
  if (!m.lcc.is_valid()) return false;
  for (auto d = m.lcc.darts().begin(); d != m.lcc.darts().end(); ++d) {
    if (m.face(d) == FaceAttr() || m.vertex(d) == VertexAttr()) return false;
    for (const Dart n : {m.a0(d), m.a1(d), m.a2(d)})
      if (n != Dart(d) && m.positive(n) == m.positive(d)) return false;
    if (m.a1(d) == Dart(d)) return false;  // dangling ends are alpha1-linked
    const Dart t = m.a2(d);
    if (t != Dart(d) && !m.info(d).fixed && m.face(d) != m.face(t) && m.label(d) == m.label(t)) return false;
  }
  return true;
}

}  // namespace faisceau
