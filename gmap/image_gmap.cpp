#include "gmap/image_gmap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_non_caching_segment_basic_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Cell_attribute.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Linear_cell_complex_for_generalized_map.h>
#include <CGAL/Polygon_2_algorithms.h>

namespace faisceau {
namespace {

// The rounded map has double coordinates and no crossings: Epick's exact
// predicates suffice, no construction is ever needed.
using K = CGAL::Epick;
using Point = K::Point_2;
using Traits = CGAL::Arr_non_caching_segment_basic_traits_2<K>;
// Halfedge data: fictive (a hole's bridge). Face data: the region label.
using Arr = CGAL::Arrangement_2<Traits, CGAL::Arr_extended_dcel<Traits, char, bool, int>>;
using Halfedge = Arr::Halfedge_handle;
using Vertex = Arr::Vertex_handle;
using FaceH = Arr::Face_handle;

constexpr int kUnlabelled = -1000000;

struct Items {
  template <class Refs>
  struct Dart_wrapper {
    typedef bool Dart_info;  // on a fictive edge
    typedef CGAL::Cell_attribute_with_point<Refs> Vertex_attribute;
    typedef CGAL::Cell_attribute<Refs, int> Face_attribute;  // region label
    typedef std::tuple<Vertex_attribute, void, Face_attribute> Attributes;
  };
};
using Lcc = CGAL::Linear_cell_complex_for_generalized_map<2, 2, CGAL::Linear_cell_complex_traits<2, K>, Items>;
using Dart = Lcc::Dart_handle;  // CGAL 5.5 name
using DartC = Lcc::Dart_const_handle;

Point point(const glm::dvec2& p) { return Point(p.x, p.y); }
glm::dvec2 vec(const Point& p) { return {p.x(), p.y()}; }

struct PointLess {
  bool operator()(const Point& a, const Point& b) const { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); }
};

// Is q strictly inside the face's wedge at p, between the boundary edges
// a -> p and p -> b (the face on their left)?
bool in_wedge(const Point& a, const Point& p, const Point& b, const Point& q) {
  const bool left_in = CGAL::orientation(a, p, q) == CGAL::LEFT_TURN;
  const bool left_out = CGAL::orientation(p, b, q) == CGAL::LEFT_TURN;
  return CGAL::orientation(a, p, b) == CGAL::LEFT_TURN ? left_in && left_out : left_in || left_out;
}

std::vector<Halfedge> ccb_edges(Arr::Ccb_halfedge_circulator c) {
  std::vector<Halfedge> out;
  const auto first = c;
  do out.push_back(c);
  while (++c != first);
  return out;
}

// Is q strictly inside one of the face's wedges at vertex v?
bool sees_into(Vertex v, FaceH f, const Point& q) {
  auto around = v->incident_halfedges();  // halfedges ending at v
  const auto first = around;
  do
    if (around->face() == f && in_wedge(around->source()->point(), v->point(), around->next()->target()->point(), q))
      return true;
  while (++around != first);
  return false;
}

// A uniform grid over a face's bounding box, of its boundary edges and of
// the vertices a bridge may end at, so that bridging many holes does not
// test every edge for every candidate.
class BridgeGrid {
 public:
  BridgeGrid(double x0, double y0, double x1, double y1, std::size_t items) : x0_(x0), y0_(y0) {
    n_ = std::max(1, int(std::sqrt(double(items))));
    cw_ = std::max((x1 - x0) / n_, 1e-300);
    ch_ = std::max((y1 - y0) / n_, 1e-300);
    edges_.resize(std::size_t(n_) * n_);
    vertices_.resize(std::size_t(n_) * n_);
  }
  int cx(double x) const { return std::clamp(int(std::floor((x - x0_) / cw_)), 0, n_ - 1); }
  int cy(double y) const { return std::clamp(int(std::floor((y - y0_) / ch_)), 0, n_ - 1); }

  // Cells from the same monotone function of the coordinates: an edge that
  // meets a segment shares one of the segment's box cells.
  void add_edge(Halfedge h) {
    const Point &a = h->source()->point(), &b = h->target()->point();
    for (int j = cy(std::min(a.y(), b.y())); j <= cy(std::max(a.y(), b.y())); ++j)
      for (int i = cx(std::min(a.x(), b.x())); i <= cx(std::max(a.x(), b.x())); ++i)
        edges_[std::size_t(j) * n_ + i].push_back(h);
  }
  void add_vertex(Vertex v) { vertices_[std::size_t(cy(v->point().y())) * n_ + cx(v->point().x())].push_back(v); }

  bool clear(const Point& m, const Point& p) const {
    const K::Segment_2 bridge(m, p);
    for (int j = cy(std::min(m.y(), p.y())); j <= cy(std::max(m.y(), p.y())); ++j)
      for (int i = cx(std::min(m.x(), p.x())); i <= cx(std::max(m.x(), p.x())); ++i)
        for (const Halfedge e : edges_[std::size_t(j) * n_ + i]) {
          const Point& s = e->source()->point();
          const Point& t = e->target()->point();
          if (s != m && s != p && t != m && t != p) {
            if (CGAL::do_intersect(bridge, K::Segment_2(s, t))) return false;
          } else {
            // An edge at an end of the bridge blocks it only by running along it.
            const Point& other = (s == m || s == p) ? t : s;
            if (CGAL::collinear(m, p, other) && CGAL::collinear_are_ordered_along_line(m, other, p)) return false;
          }
        }
    return true;
  }

  // Candidate ends of a bridge from m, ring by ring of cells around it.
  template <class Visit>
  bool search(const Point& m, const Visit& visit) const {
    const int i0 = cx(m.x()), j0 = cy(m.y());
    for (int r = 0; r < n_; ++r) {
      std::vector<std::pair<double, Vertex>> ring;
      for (int j = j0 - r; j <= j0 + r; ++j)
        for (int i = i0 - r; i <= i0 + r; ++i) {
          if (i < 0 || j < 0 || i >= n_ || j >= n_ || (std::abs(i - i0) != r && std::abs(j - j0) != r)) continue;
          for (const Vertex v : vertices_[std::size_t(j) * n_ + i]) {
            const double dx = v->point().x() - m.x(), dy = v->point().y() - m.y();
            ring.push_back({dx * dx + dy * dy, v});
          }
        }
      std::stable_sort(ring.begin(), ring.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [d, v] : ring)
        if (visit(v)) return true;
    }
    return false;
  }

 private:
  double x0_, y0_, cw_ = 1, ch_ = 1;
  int n_ = 1;
  std::vector<std::vector<Halfedge>> edges_;
  std::vector<std::vector<Vertex>> vertices_;
};

// Joins every hole of face f to its outer boundary by a fictive edge: holes
// by decreasing rightmost vertex M, each to a boundary vertex P at or right
// of M, already joined to the outer boundary, that sees M (the segment
// crosses nothing and enters the face at both ends) -- the classic bridge
// of ear clipping with holes, which exists because the holes to the right
// are merged first.
std::size_t bridge_holes(Arr& arr, FaceH f) {
  if (f->number_of_inner_ccbs() == 0) return 0;
  std::vector<Halfedge> outer = ccb_edges(f->outer_ccb());
  std::vector<std::vector<Halfedge>> holes;
  for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) holes.push_back(ccb_edges(*hole));
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  std::size_t count = outer.size();
  for (const Halfedge h : outer) {
    x0 = std::min(x0, h->target()->point().x());
    x1 = std::max(x1, h->target()->point().x());
    y0 = std::min(y0, h->target()->point().y());
    y1 = std::max(y1, h->target()->point().y());
  }
  for (const auto& hole : holes) count += hole.size();
  BridgeGrid grid(x0, y0, x1, y1, count);
  for (const Halfedge h : outer) {
    grid.add_edge(h);
    grid.add_vertex(h->target());
  }
  for (const auto& hole : holes)
    for (const Halfedge h : hole) grid.add_edge(h);
  // Each hole's rightmost vertex, holes by decreasing rightmost vertex.
  std::vector<std::pair<Point, std::size_t>> order;
  for (std::size_t k = 0; k < holes.size(); ++k) {
    Point m = holes[k][0]->target()->point();
    for (const Halfedge h : holes[k])
      if (PointLess()(m, h->target()->point())) m = h->target()->point();
    order.push_back({m, k});
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return PointLess()(b.first, a.first); });
  std::size_t bridges = 0;
  for (const auto& entry : order) {
    const Point& m = entry.first;  // not a structured binding: lambdas capture it (Clang 14)
    const std::size_t k = entry.second;
    Vertex vm;
    for (const Halfedge h : holes[k])
      if (h->target()->point() == m) vm = h->target();
    Vertex chosen;
    grid.search(m, [&](Vertex v) {
      if (v->point().x() < m.x() || v->point() == m) return false;
      if (!sees_into(v, f, m) || !sees_into(vm, f, v->point())) return false;
      if (!grid.clear(m, v->point())) return false;
      chosen = v;
      return true;
    });
    CGAL_assertion(chosen != Vertex());
    if (chosen == Vertex()) throw std::logic_error("image map: no bridge found for a hole");
    const Halfedge bridge = arr.insert_at_vertices(K::Segment_2(m, chosen->point()), vm, chosen);
    bridge->set_data(true);
    bridge->twin()->set_data(true);
    grid.add_edge(bridge);
    for (const Halfedge h : holes[k]) grid.add_vertex(h->target());
    ++bridges;
  }
  return bridges;
}

// Splits a closed walk of points where it passes a vertex twice into simple
// loops, giving positive ones to `outer` and the others to `holes`.
void split_loops(const std::vector<Point>& walk, std::vector<std::vector<glm::dvec2>>& outer,
                 std::vector<std::vector<glm::dvec2>>& holes) {
  std::vector<Point> stack;
  std::map<Point, std::size_t, PointLess> position;  // index in `stack`
  auto emit = [&](std::vector<Point> loop) {
    if (loop.size() < 3) return;
    std::vector<glm::dvec2> ring;
    for (const auto& p : loop) ring.push_back(vec(p));
    const bool positive = CGAL::orientation_2(loop.begin(), loop.end(), K()) == CGAL::COUNTERCLOCKWISE;
    (positive ? outer : holes).push_back(std::move(ring));
  };
  for (const Point& p : walk) {
    const auto again = position.find(p);
    if (again != position.end()) {
      const std::size_t at = again->second;
      emit(std::vector<Point>(stack.begin() + long(at), stack.end()));
      for (std::size_t k = at + 1; k < stack.size(); ++k) position.erase(stack[k]);
      stack.resize(at + 1);
    } else {
      position.emplace(p, stack.size());
      stack.push_back(p);
    }
  }
  emit(stack);
}

}  // namespace

struct ImageGMap::Impl {
  Lcc lcc;
  std::size_t fictive_edges = 0;
  double width = 0, height = 0;
};

ImageGMap::ImageGMap(const std::vector<PlanarFace>& faces) : impl_(std::make_unique<Impl>()) {
  // 1. The planar map of the rings: each shared edge once.
  std::vector<K::Segment_2> segments;
  {
    std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, bool> seen;
    for (const auto& face : faces)
      for (const auto& ring : face.rings)
        for (std::size_t k = 0; k < ring.size(); ++k) {
          std::pair<double, double> a{ring[k].x, ring[k].y};
          std::pair<double, double> b{ring[(k + 1) % ring.size()].x, ring[(k + 1) % ring.size()].y};
          if (b < a) std::swap(a, b);
          impl_->width = std::max({impl_->width, a.first, b.first});
          impl_->height = std::max({impl_->height, a.second, b.second});
          if (seen.emplace(std::make_pair(a, b), true).second)
            segments.emplace_back(Point(a.first, a.second), Point(b.first, b.second));
        }
  }
  Arr arr;
  CGAL::insert_non_intersecting_curves(arr, segments.begin(), segments.end());
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data(kUnlabelled);
  for (auto e = arr.halfedges_begin(); e != arr.halfedges_end(); ++e) e->set_data(false);
  std::map<Point, Vertex, PointLess> vertices;
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) vertices.emplace(v->point(), v);

  // 2. Labels: the face left of each region's first outer edge.
  for (const auto& face : faces) {
    const Point a = point(face.rings[0][0]), b = point(face.rings[0][1 % face.rings[0].size()]);
    const Vertex va = vertices.at(a);
    auto around = va->incident_halfedges();
    const auto first = around;
    do {
      if (around->source()->point() == b) {
        around->twin()->face()->set_data(face.label);
        break;
      }
    } while (++around != first);
  }

  // 3. Bridges for the holes.
  std::vector<FaceH> bounded;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if (!f->is_unbounded()) bounded.push_back(f);
  for (const FaceH f : bounded) impl_->fictive_edges += bridge_holes(arr, f);

  // 4. Darts: two per side of every edge of a bounded face.
  Lcc& lcc = impl_->lcc;
  std::unordered_map<const void*, std::pair<Dart, Dart>> darts;  // halfedge -> (at source, at target)
  std::vector<std::pair<Dart, Point>> points;
  for (auto h = arr.halfedges_begin(); h != arr.halfedges_end(); ++h) {
    if (h->face()->is_unbounded()) continue;
    const Dart a = lcc.create_dart(), b = lcc.create_dart();
    lcc.info(a) = lcc.info(b) = h->data();
    lcc.basic_link_alpha<0>(a, b);
    darts[&*h] = {a, b};
    points.push_back({a, h->source()->point()});
    points.push_back({b, h->target()->point()});
  }
  for (auto h = arr.halfedges_begin(); h != arr.halfedges_end(); ++h) {
    if (h->face()->is_unbounded()) continue;
    const auto& mine = darts[&*h];
    lcc.basic_link_alpha<1>(mine.second, darts[&*h->next()].first);
    const auto twin = darts.find(&*h->twin());
    if (twin != darts.end() && lcc.is_free<2>(mine.first)) {
      lcc.basic_link_alpha<2>(mine.first, twin->second.second);
      lcc.basic_link_alpha<2>(mine.second, twin->second.first);
    }
  }
  for (const FaceH f : bounded)
    lcc.set_attribute<2>(darts[&*f->outer_ccb()].first, lcc.create_attribute<2>(f->data()));
  for (const auto& [d, p] : points)
    if (lcc.attribute<0>(d) == lcc.null_handle) lcc.set_attribute<0>(d, lcc.create_vertex_attribute(p));
}

ImageGMap::~ImageGMap() = default;

ImageGMapStats ImageGMap::stats() const {
  const Lcc& lcc = impl_->lcc;
  ImageGMapStats st;
  st.darts = lcc.number_of_darts();
  const auto cells = lcc.count_all_cells();
  st.vertices = cells[0];
  st.edges = cells[1];
  st.faces = cells[2];
  st.fictive_edges = impl_->fictive_edges;
  return st;
}

bool ImageGMap::is_valid(std::vector<std::string>* problems) const {
  const Lcc& lcc = impl_->lcc;
  bool ok = true;
  auto fail = [&](const std::string& what) {
    ok = false;
    if (problems) problems->push_back(what);
  };
  if (!lcc.is_valid()) fail("CGAL is_valid() is false");
  for (auto d = lcc.darts().begin(); d != lcc.darts().end(); ++d) {
    if (lcc.attribute<0>(d) == lcc.null_handle || lcc.attribute<2>(d) == lcc.null_handle) {
      fail("a dart lacks its vertex or face attribute");
      break;
    }
    if (lcc.info_of_attribute<2>(lcc.attribute<2>(d)) == kUnlabelled) {
      fail("a face has no label");
      break;
    }
    if (lcc.is_free<2>(d)) {
      // Only the screen border has one side.
      const Point& p = lcc.point(d);
      const Point& q = lcc.point(lcc.alpha<0>(d));
      const bool border = (p.x() == q.x() && (p.x() == 0 || p.x() == impl_->width)) ||
                          (p.y() == q.y() && (p.y() == 0 || p.y() == impl_->height));
      if (!border) {
        fail("an inner edge has one side only");
        break;
      }
    }
  }
  const ImageGMapStats st = stats();
  if (st.darts > 0 && st.euler() != 1)
    fail("Euler's formula for the screen disc fails: V - E + F = " + std::to_string(st.euler()));
  return ok;
}

std::vector<PlanarFace> ImageGMap::faces() const {
  const Lcc& lcc = impl_->lcc;
  std::vector<PlanarFace> out;
  const auto cells = lcc.one_dart_per_cell<2>();  // one range: its end() is not free
  for (auto f = cells.begin(), end = cells.end(); f != end; ++f) {
    // The boundary walk: d at an edge's start, alpha0 to its end, alpha1 to
    // the next edge. Real edges rejoin into rings: after a real edge ending
    // at v comes the first later real edge leaving v (the walk between is a
    // bridge out and back).
    struct Step {
      Point from, to;
      bool fictive;
    };
    std::vector<Step> walk;
    DartC d = f;
    do {
      walk.push_back({lcc.point(d), lcc.point(lcc.alpha<0>(d)), lcc.info(d)});
      d = lcc.alpha<0, 1>(d);
    } while (d != DartC(f));
    // Real edges by start point, in walk order, to find successors fast.
    std::map<Point, std::vector<std::size_t>, PointLess> starting;
    for (std::size_t i = 0; i < walk.size(); ++i)
      if (!walk[i].fictive) starting[walk[i].from].push_back(i);
    auto successor = [&](std::size_t i) {
      const std::vector<std::size_t>& at = starting.at(walk[i].to);
      const auto later = std::upper_bound(at.begin(), at.end(), i);
      return later == at.end() ? at.front() : *later;
    };
    std::vector<bool> used(walk.size(), false);
    PlanarFace face;
    face.label = lcc.info<2>(f);
    std::vector<std::vector<glm::dvec2>> outer, holes;
    for (std::size_t start = 0; start < walk.size(); ++start) {
      if (walk[start].fictive || used[start]) continue;
      std::vector<Point> loop;
      for (std::size_t i = start; !used[i]; i = successor(i)) {
        used[i] = true;
        loop.push_back(walk[i].from);
      }
      split_loops(loop, outer, holes);
    }
    for (auto& r : outer) face.rings.push_back(std::move(r));
    for (auto& r : holes) face.rings.push_back(std::move(r));
    out.push_back(std::move(face));
  }
  return out;
}

}  // namespace faisceau
