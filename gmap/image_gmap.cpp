#include "gmap/image_gmap.h"

#include <algorithm>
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

// Joins every hole of face f to its outer boundary by a fictive edge: holes
// by decreasing rightmost vertex M, each to the nearest boundary vertex P
// right of M that sees M (the segment crosses nothing and enters the face
// at both ends) -- the classic bridge of ear clipping with holes, whose
// existence argument holds because holes to the right are merged first.
std::size_t bridge_holes(Arr& arr, FaceH f) {
  std::size_t bridges = 0;
  while (f->number_of_inner_ccbs() > 0) {
    // The hole with the rightmost vertex.
    Halfedge best_at;
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole)
      for (const Halfedge h : ccb_edges(*hole))
        if (best_at == Halfedge() || PointLess()(best_at->target()->point(), h->target()->point()))
          best_at = h;
    const Point m = best_at->target()->point();
    std::vector<Halfedge> all;  // every boundary edge of f
    for (const Halfedge h : ccb_edges(f->outer_ccb())) all.push_back(h);
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole)
      for (const Halfedge h : ccb_edges(*hole)) all.push_back(h);
    std::vector<std::pair<double, Halfedge>> candidates;  // h ends at the candidate P
    for (const Halfedge h : ccb_edges(f->outer_ccb())) {
      const Point& p = h->target()->point();
      if (p.x() < m.x()) continue;
      const double dx = p.x() - m.x(), dy = p.y() - m.y();
      candidates.push_back({dx * dx + dy * dy, h});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Halfedge chosen;
    const Point& m_prev = best_at->source()->point();
    const Point& m_next = best_at->next()->target()->point();
    for (const auto& [distance, h] : candidates) {
      const Point& p = h->target()->point();
      if (p == m) continue;
      if (!in_wedge(h->source()->point(), p, h->next()->target()->point(), m)) continue;
      if (!in_wedge(m_prev, m, m_next, p)) continue;
      const K::Segment_2 bridge(m, p);
      bool clear = true;
      for (const Halfedge e : all) {
        const Point& s = e->source()->point();
        const Point& t = e->target()->point();
        const bool shares = s == m || s == p || t == m || t == p;
        if (!shares) {
          if (CGAL::do_intersect(bridge, K::Segment_2(s, t))) clear = false;
        } else {
          // An edge at an end of the bridge blocks it only by running along it.
          const Point& other = (s == m || s == p) ? t : s;
          if (CGAL::collinear(m, p, other) && CGAL::collinear_are_ordered_along_line(m, other, p)) clear = false;
        }
        if (!clear) break;
      }
      if (clear) {
        chosen = h;
        break;
      }
    }
    CGAL_assertion(chosen != Halfedge());
    if (chosen == Halfedge()) throw std::logic_error("image map: no bridge found for a hole");
    const Halfedge bridge = arr.insert_at_vertices(K::Segment_2(m, chosen->target()->point()),
                                                   best_at->target(), chosen->target());
    bridge->set_data(true);
    bridge->twin()->set_data(true);
    ++bridges;
  }
  return bridges;
}

// Splits a closed walk of points where it passes a vertex twice into simple
// loops, giving positive ones to `outer` and the others to `holes`.
void split_loops(const std::vector<Point>& walk, std::vector<std::vector<glm::dvec2>>& outer,
                 std::vector<std::vector<glm::dvec2>>& holes) {
  std::vector<Point> stack;
  auto emit = [&](const std::vector<Point>& loop) {
    if (loop.size() < 3) return;
    std::vector<glm::dvec2> ring;
    for (const auto& p : loop) ring.push_back(vec(p));
    const bool positive = CGAL::orientation_2(loop.begin(), loop.end(), K()) == CGAL::COUNTERCLOCKWISE;
    (positive ? outer : holes).push_back(std::move(ring));
  };
  for (const Point& p : walk) {
    auto again = std::find(stack.begin(), stack.end(), p);
    if (again != stack.end()) {
      emit(std::vector<Point>(again, stack.end()));
      stack.erase(again + 1, stack.end());
    } else {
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
  for (auto f = lcc.one_dart_per_cell<2>().begin(); f != lcc.one_dart_per_cell<2>().end(); ++f) {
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
    std::vector<std::size_t> real;
    for (std::size_t i = 0; i < walk.size(); ++i)
      if (!walk[i].fictive) real.push_back(i);
    std::vector<bool> used(walk.size(), false);
    PlanarFace face;
    face.label = lcc.info<2>(f);
    std::vector<std::vector<glm::dvec2>> outer, holes;
    for (std::size_t start : real) {
      if (used[start]) continue;
      std::vector<Point> loop;
      std::size_t i = start;
      while (!used[i]) {
        used[i] = true;
        loop.push_back(walk[i].from);
        std::size_t j = (i + 1) % walk.size();
        while (walk[j].fictive || !(walk[j].from == walk[i].to)) j = (j + 1) % walk.size();
        i = j;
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
