// `check`: exact validation of a map (docs/map-format.md).
//
// Method. Every ring edge and the four screen sides go into one CGAL
// arrangement, built by the aggregated sweep (CGAL::insert on a range).
// Identical segments (the two sides of a shared region boundary) are merged
// beforehand into one curve carrying the list of ring edges on it; every
// arrangement edge keeps the set of these curves on it (merged where
// collinear curves overlap in part), so partial overlaps are tracked too. Then:
//  - at each arrangement vertex, the ring edges through it tell whether a
//    ring touches or crosses itself;
//  - on each arrangement edge, the ring edges on it tell whether a ring
//    overlaps itself, whether two rings of one region share a piece of edge,
//    and which regions are neighbours (for the equal-path warning);
//  - a breadth-first walk over the faces from the unbounded one carries the
//    winding number of every ring (a sparse vector: only the rings around
//    the face), changed by +-1 per ring edge crossed according to its
//    direction, and the parity of screen sides crossed. A region's winding
//    number is the sum over its rings. Every face inside the screen must
//    have exactly one region of winding 1 and all others 0; outside, all 0.
//    Winding numbers being path-independent, each face is visited once.
//
// Kernel. The map's vertices are doubles, and in a valid map every vertex
// of the arrangement is one of them: T-junctions and overlaps of shared
// edges end at ring vertices; only edges that cross (the map is invalid)
// make new points. So the arrangement is first built with Epick's exact
// predicates on segments given by their end points (no cached line with
// rounded coefficients) and traits whose intersections return those end
// points and never construct one: doubles only, a few hundred bytes per
// region. A crossing aborts that build, and the check runs again on Epeck
// (exact constructions, lazy numbers), which places the crossings exactly
// and keeps the later predicates on them exact.
// Ring areas (sign and zero test) use a double sum with a rigorous error
// bound and exact rationals when the bound does not decide.
#include "gmap/map_check.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <map>
#include <limits>
#include <set>
#include <tuple>
#include <unordered_map>

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_non_caching_segment_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <boost/container/small_vector.hpp>

namespace faisceau {
namespace {

// A proper crossing of two map edges, met by the doubles-only build.
struct EdgesCross {};

// Segments between the map's own points: Epick predicates, and
// intersections that are end points of the segments (or overlaps between
// them); a crossing throws EdgesCross instead of rounding a new point.
class InputPointTraits : public CGAL::Arr_non_caching_segment_traits_2<CGAL::Epick> {
 public:
  using Kernel = CGAL::Epick;
  using Point_2 = Kernel::Point_2;

  class Intersect_2 {
   public:
    template <class OutputIterator>
    OutputIterator operator()(const X_monotone_curve_2& c1, const X_monotone_curve_2& c2, OutputIterator oi) const {
      using Result = boost::variant<std::pair<Point_2, Multiplicity>, X_monotone_curve_2>;
      if (!CGAL::do_overlap(c1.bbox(), c2.bbox())) return oi;
      const Point_2 &a = c1.min(), &b = c1.max(), &c = c2.min(), &d = c2.max();  // xy-sorted ends
      const CGAL::Orientation oc = CGAL::orientation(a, b, c), od = CGAL::orientation(a, b, d);
      if (oc == CGAL::COLLINEAR && od == CGAL::COLLINEAR) {  // on one line: the common part, if any
        const Point_2& lo = CGAL::compare_xy(a, c) == CGAL::SMALLER ? c : a;
        const Point_2& hi = CGAL::compare_xy(b, d) == CGAL::SMALLER ? b : d;
        const CGAL::Comparison_result order = CGAL::compare_xy(lo, hi);
        if (order == CGAL::EQUAL) *oi++ = Result(std::make_pair(lo, Multiplicity(0)));
        else if (order == CGAL::SMALLER)
          *oi++ = Result(CGAL::compare_xy(c1.source(), c1.target()) == CGAL::SMALLER ? X_monotone_curve_2(lo, hi)
                                                                                      : X_monotone_curve_2(hi, lo));
        return oi;
      }
      if (oc == od) return oi;  // c2 strictly on one side of c1's line
      const CGAL::Orientation oa = CGAL::orientation(c, d, a), ob = CGAL::orientation(c, d, b);
      if (oa == ob && oa != CGAL::COLLINEAR) return oi;
      // They meet at one point; it must be an end point of one of them.
      const Point_2* at = oc == CGAL::COLLINEAR ? &c : od == CGAL::COLLINEAR ? &d
                        : oa == CGAL::COLLINEAR ? &a : ob == CGAL::COLLINEAR ? &b : nullptr;
      if (!at) throw EdgesCross{};
      *oi++ = Result(std::make_pair(*at, Multiplicity(0)));
      return oi;
    }
  };
  Intersect_2 intersect_2_object() const { return Intersect_2(); }
};

// The merged segment groups on a curve: almost always one, two where
// collinear edges overlap in part, inline (a list node per curve would
// double the arrangement's memory).
using GroupSet = boost::container::small_vector<int, 2>;
struct MergeGroups {
  GroupSet operator()(const GroupSet& a, const GroupSet& b) const {
    GroupSet merged = a;
    for (const int g : b)
      if (std::find(merged.begin(), merged.end(), g) == merged.end()) merged.push_back(g);
    return merged;
  }
};

template <class Segment_traits>
struct ArrangementOf {
  using Traits = CGAL::Arr_curve_data_traits_2<Segment_traits, GroupSet, MergeGroups>;
  using Type = CGAL::Arrangement_2<Traits, CGAL::Arr_face_extended_dcel<Traits, int>>;
};
using ExactSegments = CGAL::Arr_segment_traits_2<CGAL::Epeck>;

// ---------------------------------------------------------------------------
// Messages.

std::string num(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}
std::string pt(const glm::dvec2& p) { return "(" + num(p.x) + ", " + num(p.y) + ")"; }
template <class Point>
std::string pt(const Point& p) {
  return pt(glm::dvec2(CGAL::to_double(p.x()), CGAL::to_double(p.y())));
}
std::string region_where(int r) { return "/regions/" + std::to_string(r); }
std::string ring_where(int r, int k) { return region_where(r) + "/rings/" + std::to_string(k); }

class Problems {
 public:
  Problems(std::vector<std::string>& out, std::size_t max) : out_(out), max_(max) {}
  void add(const std::string& s) {
    // Identical messages count once (up to a bound on the memory spent).
    if (seen_.size() < kMaxSeen ? !seen_.insert(s).second : seen_.count(s) > 0) return;
    ++count_;
    if (out_.size() < max_) out_.push_back(s);
  }
  std::size_t count() const { return count_; }

 private:
  static constexpr std::size_t kMaxSeen = 100000;
  std::vector<std::string>& out_;
  std::size_t max_;
  std::size_t count_ = 0;
  std::set<std::string> seen_;
};

// ---------------------------------------------------------------------------
// Exact sign of twice the shoelace area.

int exact_area_sign(const glm::dvec2* p, std::size_t n) {
  double s = 0, m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = p[i], b = p[(i + 1) % n];
    const double t1 = a.x * b.y, t2 = b.x * a.y;
    s += t1 - t2;
    m += std::fabs(t1) + std::fabs(t2);
  }
  // |computed - exact| <= gamma_{2n+1} * m (+ underflow terms): a generous
  // version of the classic bound for a sum of products.
  const double k = 2.0 * double(n) + 4.0;
  const double bound = m * k * 0x1p-52 + k * 0x1p-1020;
  if (std::isfinite(s) && std::isfinite(bound) && std::fabs(s) > bound) return s > 0 ? 1 : -1;
  CGAL::Exact_rational e(0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = p[i], b = p[(i + 1) % n];
    e += CGAL::Exact_rational(a.x) * CGAL::Exact_rational(b.y) -
         CGAL::Exact_rational(b.x) * CGAL::Exact_rational(a.y);
  }
  return CGAL::sign(e);
}

// Half the shoelace sum in doubles, of the differences from the first
// vertex (as a careful reader of the map would compute the area).
double shoelace_from_first(const glm::dvec2* p, std::size_t n) {
  double s = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const glm::dvec2 a = p[i] - p[0], b = p[i + 1] - p[0];
    s += a.x * b.y - b.x * a.y;
  }
  return s / 2;
}

// ---------------------------------------------------------------------------
// Paths.

bool same_path(const std::vector<PathElement>& a, const std::vector<PathElement>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const PathElement &x = a[i], &y = b[i];
    if (x.face != y.face || x.event != y.event || x.truncated != y.truncated || x.object != y.object ||
        x.lit != y.lit || !same_path(x.transmitted, y.transmitted))
      return false;
  }
  return true;
}

void check_path(const std::vector<PathElement>& path, const std::string& where, bool branch,
                int lights, Problems& problems) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PathElement& e = path[i];
    const std::string w = where + "/" + std::to_string(i);
    if (!branch && i == 0 && e.event != PathEvent::eye)
      problems.add(w + "/event: the first element of a path must be \"eye\", not \"" +
                   path_event_name(e.event) + "\"");
    if ((branch || i > 0) && e.event == PathEvent::eye)
      problems.add(w + "/event: \"eye\" after the first element of a path (expected \"reflect\" or \"refract\")");
    if (e.face < 0) problems.add(w + "/face: negative face index " + std::to_string(e.face));
    if (e.object.empty()) problems.add(w + "/object: empty object name");
    if (e.lit) {
      if (e.lit->size() != static_cast<std::size_t>(std::max(lights, 0)))
        problems.add(w + "/lit: " + std::to_string(e.lit->size()) + " values, but the map has " +
                     std::to_string(lights) + " light(s)");
      for (std::size_t k = 0; k < e.lit->size(); ++k) {
        const double v = (*e.lit)[k];
        if (!(v >= 0 && v <= 1))
          problems.add(w + "/lit/" + std::to_string(k) + ": " + num(v) + " is not in [0, 1]");
      }
    }
    if (e.truncated && i + 1 != path.size())
      problems.add(w + "/truncated: only the last element of a path (or of a transmitted branch) may be truncated");
    if (!e.transmitted.empty()) check_path(e.transmitted, w + "/transmitted", true, lights, problems);
  }
}

// ---------------------------------------------------------------------------
// Rings and the arrangement's input.

struct RingInfo {
  int region = 0, index = 0;       // /regions/region/rings/index
  std::size_t first = 0, size = 0;  // cleaned vertices in `points`
  bool usable = false;              // in the arrangement
  bool clean = false;               // usable, right orientation, simple
  bool self_reported = false;
};

struct EdgeRef {
  int ring;        // -1: a side of the screen
  int edge;        // edge i of the cleaned ring: vertex i -> vertex i+1
  signed char dir; // +1 when the edge goes from its xy-smaller end to the other
};

struct Group {  // identical segments, merged
  glm::dvec2 lo, hi;
  std::uint32_t first, count;  // in `refs`
};

bool xy_less(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

struct FaceStats {
  double area = 0;
  glm::dvec2 sample{0, 0};
};

template <class Ccb>
void add_ccb(Ccb start, FaceStats& st, bool& have_sample) {
  auto h = start;
  do {
    const glm::dvec2 a(CGAL::to_double(h->source()->point().x()), CGAL::to_double(h->source()->point().y()));
    const glm::dvec2 b(CGAL::to_double(h->target()->point().x()), CGAL::to_double(h->target()->point().y()));
    st.area += 0.5 * (a.x * b.y - b.x * a.y);
    if (!have_sample || xy_less(a, st.sample)) {
      st.sample = a;
      have_sample = true;
    }
  } while (++h != start);
}

// Area (from the vertices rounded to doubles: for messages only) and a
// sample boundary vertex, of the outer boundary when there is one.
template <class Face_handle>
FaceStats face_stats(Face_handle f) {
  FaceStats st;
  bool have = false;
  for (auto c = f->outer_ccbs_begin(); c != f->outer_ccbs_end(); ++c) add_ccb(*c, st, have);
  for (auto c = f->inner_ccbs_begin(); c != f->inner_ccbs_end(); ++c) {
    FaceStats inner;
    bool have_inner = false;
    add_ccb(*c, inner, have_inner);
    st.area += inner.area;  // inner boundaries turn clockwise: negative
    if (!have) {
      st.sample = inner.sample;
      have = true;
    }
  }
  return st;
}

using Winding = std::vector<std::pair<int, int>>;  // (ring, winding != 0), sorted by ring

void apply(Winding& w, int ring, int delta) {
  auto it = std::lower_bound(w.begin(), w.end(), std::make_pair(ring, std::numeric_limits<int>::min()));
  if (it != w.end() && it->first == ring) {
    it->second += delta;
    if (it->second == 0) w.erase(it);
  } else {
    w.insert(it, {ring, delta});
  }
}

// Same-path neighbours are listed up to this many, then counted.
constexpr std::size_t kMaxSamePathWarnings = 20;

// The partition itself, from the arrangement of the merged ring edges and
// the screen sides (see the method above).
template <class Segment_traits>
void check_partition(const MapData& map, const std::vector<Group>& groups, const std::vector<EdgeRef>& refs,
                     std::vector<RingInfo>& rings, MapCheckReport& report, Problems& problems) {
  using Traits = typename ArrangementOf<Segment_traits>::Traits;
  using Arrangement = typename ArrangementOf<Segment_traits>::Type;
  using Point = typename Segment_traits::Point_2;
  std::vector<Point> group_lo, group_hi;
  std::vector<typename Traits::Curve_2> curves;
  group_lo.reserve(groups.size());
  group_hi.reserve(groups.size());
  curves.reserve(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    group_lo.emplace_back(groups[g].lo.x, groups[g].lo.y);
    group_hi.emplace_back(groups[g].hi.x, groups[g].hi.y);
    curves.emplace_back(typename Segment_traits::Curve_2(group_lo.back(), group_hi.back()), GroupSet{int(g)});
  }

  Arrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());
  curves.clear();
  curves.shrink_to_fit();
  report.arrangement_vertices = arr.number_of_vertices();
  report.arrangement_edges = arr.number_of_edges();
  report.arrangement_faces = arr.number_of_faces();

  // ---- Vertices: does a ring touch or cross itself?
  struct Incidence {
    int ring, edge;
    bool at_end;  // the vertex is an end point of that ring edge
    bool operator<(const Incidence& o) const {
      return ring != o.ring ? ring < o.ring : edge != o.edge ? edge < o.edge : at_end < o.at_end;
    }
  };
  std::vector<Incidence> inc;
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    if (v->is_isolated()) continue;
    inc.clear();
    auto h = v->incident_halfedges(), start = h;
    do {
      for (const int g : h->curve().data()) {
        const Group& gr = groups[std::size_t(g)];
        bool at_end_known = false, at_end = false;
        for (std::uint32_t i = gr.first; i < gr.first + gr.count; ++i) {
          const EdgeRef& ref = refs[i];
          if (ref.ring < 0) continue;
          if (!at_end_known) {
            at_end = v->point() == group_lo[std::size_t(g)] || v->point() == group_hi[std::size_t(g)];
            at_end_known = true;
          }
          inc.push_back({ref.ring, ref.edge, at_end});
        }
      }
    } while (++h != start);
    if (inc.size() <= 1) continue;  // (1 happens only with bugs; 0 on the screen sides)
    std::sort(inc.begin(), inc.end());
    for (std::size_t i = 0; i < inc.size();) {
      std::size_t j = i;
      while (j < inc.size() && inc[j].ring == inc[i].ring) ++j;
      RingInfo& info = rings[std::size_t(inc[i].ring)];
      bool ok = false;
      if (j - i == 2 && inc[i].at_end && inc[i + 1].at_end && inc[i].edge != inc[i + 1].edge) {
        // Two consecutive edges at the vertex they share.
        const int n = int(info.size), a = inc[i].edge, b = inc[i + 1].edge;  // a < b
        ok = b == a + 1 || (a == 0 && b == n - 1);
      } else if (j - i == 2 && !inc[i].at_end && !inc[i + 1].at_end && inc[i].edge == inc[i + 1].edge) {
        ok = true;  // one edge passing through a vertex made by another ring
      }
      if (!ok) {
        info.clean = false;
        if (!info.self_reported) {
          info.self_reported = true;
          problems.add(ring_where(info.region, info.index) + ": not simple: the ring touches or crosses itself at " +
                       pt(v->point()));
        }
      }
      i = j;
    }
  }

  // ---- Edges: overlaps inside a region; neighbours with the same path.
  struct OnEdge {
    int region, ring;
    bool operator<(const OnEdge& o) const { return region != o.region ? region < o.region : ring < o.ring; }
    bool operator==(const OnEdge& o) const { return region == o.region && ring == o.ring; }
  };
  std::vector<OnEdge> on;
  std::set<std::pair<int, int>> same_path_warned, touching_reported;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    on.clear();
    for (const int g : e->curve().data()) {
      const Group& gr = groups[std::size_t(g)];
      for (std::uint32_t i = gr.first; i < gr.first + gr.count; ++i)
        if (refs[i].ring >= 0) on.push_back({rings[std::size_t(refs[i].ring)].region, refs[i].ring});
    }
    if (on.size() < 2) continue;
    std::sort(on.begin(), on.end());
    const auto along = [&] { return pt(e->source()->point()) + " - " + pt(e->target()->point()); };
    for (std::size_t i = 0; i + 1 < on.size(); ++i) {
      if (on[i] == on[i + 1]) {
        RingInfo& info = rings[std::size_t(on[i].ring)];
        info.clean = false;
        if (!info.self_reported) {
          info.self_reported = true;
          problems.add(ring_where(info.region, info.index) + ": not simple: two of its edges overlap along " + along());
        }
      } else if (on[i].region == on[i + 1].region && touching_reported.insert({on[i].ring, on[i + 1].ring}).second) {
        const RingInfo &a = rings[std::size_t(on[i].ring)], &b = rings[std::size_t(on[i + 1].ring)];
        problems.add(region_where(a.region) + ": " +
                     (a.index == 0 ? "hole " + std::to_string(b.index) + " touches the outer ring"
                                   : "holes " + std::to_string(a.index) + " and " + std::to_string(b.index) +
                                         " touch each other") +
                     " along an edge (" + along() + "); rings of a region may only touch at points");
      }
    }
    // Distinct regions on this edge with the same path (a valid map has at
    // most two; many more only in a map invalid anyway: not worth O(n^2)).
    if (on.size() > 8) continue;
    for (std::size_t i = 0; i < on.size(); ++i)
      for (std::size_t j = i + 1; j < on.size(); ++j) {
        const int a = on[i].region, b = on[j].region;
        if (a == b || same_path_warned.count({a, b})) continue;
        if (same_path(map.regions[std::size_t(a)].path, map.regions[std::size_t(b)].path)) {
          same_path_warned.insert({a, b});
          if (same_path_warned.size() <= kMaxSamePathWarnings)
            report.warnings.push_back(region_where(a) + " and " + region_where(b) +
                                      " share an edge and have the same path (they could be one region)");
        }
      }
  }
  if (same_path_warned.size() > kMaxSamePathWarnings)
    report.warnings.push_back("... and " + std::to_string(same_path_warned.size() - kMaxSamePathWarnings) +
                              " more pairs of neighbouring regions with the same path (" +
                              std::to_string(same_path_warned.size()) + " in all)");

  // ---- Faces: winding numbers by a walk from the unbounded face.
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data(0);
  struct Pending {
    typename Arrangement::Face_handle face;
    Winding winding;
    bool inside;
  };
  std::deque<Pending> queue;
  queue.push_back({arr.unbounded_face(), {}, false});
  arr.unbounded_face()->set_data(1);
  std::map<std::pair<int, int>, FaceStats> overlaps;  // by region pair: total area, a sample
  std::set<int> outside_reported, multiple_reported;
  std::set<std::pair<int, int>> nesting_reported;
  std::set<std::tuple<int, int, int>> overlapping_holes;
  std::vector<char> region_clean(map.regions.size(), 1);
  for (const RingInfo& info : rings)
    if (!info.clean) region_clean[std::size_t(info.region)] = 0;
  std::vector<std::pair<int, int>> per_region;  // (region, winding) of the current face
  while (!queue.empty()) {
    Pending cur = std::move(queue.front());
    queue.pop_front();
    const auto f = cur.face;

    // Per region: the sum of its rings' windings, and nesting faults.
    per_region.clear();
    for (std::size_t i = 0; i < cur.winding.size();) {
      const int region = rings[std::size_t(cur.winding[i].first)].region;
      int total = 0, outer = 0, holes_in = 0;
      int hole_a = -1, hole_b = -1;
      std::size_t j = i;
      for (; j < cur.winding.size() && rings[std::size_t(cur.winding[j].first)].region == region; ++j) {
        const RingInfo& info = rings[std::size_t(cur.winding[j].first)];
        const int wn = cur.winding[j].second;
        total += wn;
        if (info.index == 0) outer = wn;
        else if (wn == -1) {
          ++holes_in;
          if (hole_a < 0) hole_a = info.index;
          else if (hole_b < 0) hole_b = info.index;
        }
      }
      if (region_clean[std::size_t(region)]) {
        if (outer == 0 && holes_in > 0) {
          if (nesting_reported.insert({region, hole_a}).second)
            problems.add(ring_where(region, hole_a) + ": the hole is not inside the outer ring (near " +
                         pt(face_stats(f).sample) + ")");
        } else if (outer == 1 && holes_in > 1) {
          if (overlapping_holes.insert({region, hole_a, hole_b}).second)
            problems.add(region_where(region) + ": holes " + std::to_string(hole_a) + " and " +
                         std::to_string(hole_b) + " overlap (near " + pt(face_stats(f).sample) + ")");
        }
      }
      if (total != 0) per_region.emplace_back(region, total);
      i = j;
    }
    if (cur.inside) {
      std::vector<int> covering;
      bool bad = false;
      for (const auto& [region, wn] : per_region) {
        if (wn == 1) covering.push_back(region);
        else bad = true;
      }
      if (!bad && covering.empty()) {
        const FaceStats st = face_stats(f);
        problems.add("gap: an area of " + num(st.area) + " px^2 near " + pt(st.sample) +
                     " is covered by no region");
      } else if (covering.size() >= 2) {
        const FaceStats st = face_stats(f);
        // The first pairs only: hundreds of regions piled up on one face
        // need not make tens of thousands of pairs.
        for (std::size_t a = 0; a < std::min<std::size_t>(covering.size(), 4); ++a)
          for (std::size_t b = a + 1; b < std::min<std::size_t>(covering.size(), 4); ++b) {
            auto [it, fresh] = overlaps.try_emplace({covering[a], covering[b]}, FaceStats{0, st.sample});
            it->second.area += st.area;
          }
      } else if (bad) {
        // A region covering a face twice, or negatively: the ring faults
        // reported above explain it; report the coverage too.
        for (const auto& [region, wn] : per_region)
          if (wn != 1 && multiple_reported.insert(region).second)
            problems.add(region_where(region) + ": covers some area " + std::to_string(wn) +
                         " times (near " + pt(face_stats(f).sample) + "); a region covers a point 0 or 1 times");
      }
    } else {
      for (const auto& [region, wn] : per_region)
        if (outside_reported.insert(region).second)
          problems.add(region_where(region) + ": covers area outside the screen (near " +
                       pt(face_stats(f).sample) + ")");
    }

    // Neighbours.
    const auto visit = [&](auto h) {
      const auto g = h->twin()->face();
      if (g->data() != 0) return;
      g->set_data(1);
      Winding next = cur.winding;
      bool inside = cur.inside;
      // Crossing from the left of h (face f) to its right.
      const int hd = h->direction() == CGAL::ARR_LEFT_TO_RIGHT ? 1 : -1;
      for (const int gi : h->curve().data()) {
        const Group& gr = groups[std::size_t(gi)];
        for (std::uint32_t i = gr.first; i < gr.first + gr.count; ++i) {
          const EdgeRef& ref = refs[i];
          if (ref.ring < 0) inside = !inside;
          else apply(next, ref.ring, -ref.dir * hd);
        }
      }
      queue.push_back({g, std::move(next), inside});
    };
    for (auto c = f->outer_ccbs_begin(); c != f->outer_ccbs_end(); ++c) {
      auto h = *c, start = h;
      do visit(h); while (++h != start);
    }
    for (auto c = f->inner_ccbs_begin(); c != f->inner_ccbs_end(); ++c) {
      auto h = *c, start = h;
      do visit(h); while (++h != start);
    }
  }
  for (const auto& [pair, st] : overlaps)
    problems.add("overlap: " + region_where(pair.first) + " and " + region_where(pair.second) +
                 " both cover an area of " + num(st.area) + " px^2 near " + pt(st.sample));

}

}  // namespace

MapCheckReport check_map(const MapData& map, std::size_t max_problems) {
  MapCheckReport report;
  Problems problems(report.problems, max_problems);
  const double W = map.width, H = map.height;
  report.screen_area = W * H;
  report.regions = map.regions.size();

  if (map.width <= 0 || map.height <= 0) problems.add("/width: the screen must have a positive size");
  if (map.lights < 0) problems.add("/lights: negative light count");

  // Ids, colours, paths.
  std::unordered_map<int, int> id_index;
  for (std::size_t r = 0; r < map.regions.size(); ++r) {
    const Region& reg = map.regions[r];
    const std::string w = region_where(int(r));
    if (reg.id < 0) problems.add(w + "/id: negative id " + std::to_string(reg.id));
    const auto [it, fresh] = id_index.emplace(reg.id, int(r));
    if (!fresh) problems.add(w + "/id: id " + std::to_string(reg.id) + " is also used by " + region_where(it->second));
    const glm::dvec3 c = reg.color;
    if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) || c.x < 0 || c.y < 0 || c.z < 0)
      problems.add(w + "/color: components must be finite and non-negative");
    if (reg.path.empty() && c != map.background)
      problems.add(w + "/color: an empty path (the background) must have the background colour");
    check_path(reg.path, w + "/path", false, map.lights, problems);
    if (reg.rings.empty()) problems.add(w + "/rings: no rings");
  }

  // Rings: size, repeated vertices, screen, area and orientation.
  std::vector<RingInfo> rings;
  std::vector<glm::dvec2> points;
  for (std::size_t r = 0; r < map.regions.size(); ++r) {
    const Region& reg = map.regions[r];
    for (std::size_t k = 0; k < reg.rings.size(); ++k) {
      const Ring& ring = reg.rings[k];
      const std::string w = ring_where(int(r), int(k));
      report.rings += 1;
      report.vertices += ring.size();
      report.covered_area += ring_area(ring);
      RingInfo info;
      info.region = int(r);
      info.index = int(k);
      info.first = points.size();
      std::size_t outside = 0;
      glm::dvec2 first_outside{0, 0};
      bool finite = true;
      std::size_t repeats = 0;
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec2 p = ring[i];
        finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
        if (!(p.x >= 0 && p.x <= W && p.y >= 0 && p.y <= H)) {
          if (!outside++) first_outside = p;
        }
        if (ring.size() >= 2 && p == ring[(i + 1) % ring.size()]) {
          if (!repeats++)
            problems.add(w + ": vertex " + std::to_string((i + 1) % ring.size()) + " " + pt(p) +
                         " repeats the previous one");
          continue;
        }
        points.push_back(p);
      }
      if (outside)
        problems.add(w + ": " + std::to_string(outside) + " vertex(es) outside the screen [0, " + num(W) +
                     "] x [0, " + num(H) + "], the first " + pt(first_outside));
      info.size = points.size() - info.first;
      if (!finite) {
        problems.add(w + ": a coordinate is not a finite number");
      } else if (ring.size() < 3) {
        problems.add(w + ": " + std::to_string(ring.size()) + " vertices (a ring needs at least 3)");
      } else if (info.size < 3) {
        problems.add(w + ": fewer than 3 distinct vertices");
      } else if (outside == 0) {  // off the screen (reported): kept out of the arrangement, which needs
                                  // coordinates whose products stay finite (1e308 crashed CGAL's sweep)
        const int sign = exact_area_sign(points.data() + info.first, info.size);
        const double rounded = shoelace_from_first(points.data() + info.first, info.size);
        if (sign == 0) {
          problems.add(w + ": zero area");
        } else if (rounded == 0 || (rounded > 0) != (sign > 0)) {
          // Nonzero, but a sliver below what doubles resolve: the writer
          // absorbs regions thinner than its grid (ImageMap::absorb_slivers).
          problems.add(w + ": an area below what doubles resolve (the shoelace sum from its first vertex gives " +
                       num(rounded) + " px^2, of the wrong sign or zero)");
        } else {
          info.usable = true;
          const bool outer = k == 0;
          info.clean = (sign > 0) == outer;
          if (outer && sign < 0)
            problems.add(w + ": the outer ring has negative area (wrong orientation: outer rings are positive, "
                             "clockwise on screen with y down)");
          if (!outer && sign > 0)
            problems.add(w + ": a hole has positive area (wrong orientation: holes are negative)");
        }
      }
      rings.push_back(info);
    }
  }

  // Edges list (optional in the file): light sanity checks.
  if (map.edges) {
    for (std::size_t i = 0; i < map.edges->size(); ++i) {
      const MapEdge& e = (*map.edges)[i];
      const std::string w = "/edges/" + std::to_string(i);
      if (e.a == e.b) problems.add(w + ": a and b are the same point");
      for (const glm::dvec2& p : {e.a, e.b})
        if (!(p.x >= 0 && p.x <= W && p.y >= 0 && p.y <= H))
          problems.add(w + ": end point " + pt(p) + " outside the screen");
      if (e.left >= 0 && !id_index.count(e.left))
        problems.add(w + "/left: no region has id " + std::to_string(e.left));
      if (e.right >= 0 && !id_index.count(e.right))
        problems.add(w + "/right: no region has id " + std::to_string(e.right));
    }
  }

  if (map.width <= 0 || map.height <= 0) {
    report.problem_count = problems.count();
    report.valid = false;
    return report;
  }

  // ---- The arrangement's input: ring edges and screen sides, identical
  // segments merged.
  std::vector<EdgeRef> all;
  std::vector<std::pair<glm::dvec2, glm::dvec2>> ends;  // lo, hi per entry of `all`
  for (std::size_t ri = 0; ri < rings.size(); ++ri) {
    const RingInfo& info = rings[ri];
    if (!info.usable) continue;
    for (std::size_t i = 0; i < info.size; ++i) {
      const glm::dvec2 a = points[info.first + i], b = points[info.first + (i + 1) % info.size];
      const bool fwd = xy_less(a, b);
      all.push_back({int(ri), int(i), static_cast<signed char>(fwd ? 1 : -1)});
      ends.emplace_back(fwd ? a : b, fwd ? b : a);
    }
  }
  const glm::dvec2 corners[4] = {{0, 0}, {W, 0}, {W, H}, {0, H}};
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2 a = corners[i], b = corners[(i + 1) % 4];
    const bool fwd = xy_less(a, b);
    all.push_back({-1, i, static_cast<signed char>(fwd ? 1 : -1)});
    ends.emplace_back(fwd ? a : b, fwd ? b : a);
  }
  std::vector<std::uint32_t> order(all.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = std::uint32_t(i);
  const auto key_less = [&](std::uint32_t i, std::uint32_t j) {
    const auto &a = ends[i], &b = ends[j];
    if (a.first.x != b.first.x) return a.first.x < b.first.x;
    if (a.first.y != b.first.y) return a.first.y < b.first.y;
    if (a.second.x != b.second.x) return a.second.x < b.second.x;
    return a.second.y < b.second.y;
  };
  std::sort(order.begin(), order.end(), key_less);
  std::vector<EdgeRef> refs;
  refs.reserve(all.size());
  std::vector<Group> groups;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::uint32_t e = order[i];
    if (i == 0 || key_less(order[i - 1], e))
      groups.push_back({ends[e].first, ends[e].second, std::uint32_t(refs.size()), 0});
    refs.push_back(all[e]);
    ++groups.back().count;
  }
  all.clear();
  all.shrink_to_fit();
  ends.clear();
  ends.shrink_to_fit();

  // Doubles-only first; a crossing (an invalid map) needs exact constructions.
  try {
    check_partition<InputPointTraits>(map, groups, refs, rings, report, problems);
  } catch (const EdgesCross&) {
    report.edges_cross = true;
    check_partition<ExactSegments>(map, groups, refs, rings, report, problems);
  }

  if (problems.count() == 0 && !(std::fabs(report.covered_area - report.screen_area) <= 1e-9 * report.screen_area))
    problems.add("the regions' areas add up to " + num(report.covered_area) + " px^2, not the screen's " +
                 num(report.screen_area));

  report.problem_count = problems.count();
  report.valid = problems.count() == 0;
  return report;
}

}  // namespace faisceau
