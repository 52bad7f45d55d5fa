#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "gmap/point_key.h"
#include "gmap/polygon.h"
#include "gmap/scene_lcc.h"

namespace faisceau {
namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

}  // namespace

SceneMap::SceneMap(Scene scene) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = std::move(scene);
  const Scene& s = m.scene;
  SceneLcc& lcc = m.lcc;
  m.face_dart.assign(s.faces.size(), SceneDart());
  m.welded.assign(s.corners.size(), 0);
  constexpr std::uint32_t kUnwelded = ~std::uint32_t(0);
  std::vector<std::uint32_t> point_weld(s.points.size(), kUnwelded);  // per scene point: welded id

  std::size_t first_face = 0;
  for (int object = 0; object < int(s.objects.size()); ++object) {
    // Faces of one object are consecutive in Scene::faces.
    std::size_t end_face = first_face;
    while (end_face < s.faces.size() && s.faces[end_face].object == object) ++end_face;

    // Welding by value, through the points' indices: corners sharing a
    // point (a mesh's vertex) look it up once.
    std::unordered_map<PointKey, std::uint32_t, PointKeyHash> weld;
    std::size_t corners = 0;
    for (std::size_t f = first_face; f < end_face; ++f) corners += s.faces[f].corner_count;
    weld.reserve(std::min(corners, s.points.size()));
    auto welded_id = [&](std::uint32_t point) {
      std::uint32_t& id = point_weld[point];
      if (id == kUnwelded) {
        const Vec3& p = s.points[point];
        const auto [it, fresh] = weld.emplace(PointKey(p), std::uint32_t(m.welded_points.size()));
        if (fresh) m.welded_points.push_back(p);
        id = it->second;
      }
      return id;
    };
    // Each side of an edge: its welded endpoints' key and the dart at its
    // first corner in face order (alpha0 of it is at the next corner),
    // sorted by key so that an edge's sides end up next to each other.
    std::vector<std::pair<std::uint64_t, SceneDart>> uses;
    uses.reserve(corners);
    for (std::size_t f = first_face; f < end_face; ++f) {
      const Face& face = s.faces[f];
      const std::uint32_t n = face.corner_count;
      SceneFaceInfo info;
      info.face = int(f);
      info.source = face.source;
      info.material = s.objects[object].material;
      info.normal = face.normal;
      info.offset = face.offset;
      // The face's darts are made here: their attribute is set with no orbit walk.
      const auto attribute = lcc.create_attribute<2>(info);
      // Dart at corner k (`at`) and its alpha0 at corner k+1 (`back`) on edge k.
      SceneDart first_at, back;
      for (std::uint32_t k = 0; k < n; ++k) {
        const std::uint32_t c = face.first_corner + k;
        m.welded[c] = welded_id(s.corners[c]);
        const SceneDart at = lcc.create_dart();
        lcc.info(at) = c;
        lcc.set_dart_attribute<2>(at, attribute);
        if (k == 0) first_at = at;
        else lcc.basic_link_alpha<1>(back, at);
        back = lcc.create_dart();
        lcc.info(back) = face.first_corner + (k + 1) % n;
        lcc.set_dart_attribute<2>(back, attribute);
        lcc.basic_link_alpha<0>(at, back);
      }
      lcc.basic_link_alpha<1>(back, first_at);
      m.face_dart[f] = first_at;
      SceneDart at = first_at;
      for (std::uint32_t k = 0; k < n; ++k, at = lcc.alpha<0, 1>(at))
        uses.emplace_back(edge_key(m.welded[face.first_corner + k], m.welded[face.first_corner + (k + 1) % n]), at);
    }
    std::stable_sort(uses.begin(), uses.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    // 2-sew the manifold edges: dart meets the dart at the same vertex.
    for (std::size_t i = 0, j = 0; i < uses.size(); i = j) {
      while (j < uses.size() && uses[j].first == uses[i].first) ++j;
      ++m.edges;
      if (j - i == 1) ++m.boundary_edges;
      if (j - i >= 3) ++m.non_manifold_edges;
      if (j - i != 2) continue;
      SceneDart a = uses[i].second, b = uses[i + 1].second;
      if (m.welded[lcc.info(a)] != m.welded[lcc.info(b)]) b = lcc.alpha<0>(b);
      lcc.basic_link_alpha<2>(a, b);
      lcc.basic_link_alpha<2>(lcc.alpha<0>(a), lcc.alpha<0>(b));
    }
    first_face = end_face;
  }

  // One attribute per 0-cell (a welded vertex may split into several 0-cells
  // at a non-manifold vertex: each gets its own attribute, same point), and
  // per 3-cell. The orbits are walked here, a dart's attribute marking it
  // seen: <alpha1, alpha2> around a vertex (no dart is 3-sewn), <alpha0,
  // alpha1, alpha2> for a volume; CGAL's set_attribute would do the same
  // with marks and a queue per cell.
  std::vector<SceneDart> stack;
  auto spread = [&](SceneDart start, auto has, auto set, auto next) {
    set(start);
    stack.assign(1, start);
    while (!stack.empty()) {
      const SceneDart x = stack.back();
      stack.pop_back();
      next(x, [&](SceneDart y) {
        if (!has(y)) {
          set(y);
          stack.push_back(y);
        }
      });
    }
  };
  for (auto d = lcc.darts().begin(); d != lcc.darts().end(); ++d) {
    if (lcc.attribute<0>(d) == lcc.null_handle) {
      const Vec3& p = m.welded_points[m.welded[lcc.info(d)]];
      const auto vertex = lcc.create_vertex_attribute(SceneLcc::Point(p.x, p.y, p.z));
      spread(
          d, [&](SceneDart y) { return lcc.attribute<0>(y) != lcc.null_handle; },
          [&](SceneDart y) { lcc.set_dart_attribute<0>(y, vertex); },
          [&](SceneDart x, const auto& visit) {
            if (!lcc.is_free<1>(x)) visit(lcc.alpha<1>(x));
            if (!lcc.is_free<2>(x)) visit(lcc.alpha<2>(x));
          });
    }
    if (lcc.attribute<3>(d) == lcc.null_handle) {
      const int face = lcc.info_of_attribute<2>(lcc.attribute<2>(d)).face;
      const auto volume = lcc.create_attribute<3>(SceneVolumeInfo{s.faces[face].object});
      spread(
          d, [&](SceneDart y) { return lcc.attribute<3>(y) != lcc.null_handle; },
          [&](SceneDart y) { lcc.set_dart_attribute<3>(y, volume); },
          [&](SceneDart x, const auto& visit) {
            if (!lcc.is_free<0>(x)) visit(lcc.alpha<0>(x));
            if (!lcc.is_free<1>(x)) visit(lcc.alpha<1>(x));
            if (!lcc.is_free<2>(x)) visit(lcc.alpha<2>(x));
          });
    }
  }
}

SceneMap::~SceneMap() = default;
SceneMap::SceneMap(SceneMap&&) noexcept = default;
SceneMap& SceneMap::operator=(SceneMap&&) noexcept = default;

const Scene& SceneMap::scene() const { return impl_->scene; }

SceneMapStats SceneMap::stats() const {
  const Impl& m = *impl_;
  SceneMapStats st;
  st.darts = m.lcc.number_of_darts();
  const std::vector<unsigned int> cells = m.lcc.count_all_cells();
  for (int i = 0; i < 4; ++i) st.cells[i] = cells[i];
  st.edges = m.edges;
  st.boundary_edges = m.boundary_edges;
  st.non_manifold_edges = m.non_manifold_edges;
  // Boundary loops: from a 2-free dart, cross its edge (alpha0), then turn
  // around that vertex inside the surface (alpha1, alpha2, ...) to the next
  // 2-free dart. Each 2-free dart pair is one boundary edge.
  const auto mark = m.lcc.get_new_mark();
  for (auto d = m.lcc.darts().begin(); d != m.lcc.darts().end(); ++d) {
    if (!m.lcc.is_free<2>(d) || m.lcc.is_marked(d, mark)) continue;
    ++st.boundary_loops;
    SceneLcc::Dart_const_handle c = d;
    while (!m.lcc.is_marked(c, mark)) {
      m.lcc.mark(c, mark);
      c = m.lcc.alpha<0>(c);
      m.lcc.mark(c, mark);
      c = m.lcc.alpha<1>(c);
      while (!m.lcc.is_free<2>(c)) c = m.lcc.alpha<2, 1>(c);
    }
  }
  m.lcc.free_mark(mark);
  return st;
}

std::vector<SceneVolume> SceneMap::volumes() const {
  const SceneLcc& lcc = impl_->lcc;
  std::vector<SceneVolume> out;
  const auto cells = lcc.one_dart_per_cell<3>();  // one range: its end() is not free
  for (auto v = cells.begin(), end = cells.end(); v != end; ++v) {
    SceneVolume vol;
    vol.object = lcc.info<3>(v).object;
    // Cells of the volume, each counted once through a mark per dimension.
    for (int i = 0; i < 3; ++i) {
      const auto mark = lcc.get_new_mark();
      std::size_t count = 0, boundary = 0;
      const auto darts = lcc.darts_of_cell<3>(v);
      for (auto d = darts.begin(), d_end = darts.end(); d != d_end; ++d) {
        if (lcc.is_marked(d, mark)) continue;
        ++count;
        if (i == 1 && lcc.is_free<2>(d)) ++boundary;
        if (i == 0) lcc.mark_cell<0, 2>(d, mark);       // vertex inside the volume
        if (i == 1) lcc.mark_cell<1, 2>(d, mark);
        if (i == 2) lcc.mark_cell<2, 2>(d, mark);
      }
      (i == 0 ? vol.vertices : i == 1 ? vol.edges : vol.faces) = count;
      if (i == 1) vol.boundary_edges = boundary;
      lcc.unmark_all(mark);
      lcc.free_mark(mark);
    }
    out.push_back(vol);
  }
  return out;
}

std::uint32_t SceneMap::vertex(int face, std::uint32_t k) const {
  return impl_->welded[impl_->scene.faces[face].first_corner + k];
}

int SceneMap::neighbour(int face, std::uint32_t k) const {
  const SceneLcc& lcc = impl_->lcc;
  SceneLcc::Dart_const_handle d = impl_->face_dart[face];
  for (std::uint32_t i = 0; i < k; ++i) d = lcc.alpha<0, 1>(d);
  if (lcc.is_free<2>(d)) return -1;
  return lcc.info<2>(lcc.alpha<2>(d)).face;
}

bool SceneMap::is_valid(std::vector<std::string>* problems) const {
  const Impl& m = *impl_;
  const SceneLcc& lcc = m.lcc;
  bool ok = true;
  auto fail = [&](const std::string& what) {
    ok = false;
    if (problems) problems->push_back(what);
  };
  if (!lcc.is_valid()) fail("CGAL is_valid() is false");
  std::size_t faces_seen = 0;
  for (auto d = lcc.darts().begin(); d != lcc.darts().end(); ++d) {
    if (lcc.attribute<0>(d) == lcc.null_handle || lcc.attribute<2>(d) == lcc.null_handle ||
        lcc.attribute<3>(d) == lcc.null_handle) {
      fail("a dart lacks a vertex, face or volume attribute");
      break;
    }
    if (lcc.is_free<0>(d) || lcc.is_free<1>(d)) {
      fail("a face is not a closed ring");
      break;
    }
    if (!lcc.is_free<3>(d)) {
      fail("a dart is 3-sewn: distinct input polygons must stay unsewn");
      break;
    }
    if (!lcc.is_free<2>(d) && m.welded[lcc.info(d)] != m.welded[lcc.info(lcc.alpha<2>(d))]) {
      fail("2-sewn darts are at different vertices");
      break;
    }
    const Vec3& p = m.welded_points[m.welded[lcc.info(d)]];
    const auto& q = lcc.point(d);
    if (q.x() != p.x || q.y() != p.y || q.z() != p.z) {
      fail("a dart's point is not its scene vertex");
      break;
    }
  }
  const auto cells = lcc.one_dart_per_cell<2>();  // one range: its end() is not free
  for (auto f = cells.begin(), end = cells.end(); f != end; ++f) {
    ++faces_seen;
    const SceneFaceInfo& info = lcc.info<2>(f);
    const Face& face = m.scene.faces[info.face];
    if (lcc.darts_of_cell<2>(f).size() != 2 * face.corner_count) {
      fail("face " + std::to_string(info.face) + " has the wrong number of darts");
      continue;
    }
    // The face is planar by the contract's rule, on the plane its attribute gives.
    std::vector<Vec3> corners;
    for (std::uint32_t k = 0; k < face.corner_count; ++k) corners.push_back(m.scene.corner(face, k));
    const PolygonShape shape = classify_polygon(corners);
    if (shape.kind != PolygonKind::planar || shape.normal != info.normal)
      fail("face " + std::to_string(info.face) + " is not planar on its plane");
  }
  if (faces_seen != m.scene.faces.size()) fail("the map does not have one 2-cell per scene face");
  return ok;
}

}  // namespace faisceau
