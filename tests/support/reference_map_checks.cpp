#include "support/reference_map_checks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <list>
#include <random>
#include <sstream>
#include <tuple>
#include <type_traits>

#include <glm/geometric.hpp>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include "gmap/map_check.h"
#include "gmap/scene_map.h"
#include "support/test_support.h"
#include "visibility/direct_visibility.h"

namespace faisceau::reference {

namespace {

// The pipeline's entry points take the scene's 3-G-map (SceneMap); older
// trees took the Scene itself. Either works here.
template <class S, class = void>
struct takes_scene_map : std::false_type {};
template <class S>
struct takes_scene_map<S, std::void_t<decltype(compute_direct_visibility(std::declval<const S&>(), 0, 0))>>
    : std::true_type {};

template <class S = SceneMap>
MapData run_pipeline(const Scene& scene, int width, int height, Kernel kernel, int threads) {
  if constexpr (takes_scene_map<S>::value) {
    const S scene_map(scene);
    VisibilityOptions options(kernel);
    options.threads = threads;
    DirectVisibility visibility = compute_direct_visibility(scene_map, width, height, options);
    return direct_map_data(scene_map, visibility, width, height);
  } else {
    const std::conditional_t<true, Scene, S>& s = scene;
    DirectVisibility visibility = compute_direct_visibility(s, width, height);
    return direct_map_data(s, visibility, width, height);
  }
}

}  // namespace

MapData direct_map(const Scene& scene, int width, int height, double* seconds, Kernel kernel, int threads) {
  const auto start = std::chrono::steady_clock::now();
  MapData map = run_pipeline(scene, width, height, kernel, threads);
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return map;
}

Scene scene_from_json(const std::string& json, std::vector<std::string>* warnings) {
  return load_scene_text(json, "test.json", test::data_path("scenes"),
                         [warnings](const std::string& where, const std::string& what) {
                           if (warnings) warnings->push_back(where + ": " + what);
                         });
}

// Relative to the first vertex, in long double: a sub-pixel ring far from
// the origin keeps its area (plain x_i y_{i+1} terms of ~1e4 px^2 would
// bury an area of 1e-15 px^2 in their rounding).
double shoelace(const Ring& ring) {
  long double twice = 0;
  const glm::dvec2& o = ring[0];
  for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
    const long double ax = (long double)ring[k].x - o.x, ay = (long double)ring[k].y - o.y;
    const long double bx = (long double)ring[k + 1].x - o.x, by = (long double)ring[k + 1].y - o.y;
    twice += ax * by - ay * bx;
  }
  return double(twice / 2);
}

namespace {

// Constrained Delaunay triangulation of a region's rings; faces inside the
// region have an odd nesting level.
struct FaceInfo {
  int nesting = -1;
};
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using TDS = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, TDS, CGAL::Exact_predicates_tag>;

void mark(CDT& cdt, CDT::Face_handle start, int level, std::list<CDT::Edge>& border) {
  if (start->info().nesting != -1) return;
  std::list<CDT::Face_handle> queue{start};
  while (!queue.empty()) {
    CDT::Face_handle f = queue.front();
    queue.pop_front();
    if (f->info().nesting != -1) continue;
    f->info().nesting = level;
    for (int i = 0; i < 3; ++i) {
      const CDT::Edge e(f, i);
      CDT::Face_handle n = f->neighbor(i);
      if (n->info().nesting != -1) continue;
      if (cdt.is_constrained(e))
        border.push_back(e);
      else
        queue.push_back(n);
    }
  }
}

using Triangle = std::array<glm::dvec2, 3>;

std::vector<Triangle> triangulate(const Region& region) {
  CDT cdt;
  for (const Ring& ring : region.rings)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const glm::dvec2& a = ring[k];
      const glm::dvec2& b = ring[(k + 1) % ring.size()];
      if (a != b) cdt.insert_constraint(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y));
    }
  if (cdt.dimension() != 2) return {};  // a degenerate (zero-area) region
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::list<CDT::Edge> border;
  mark(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    const CDT::Edge e = border.front();
    border.pop_front();
    CDT::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) mark(cdt, n, e.first->info().nesting + 1, border);
  }
  std::vector<Triangle> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting % 2 != 1) continue;
    Triangle t;
    for (int i = 0; i < 3; ++i) t[i] = {f->vertex(i)->point().x(), f->vertex(i)->point().y()};
    out.push_back(t);
  }
  return out;
}

double segment_distance(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dvec2 ab = b - a, ap = p - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  double s = len2 > 0 ? (ap.x * ab.x + ap.y * ab.y) / len2 : 0;
  s = std::clamp(s, 0.0, 1.0);
  const glm::dvec2 d = ap - ab * s;
  return std::sqrt(d.x * d.x + d.y * d.y);
}

double boundary_distance(const Region& region, const glm::dvec2& p) {
  double best = 1e300;
  for (const Ring& ring : region.rings)
    for (std::size_t k = 0; k < ring.size(); ++k)
      best = std::min(best, segment_distance(p, ring[k], ring[(k + 1) % ring.size()]));
  return best;
}

double uniform(std::mt19937_64& g) { return double(g() >> 11) * 0x1p-53; }

int label_of(const Region& r) { return r.path.empty() ? -1 : r.path[0].face; }

}  // namespace

std::string LabelReport::summary() const {
  std::ostringstream s;
  s << "valid " << valid << " (" << problem_count << " problems), covered " << covered_area << " / "
    << screen_area << " px^2 (own sum " << own_covered_area << "), " << regions << " regions, "
    << centroid_points << " centroids + " << random_points << " random points, " << far.size()
    << " mismatches inside, " << near.size() << " within the boundary band, " << exact_fallbacks
    << " exact fallbacks";
  if (regions_without_triangles) s << ", " << regions_without_triangles << " regions without triangles";
  return s.str();
}

std::string LabelReport::mismatch_text(std::size_t max) const {
  std::ostringstream s;
  s.precision(17);
  auto put = [&](const char* what, const std::vector<Mismatch>& list) {
    for (std::size_t k = 0; k < list.size() && k < max; ++k) {
      const Mismatch& m = list[k];
      s << what << ": region " << m.region << " point (" << m.x << ", " << m.y << ") expected face "
        << m.expected << " found " << m.found << " (" << m.boundary_distance << " px from the boundary)"
        << (m.hits.empty() ? "" : "; the sight line meets:" + m.hits) << "\n";
    }
  };
  put("inside", far);
  put("band", near);
  for (std::size_t k = 0; k < problems.size() && k < max; ++k) s << "problem: " << problems[k] << "\n";
  return s.str();
}

LabelReport check_labels(const MapData& map, const ReferenceRayCast& ray, const LabelOptions& options) {
  LabelReport rep;
  const MapCheckReport check = check_map(map, 50);
  rep.valid = check.valid;
  rep.problem_count = check.problem_count;
  rep.problems.assign(check.problems.begin(), check.problems.begin() + std::min<std::size_t>(check.problems.size(), 10));
  rep.covered_area = check.covered_area;
  rep.screen_area = double(map.width) * map.height;
  rep.regions = map.regions.size();
  const std::size_t fallbacks_before = ray.exact_fallbacks();

  for (std::size_t ri = 0; ri < map.regions.size(); ++ri) {
    const Region& region = map.regions[ri];
    const int label = label_of(region);
    double area = 0, perimeter = 0;
    std::size_t edges = 0;
    for (const Ring& ring : region.rings) {
      area += shoelace(ring);
      edges += ring.size();
      for (std::size_t k = 0; k < ring.size(); ++k) perimeter += glm::length(ring[(k + 1) % ring.size()] - ring[k]);
    }
    rep.own_covered_area += area;
    if (label < 0) {
      rep.background_area += area;
      ++rep.background_regions;
    } else {
      rep.face_area[label] += area;
      ++rep.face_regions[label];
      rep.face_perimeter[label] += perimeter;
      rep.face_edges[label] += edges;
    }

    std::vector<Triangle> triangles = triangulate(region);
    if (triangles.empty()) {
      ++rep.regions_without_triangles;
      continue;
    }
    auto test_point = [&](const ExactPoint& p) {
      const int found = ray.cast(p);
      if (found == label) return;
      Mismatch m;
      m.region = region.id;
      m.x = to_double(p.x);
      m.y = to_double(p.y);
      m.expected = label;
      m.found = found;
      m.boundary_distance = boundary_distance(region, {m.x, m.y});
      if (m.boundary_distance > options.near_boundary && rep.far.size() < 20) {
        std::ostringstream h;
        h.precision(12);
        for (const auto& hit : ray.hits(p)) h << " face " << hit.source << " at z " << hit.z << ";";
        m.hits = h.str();
      }
      (m.boundary_distance <= options.near_boundary ? rep.near : rep.far).push_back(m);
    };
    std::vector<std::size_t> order(triangles.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    if (options.max_centroids_per_region && order.size() > options.max_centroids_per_region) {
      auto tri_area = [&](std::size_t k) {
        const Triangle& t = triangles[k];
        return std::abs((t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x));
      };
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tri_area(a) > tri_area(b); });
      order.resize(options.max_centroids_per_region);
    }
    for (const std::size_t k : order) {
      const Triangle& t = triangles[k];
      test_point({(ET(t[0].x) + ET(t[1].x) + ET(t[2].x)) / 3, (ET(t[0].y) + ET(t[1].y) + ET(t[2].y)) / 3});
      ++rep.centroid_points;
    }
    std::mt19937_64 random(options.seed * 0x9E3779B97F4A7C15ULL + ri);
    for (int k = 0; k < options.random_per_region; ++k) {
      const Triangle& t = triangles[random() % triangles.size()];
      // Barycentric weights of at least 0.1 each.
      const ET w0(0.1 + 0.35 * uniform(random)), w1(0.1 + 0.35 * uniform(random));
      const ET w2 = ET(1) - w0 - w1;
      test_point({w0 * ET(t[0].x) + w1 * ET(t[1].x) + w2 * ET(t[2].x),
                  w0 * ET(t[0].y) + w1 * ET(t[1].y) + w2 * ET(t[2].y)});
      ++rep.random_points;
    }
  }
  rep.exact_fallbacks = ray.exact_fallbacks() - fallbacks_before;
  return rep;
}

std::size_t check_paths(const MapData& map, const Scene& scene, std::string* out) {
  std::size_t bad = 0;
  std::ostringstream s;
  auto fail = [&](const Region& r, const std::string& what) {
    if (bad++ < 5) s << "region " << r.id << ": " << what << "\n";
  };
  for (const Region& r : map.regions) {
    if (r.path.empty()) {
      if (r.color != scene.background) fail(r, "background region without the background colour");
      continue;
    }
    if (r.path.size() != 1) fail(r, "a direct map's path has " + std::to_string(r.path.size()) + " elements");
    const PathElement& e = r.path[0];
    if (e.event != PathEvent::eye) fail(r, "first event is not eye");
    const Object* owner = nullptr;
    for (const Object& o : scene.objects)
      if (e.face >= o.first_source && e.face < o.first_source + o.source_count) owner = &o;
    if (!owner) {
      fail(r, "face " + std::to_string(e.face) + " is no source face");
      continue;
    }
    if (e.object != owner->name) fail(r, "object " + e.object + " instead of " + owner->name);
    if (r.color != scene.materials[owner->material].color) fail(r, "not its material's colour");
    for (const int d : scene.dropped)
      if (d == e.face) fail(r, "a dropped polygon is visible");
  }
  if (out) *out = s.str();
  return bad;
}

std::map<int, double> sampled_areas(const ReferenceRayCast& ray, int width, int height, int cell) {
  std::map<int, double> area;
  const double a = double(cell) * cell;
  for (int j = 0; j * cell < height; ++j)
    for (int i = 0; i * cell < width; ++i) {
      // Cells are cell x cell (the last ones clipped by the screen: weight
      // by their actual size, centre of the clipped cell).
      const double x0 = i * cell, y0 = j * cell;
      const double x1 = std::min<double>(width, x0 + cell), y1 = std::min<double>(height, y0 + cell);
      const int found = ray.cast(ExactPoint{(ET(x0) + ET(x1)) / 2, (ET(y0) + ET(y1)) / 2});
      area[found] += (x1 - x0) * (y1 - y0);
    }
  (void)a;
  return area;
}

double sampled_area_bound(double perimeter, std::size_t edges, int cell) {
  return 1.5 * perimeter * cell + 3.0 * double(edges) * cell * cell;
}

namespace {

using PathKey = std::vector<std::tuple<int, int, bool>>;

PathKey path_key(const std::vector<PathElement>& path) {
  PathKey key;
  for (const PathElement& e : path) key.emplace_back(e.face, int(e.event), e.truncated);
  return key;
}

glm::dvec2 lowest(const Ring& ring) {
  glm::dvec2 best = ring[0];
  for (const glm::dvec2& p : ring)
    if (p.x < best.x || (p.x == best.x && p.y < best.y)) best = p;
  return best;
}

// Whether ring b is ring a up to rotation, vertices within tolerance.
bool same_ring(const Ring& a, const Ring& b, double tol) {
  if (a.size() != b.size()) return false;
  const std::size_t n = a.size();
  for (std::size_t shift = 0; shift < n; ++shift) {
    if (glm::length(a[0] - b[shift]) > tol) continue;
    bool all = true;
    for (std::size_t k = 0; k < n && all; ++k) all = glm::length(a[k] - b[(k + shift) % n]) <= tol;
    if (all) return true;
  }
  return false;
}

}  // namespace

std::string compare_maps(const MapData& a, const MapData& b, double tolerance) {
  std::ostringstream s;
  s.precision(17);
  if (a.width != b.width || a.height != b.height) return "different sizes";
  if (a.regions.size() != b.regions.size())
    return "region counts " + std::to_string(a.regions.size()) + " vs " + std::to_string(b.regions.size());
  auto sorted = [](const MapData& m) {
    std::vector<const Region*> r;
    for (const Region& g : m.regions) r.push_back(&g);
    std::stable_sort(r.begin(), r.end(), [](const Region* x, const Region* y) {
      const PathKey kx = path_key(x->path), ky = path_key(y->path);
      if (kx != ky) return kx < ky;
      const glm::dvec2 lx = lowest(x->rings[0]), ly = lowest(y->rings[0]);
      if (lx.x != ly.x) return lx.x < ly.x;
      return lx.y < ly.y;
    });
    return r;
  };
  const std::vector<const Region*> ra = sorted(a), rb = sorted(b);
  for (std::size_t k = 0; k < ra.size(); ++k) {
    const Region& x = *ra[k];
    const Region& y = *rb[k];
    if (path_key(x.path) != path_key(y.path)) {
      s << "sorted region " << k << ": paths differ (face " << label_of(x) << " vs " << label_of(y) << ")";
      return s.str();
    }
    if (x.rings.size() != y.rings.size()) {
      s << "region of face " << label_of(x) << " at (" << lowest(x.rings[0]).x << ", " << lowest(x.rings[0]).y
        << "): " << x.rings.size() << " vs " << y.rings.size() << " rings";
      return s.str();
    }
    std::vector<bool> used(y.rings.size(), false);
    for (std::size_t i = 0; i < x.rings.size(); ++i) {
      bool found = false;
      for (std::size_t j = (i == 0 ? 0 : 1); j < (i == 0 ? 1 : y.rings.size()) && !found; ++j)
        if (!used[j] && same_ring(x.rings[i], y.rings[j], tolerance)) used[j] = found = true;
      if (!found) {
        s << "region of face " << label_of(x) << " at (" << lowest(x.rings[0]).x << ", "
          << lowest(x.rings[0]).y << "): ring " << i << " (" << x.rings[i].size()
          << " vertices) has no match within " << tolerance << " px";
        return s.str();
      }
    }
  }
  return "";
}

}  // namespace faisceau::reference
