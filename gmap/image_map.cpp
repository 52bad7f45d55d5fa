#include "gmap/image_map.h"

#include <map>
#include <set>
#include <unordered_set>

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_observer.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arr_walk_along_line_point_location.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Polygon_2_algorithms.h>

#include "gmap/image_arrangement.h"

namespace faisceau {
namespace {

// Faces created by a split keep the label of the face they came from.
class LabelKeeper : public CGAL::Arr_observer<Arrangement> {
 public:
  explicit LabelKeeper(Arrangement& arr) : CGAL::Arr_observer<Arrangement>(arr) {}
  void after_split_face(Face_handle f, Face_handle new_f, bool) override { new_f->set_data(f->data()); }
};

}  // namespace

struct ImageMap::Impl {
  Arrangement arr;
  LabelKeeper keeper{arr};
  CGAL::Arr_walk_along_line_point_location<Arrangement> locator{arr};

  Vertex_handle vertex_at(const ExactPoint2& p) {
    const auto located = locator.locate(p);
    const Vertex_const_handle* v = boost::get<Vertex_const_handle>(&located);
    CGAL_assertion(v != nullptr);
    return arr.non_const_handle(*v);
  }

  // The halfedges along the polygon's boundary, each directed so that the
  // polygon is on its left (the polygon is counter-clockwise).
  std::vector<Halfedge_handle> boundary(const std::vector<ExactPoint2>& polygon) {
    std::vector<Halfedge_handle> out;
    const std::size_t n = polygon.size();
    for (std::size_t k = 0; k < n; ++k) {
      const ExactPoint2& a = polygon[k];
      const ExactPoint2& b = polygon[(k + 1) % n];
      Vertex_handle v = vertex_at(a);
      while (v->point() != b) {
        Halfedge_handle next;
        auto around = v->incident_halfedges();  // halfedges whose target is v
        const auto first = around;
        do {
          const Halfedge_handle out_edge = around->twin();
          const ExactPoint2& t = out_edge->target()->point();
          // The next vertex along a -> b: t in (v, b].
          if (t != v->point() && CGAL::collinear(a, b, t) &&
              CGAL::collinear_are_ordered_along_line(v->point(), t, b)) {
            next = out_edge;
            break;
          }
        } while (++around != first);
        CGAL_assertion(next != Halfedge_handle());
        out.push_back(next);
        v = next->target();
      }
    }
    return out;
  }

  // Removes the edges among `edges` whose two faces are `same`, then the
  // vertices left isolated or in the middle of a straight edge. Returns the
  // number of edges removed.
  template <class Same>
  std::size_t remove_redundant(const std::vector<Halfedge_handle>& edges, const Same& same) {
    std::set<const void*> seen;
    std::vector<Halfedge_handle> redundant;
    for (const Halfedge_handle h : edges) {
      if (!seen.insert(&*h).second || !seen.insert(&*h->twin()).second) continue;
      if (same(h->face()->data(), h->twin()->face()->data())) redundant.push_back(h);
    }
    std::set<const void*> touched_set;
    std::vector<Vertex_handle> touched;
    for (const Halfedge_handle h : redundant)
      for (const Vertex_handle v : {h->source(), h->target()})
        if (touched_set.insert(&*v).second) touched.push_back(v);
    for (const Halfedge_handle h : redundant) arr.remove_edge(h, false, false);
    for (const Vertex_handle v : touched) {
      if (v->is_isolated()) {
        arr.remove_isolated_vertex(v);
      } else if (v->degree() == 2) {
        const Halfedge_handle e1 = v->incident_halfedges();                     // ends at v
        const Halfedge_handle e2 = std::next(v->incident_halfedges())->twin();  // starts at v
        const ExactPoint2& a = e1->source()->point();
        const ExactPoint2& c = e2->target()->point();
        if (CGAL::collinear(a, v->point(), c)) arr.merge_edge(e1, e2, Segment(a, c));
      }
    }
    return redundant.size();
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
    std::set<const void*> seen;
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
      if (!f->is_unbounded()) visit_ccb(f->outer_ccb());
      for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) visit_ccb(*hole);
    }
    return faces;
  }
};

namespace {

// The two points where the line {d = 0} crosses the convex polygon, if it
// cuts its interior.
bool clip_line(const std::vector<ExactPoint2>& polygon, const ScreenAffine& d, ExactPoint2& p,
               ExactPoint2& q) {
  std::vector<ExactPoint2> hits;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n && hits.size() < 2; ++k) {
    const ExactPoint2& a = polygon[k];
    const ExactPoint2& b = polygon[(k + 1) % n];
    const ExactFT da = d(a), db = d(b);
    const CGAL::Sign sa = CGAL::sign(da), sb = CGAL::sign(db);
    if (sa == CGAL::ZERO) {
      if (hits.empty() || hits.back() != a) hits.push_back(a);
    } else if (sb != CGAL::ZERO && sa != sb) {
      const ExactFT t = da / (da - db);
      hits.push_back(ExactPoint2(a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y())));
    }
  }
  if (hits.size() < 2 || hits[0] == hits[1]) return false;
  p = hits[0];
  q = hits[1];
  return true;
}

// A closed loop of a face boundary: the outer ring if it turns
// counter-clockwise on the outer boundary, otherwise a hole. Loops of fewer
// than 3 vertices enclose nothing (an edge walked both ways).
void emit(const std::vector<ExactPoint2>& loop, bool outer, std::vector<std::vector<ExactPoint2>>& rings,
          std::vector<std::vector<ExactPoint2>>& holes) {
  if (loop.size() < 3) return;
  const bool positive = CGAL::orientation_2(loop.begin(), loop.end(), Exact()) == CGAL::COUNTERCLOCKWISE;
  (outer && positive ? rings : holes).push_back(loop);
}

// Is some vertex of f's outer boundary on the positive side of d?
CGAL::Sign side_of(Face_handle f, const ScreenAffine& d) {
  auto c = f->outer_ccb();
  const auto first = c;
  do {
    const CGAL::Sign s = CGAL::sign(d(c->target()->point()));
    if (s != CGAL::ZERO) return s;
  } while (++c != first);
  return CGAL::ZERO;
}

}  // namespace

ImageMap::ImageMap(int width, int height) : impl_(std::make_unique<Impl>()) {
  Arrangement& arr = impl_->arr;
  arr.unbounded_face()->set_data(kOutside);
  const ExactPoint2 corners[4] = {{0, 0}, {width, 0}, {width, height}, {0, height}};
  for (int k = 0; k < 4; ++k) CGAL::insert(arr, Segment(corners[k], corners[(k + 1) % 4]), impl_->locator);
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if (!f->is_unbounded()) f->set_data(kBackground);
}

ImageMap::~ImageMap() = default;
ImageMap::ImageMap(ImageMap&&) noexcept = default;
ImageMap& ImageMap::operator=(ImageMap&&) noexcept = default;

bool ImageMap::paint(const std::vector<ExactPoint2>& input, int label, const Compare& compare) {
  Impl& m = *impl_;
  ++counters_.paints;
  std::vector<ExactPoint2> polygon = input;
  if (CGAL::orientation(polygon[0], polygon[1], polygon[2]) == CGAL::CLOCKWISE)
    std::reverse(polygon.begin(), polygon.end());
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k)
    CGAL::insert(m.arr, Segment(polygon[k], polygon[(k + 1) % n]), m.locator);
  counters_.cut_segments += n;

  std::map<int, Comparison> verdicts;
  auto verdict = [&](int existing) -> const Comparison& {
    auto it = verdicts.find(existing);
    if (it == verdicts.end()) it = verdicts.emplace(existing, compare(existing)).first;
    return it->second;
  };

  // Where the new face crosses a face it overlaps, the exact line of
  // equal depth splits the map first.
  std::vector<Face_handle> faces = m.inside(m.boundary(polygon));
  std::set<int> crossing;
  for (const Face_handle f : faces)
    if (f->data() != label && verdict(f->data()).kind == Comparison::crossing) crossing.insert(f->data());
  for (const int other : crossing) {
    ExactPoint2 p, q;
    if (clip_line(polygon, verdicts[other].nearer_where, p, q)) {
      CGAL::insert(m.arr, Segment(p, q), m.locator);
      ++counters_.depth_splits;
    }
  }
  std::vector<Halfedge_handle> wall = m.boundary(polygon);
  if (!crossing.empty()) faces = m.inside(wall);

  bool changed = false;
  for (const Face_handle f : faces) {
    const int existing = f->data();
    if (existing == label) continue;
    const Comparison& c = verdict(existing);
    const bool wins = c.kind == Comparison::nearer ||
                      (c.kind == Comparison::crossing && side_of(f, c.nearer_where) == CGAL::POSITIVE);
    if (!wins) continue;
    f->set_data(label);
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

void ImageMap::merge_equal(const std::function<long(int)>& key) {
  Impl& m = *impl_;
  std::vector<Halfedge_handle> edges;
  for (auto e = m.arr.edges_begin(); e != m.arr.edges_end(); ++e) edges.push_back(e);
  auto same = [&](int a, int b) { return a != kOutside && b != kOutside && key(a) == key(b); };
  counters_.edges_removed += m.remove_redundant(edges, same);
}

std::size_t ImageMap::face_count() const { return impl_->arr.number_of_faces(); }
std::size_t ImageMap::edge_count() const { return impl_->arr.number_of_edges(); }
std::size_t ImageMap::vertex_count() const { return impl_->arr.number_of_vertices(); }

std::vector<ImageMap::Face> ImageMap::faces() const {
  std::vector<Face> out;
  for (auto f = impl_->arr.faces_begin(); f != impl_->arr.faces_end(); ++f) {
    if (f->is_unbounded()) continue;
    Face face;
    face.label = f->data();
    // A boundary may pass a vertex twice (a hole touching the outer
    // boundary, two holes touching): split it there into simple rings. The
    // outer boundary gives one ring of positive area and possibly holes.
    std::vector<std::vector<ExactPoint2>> holes;
    auto rings = [&](Ccb_halfedge_const_circulator c, bool outer) {
      std::vector<Vertex_const_handle> stack;
      const auto first = c;
      do {
        const Vertex_const_handle v = c->source();
        auto again = std::find(stack.begin(), stack.end(), v);
        if (again != stack.end()) {
          std::vector<ExactPoint2> loop;
          for (auto it = again; it != stack.end(); ++it) loop.push_back((*it)->point());
          stack.erase(again + 1, stack.end());
          emit(loop, outer, face.rings, holes);
        } else {
          stack.push_back(v);
        }
      } while (++c != first);
      std::vector<ExactPoint2> loop;
      for (const auto& v : stack) loop.push_back(v->point());
      emit(loop, outer, face.rings, holes);
    };
    rings(f->outer_ccb(), true);
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) rings(*hole, false);
    CGAL_assertion(face.rings.size() == 1);
    for (auto& h : holes) face.rings.push_back(std::move(h));
    out.push_back(std::move(face));
  }
  return out;
}

bool ImageMap::is_valid() const {
  const Arrangement& arr = impl_->arr;
  if (!arr.is_valid()) return false;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if ((f->data() == kOutside) != (&*f == &*arr.unbounded_face())) return false;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    if (e->face()->data() == e->twin()->face()->data()) return false;
  return true;
}

}  // namespace faisceau
