#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <system_error>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "gmap/point_key.h"
#include "gmap/polygon.h"
#include "gmap/scene_lcc.h"

namespace faisceau {
namespace {

constexpr std::uint32_t kNone = ~std::uint32_t(0);

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

SceneMap::SceneMap(Scene scene) : impl_(std::make_unique<Impl>()) {
  impl_->scene = std::move(scene);
  // The topology is found beside the caller's work on the scene (a view's
  // culling and painting read only the scene); without a thread, here.
  Impl* const m = impl_.get();
  try {
    m->worker = std::thread([m] {
      try {
        m->find_topology();
      } catch (...) {
        m->failure = std::current_exception();
      }
    });
  } catch (const std::system_error&) {
    m->find_topology();
  }
}

double SceneMap::topology_seconds() const {
  impl_->ready();
  return impl_->topology_seconds;
}

void SceneMap::Impl::ready() {
  if (worker.joinable()) worker.join();
  if (failure) std::rethrow_exception(std::exchange(failure, nullptr));
}

SceneMap::Impl::~Impl() {
  if (worker.joinable()) worker.join();
}

void SceneMap::Impl::find_topology() {
  const auto start = std::chrono::steady_clock::now();
  Impl& m = *this;
  const Scene& s = m.scene;
  m.welded.assign(s.corners.size(), 0);
  m.mate.assign(s.corners.size(), kNone);
  m.welded_points.reserve(s.points.size());  // at most one per point
  std::vector<std::uint32_t> point_weld(s.points.size(), kNone);  // per scene point: welded id
  std::vector<std::uint32_t> parent(s.faces.size());              // union-find of faces sewn together
  for (std::uint32_t f = 0; f < parent.size(); ++f) parent[f] = f;

  std::size_t first_face = 0;
  for (int object = 0; object < int(s.objects.size()); ++object) {
    // Faces of one object are consecutive in Scene::faces.
    std::size_t end_face = first_face;
    while (end_face < s.faces.size() && s.faces[end_face].object == object) ++end_face;
    std::size_t corners = 0;
    for (std::size_t f = first_face; f < end_face; ++f) corners += s.faces[f].corner_count;
    const auto first_id = std::uint32_t(m.welded_points.size());  // the object's welded ids follow

    // Welding by value, through the points' indices: corners sharing a
    // point (a mesh's vertex) look it up once, in an open-addressing table
    // of a power-of-two size, at most half full (no allocation per point).
    std::size_t slots = 2;
    while (slots < 2 * std::min(corners, s.points.size())) slots *= 2;
    std::vector<std::uint32_t> table(slots, kNone);
    auto welded_id = [&](std::uint32_t point) {
      std::uint32_t& id = point_weld[point];
      if (id != kNone) return id;
      const Vec3& p = s.points[point];
      std::size_t slot = PointKeyHash()(PointKey(p)) & (slots - 1);
      while (table[slot] != kNone && m.welded_points[table[slot]] != p) slot = (slot + 1) & (slots - 1);
      if (table[slot] == kNone) {
        table[slot] = std::uint32_t(m.welded_points.size());
        m.welded_points.push_back(p);
      }
      return id = table[slot];
    };
    // Each side of an edge: its welded endpoints' key, the corner it starts
    // at (edge k of a face runs from corner k to k+1) and its face, sorted
    // so that an edge's sides end up next to each other, in corner order.
    struct Side {
      std::uint64_t key;
      std::uint32_t corner, face;
    };
    std::vector<Side> sides;
    sides.reserve(corners);
    for (std::size_t f = first_face; f < end_face; ++f) {
      const Face& face = s.faces[f];
      for (std::uint32_t k = 0; k < face.corner_count; ++k)
        m.welded[face.first_corner + k] = welded_id(s.corners[face.first_corner + k]);
      for (std::uint32_t k = 0; k < face.corner_count; ++k)
        sides.push_back({edge_key(m.welded[face.first_corner + k],
                                  m.welded[face.first_corner + (k + 1) % face.corner_count]),
                         face.first_corner + k, std::uint32_t(f)});
    }
    // Sorted by key, ties in corner order (the order the sides were made
    // in): stable counting sorts by the key's high, then low welded id.
    {
      const std::size_t ids = m.welded_points.size() - first_id;
      std::vector<Side> sorted(sides.size());
      std::vector<std::uint32_t> start(ids + 1);
      for (const int shift : {0, 32}) {
        const auto digit = [&](const Side& e) { return std::uint32_t(e.key >> shift) - first_id; };
        std::fill(start.begin(), start.end(), 0);
        for (const Side& e : sides) ++start[digit(e) + 1];
        for (std::size_t i = 0; i < ids; ++i) start[i + 1] += start[i];
        for (const Side& e : sides) sorted[start[digit(e)]++] = e;
        sides.swap(sorted);
      }
    }
    // An edge used by exactly two faces is manifold: its sides are mates
    // (2-sewn when their volume is built), and their faces one volume.
    for (std::size_t i = 0, j = 0; i < sides.size(); i = j) {
      while (j < sides.size() && sides[j].key == sides[i].key) ++j;
      ++m.edges;
      if (j - i == 1) ++m.boundary_edges;
      if (j - i >= 3) ++m.non_manifold_edges;
      if (j - i != 2) continue;
      m.mate[sides[i].corner] = sides[i + 1].corner;
      m.mate[sides[i + 1].corner] = sides[i].corner;
      parent[find_root(parent, sides[i].face)] = find_root(parent, sides[i + 1].face);
    }
    first_face = end_face;
  }
  // Volumes (3-cells) numbered by their first face, their faces listed in
  // face order.
  m.volume_of.assign(s.faces.size(), kNone);
  std::vector<std::uint32_t> number(s.faces.size(), kNone);  // per root
  std::uint32_t volumes = 0;
  for (std::uint32_t f = 0; f < s.faces.size(); ++f) {
    std::uint32_t& v = number[find_root(parent, f)];
    if (v == kNone) v = volumes++;
    m.volume_of[f] = v;
  }
  m.volume_start.assign(volumes + 1, 0);
  for (const std::uint32_t v : m.volume_of) ++m.volume_start[v + 1];
  for (std::uint32_t v = 0; v < volumes; ++v) m.volume_start[v + 1] += m.volume_start[v];
  m.volume_faces.resize(s.faces.size());
  std::vector<std::uint32_t> fill(m.volume_start.begin(), m.volume_start.end() - 1);
  for (std::uint32_t f = 0; f < s.faces.size(); ++f) m.volume_faces[fill[m.volume_of[f]]++] = f;
  m.built.assign(volumes, 0);
  m.face_dart.assign(s.faces.size(), SceneDart());
  m.topology_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void SceneMap::Impl::build(std::uint32_t volume) {
  if (built[volume]) return;
  built[volume] = 1;
  if (corner_dart.empty()) corner_dart.assign(scene.corners.size(), SceneDart());
  const Scene& s = scene;
  const std::uint32_t* const begin = volume_faces.data() + volume_start[volume];
  const std::uint32_t* const end = volume_faces.data() + volume_start[volume + 1];
  for (const std::uint32_t* f = begin; f != end; ++f) {
    const Face& face = s.faces[*f];
    const std::uint32_t n = face.corner_count;
    SceneFaceInfo info;
    info.face = int(*f);
    info.source = face.source;
    info.material = face.material;
    info.normal = face.normal;
    info.offset = face.offset;
    // The face's darts are made here: their attribute is set with no orbit walk.
    const auto attribute = lcc.create_attribute<2>(info);
    // Dart at corner k (`at`) and its alpha0 at corner k+1 (`back`) on edge k.
    SceneDart first_at, back;
    for (std::uint32_t k = 0; k < n; ++k) {
      const SceneDart at = lcc.create_dart();
      lcc.info(at) = face.first_corner + k;
      lcc.set_dart_attribute<2>(at, attribute);
      if (k == 0) first_at = at;
      else lcc.basic_link_alpha<1>(back, at);
      back = lcc.create_dart();
      lcc.info(back) = face.first_corner + (k + 1) % n;
      lcc.set_dart_attribute<2>(back, attribute);
      lcc.basic_link_alpha<0>(at, back);
      corner_dart[face.first_corner + k] = at;
    }
    lcc.basic_link_alpha<1>(back, first_at);
    face_dart[*f] = first_at;
  }
  // 2-sew the manifold edges: a dart meets the dart at the same vertex.
  for (const std::uint32_t* f = begin; f != end; ++f) {
    const Face& face = s.faces[*f];
    for (std::uint32_t c = face.first_corner; c < face.first_corner + face.corner_count; ++c) {
      if (mate[c] == kNone || mate[c] < c) continue;
      const SceneDart a = corner_dart[c];
      SceneDart b = corner_dart[mate[c]];
      if (welded[lcc.info(a)] != welded[lcc.info(b)]) b = lcc.alpha<0>(b);
      lcc.basic_link_alpha<2>(a, b);
      lcc.basic_link_alpha<2>(lcc.alpha<0>(a), lcc.alpha<0>(b));
    }
  }
  // One attribute per 0-cell (a welded vertex may split into several 0-cells
  // at a non-manifold vertex: each gets its own attribute, same point),
  // spread over <alpha1, alpha2> around it (no dart is 3-sewn) by our own
  // walk, a dart's attribute marking it seen; one for the volume, set on
  // its darts, which are at hand.
  const auto volume_attribute = lcc.create_attribute<3>(SceneVolumeInfo{s.faces[*begin].object});
  std::vector<SceneDart> stack;
  for (const std::uint32_t* f = begin; f != end; ++f) {
    const Face& face = s.faces[*f];
    for (std::uint32_t c = face.first_corner; c < face.first_corner + face.corner_count; ++c)
      for (const SceneDart d : {corner_dart[c], lcc.alpha<0>(corner_dart[c])}) {
        lcc.set_dart_attribute<3>(d, volume_attribute);
        if (lcc.attribute<0>(d) != lcc.null_handle) continue;
        const Vec3& p = welded_points[welded[lcc.info(d)]];
        const auto vertex = lcc.create_vertex_attribute(SceneLcc::Point(p.x, p.y, p.z));
        lcc.set_dart_attribute<0>(d, vertex);
        stack.assign(1, d);
        while (!stack.empty()) {
          const SceneDart x = stack.back();
          stack.pop_back();
          for (const SceneDart y : {lcc.alpha<1>(x), lcc.alpha<2>(x)})
            if (lcc.attribute<0>(y) == lcc.null_handle) {
              lcc.set_dart_attribute<0>(y, vertex);
              stack.push_back(y);
            }
        }
      }
  }
}

void SceneMap::Impl::build_all() {
  for (std::uint32_t v = 0; v < built.size(); ++v) build(v);
}

SceneMap::~SceneMap() = default;
SceneMap::SceneMap(SceneMap&&) noexcept = default;
SceneMap& SceneMap::operator=(SceneMap&&) noexcept = default;

const Scene& SceneMap::scene() const { return impl_->scene; }

SceneMapStats SceneMap::stats() const {
  impl_->ready();
  impl_->build_all();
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
  impl_->ready();
  impl_->build_all();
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

std::size_t SceneMap::volume_count() const {
  impl_->ready();
  return impl_->built.size();
}

std::size_t SceneMap::volumes_built() const {
  impl_->ready();
  return std::size_t(std::count(impl_->built.begin(), impl_->built.end(), 1));
}

std::uint32_t SceneMap::vertex(int face, std::uint32_t k) const {
  impl_->ready();
  return impl_->welded[impl_->scene.faces[face].first_corner + k];
}

int SceneMap::neighbour(int face, std::uint32_t k) const {
  impl_->ready();
  impl_->build(impl_->volume_of[face]);
  const SceneLcc& lcc = impl_->lcc;
  // The dart at corner k on edge k (the face's k-th alpha<0, 1> from its
  // first): no walk round a face of many corners.
  const SceneLcc::Dart_const_handle d = impl_->corner_dart[impl_->scene.faces[std::size_t(face)].first_corner + k];
  if (lcc.is_free<2>(d)) return -1;
  return lcc.info<2>(lcc.alpha<2>(d)).face;
}

bool SceneMap::orientations_agree(int face, std::uint32_t k) const {
  impl_->ready();
  const std::uint32_t c = impl_->scene.faces[std::size_t(face)].first_corner + k;
  const std::uint32_t mate = impl_->mate[c];
  // The mate side starts at the other end of the edge when the faces run along it oppositely.
  return mate != kNone && impl_->welded[mate] != impl_->welded[c];
}

void SceneMap::Impl::find_solid(std::uint32_t volume) {
  if (solid.empty()) {
    solid.assign(volume_start.size() - 1, -1);
    box.assign(volume_start.size() - 1, {});
  }
  if (solid[volume] >= 0) return;
  const Scene& s = scene;
  Vec3 lo(INFINITY), hi(-INFINITY);
  bool closed = true;
  // Six times the signed volume, as a sum of fan tetrahedra from the
  // first corner, and the sum of the terms' magnitudes for its error bound.
  double six = 0, magnitude = 0;
  std::size_t terms = 0;
  const Vec3 origin = s.corner(s.faces[volume_faces[volume_start[volume]]], 0);
  for (std::uint32_t i = volume_start[volume]; i < volume_start[volume + 1]; ++i) {
    const Face& face = s.faces[volume_faces[i]];
    for (std::uint32_t k = 0; k < face.corner_count; ++k) {
      const std::uint32_t c = face.first_corner + k, next = face.first_corner + (k + 1) % face.corner_count;
      lo = glm::min(lo, s.points[s.corners[c]]);
      hi = glm::max(hi, s.points[s.corners[c]]);
      const std::uint32_t m = mate[c];
      if (m == kNone) {
        closed = false;
        continue;
      }
      // The mate runs the other way: from this side's end to its start.
      if (welded[m] != welded[next]) closed = false;
    }
    const Vec3 a = s.corner(face, 0) - origin;
    for (std::uint32_t k = 1; k + 1 < face.corner_count; ++k) {
      const Vec3 b = s.corner(face, k) - origin, c = s.corner(face, k + 1) - origin;
      const double d = glm::dot(a, glm::cross(b, c));
      six += d;
      ++terms;
      magnitude += std::fabs(a.x) * (std::fabs(b.y * c.z) + std::fabs(b.z * c.y)) +
                   std::fabs(a.y) * (std::fabs(b.z * c.x) + std::fabs(b.x * c.z)) +
                   std::fabs(a.z) * (std::fabs(b.x * c.y) + std::fabs(b.y * c.x));
    }
  }
  // Each term's rounding (differences, products) is a few ulps of its
  // magnitude, and summing n terms adds at most n ulps of the magnitudes:
  // (16 + n) ulps of them bound the error with room.
  const double bound = double(16 + terms) * 0x1p-53 * magnitude;
  solid[volume] = closed && six > bound;
  box[volume] = {lo, hi};
}

bool SceneMap::solid_around(int face, const Vec3& point) const {
  impl_->ready();
  const std::uint32_t v = impl_->volume_of[std::size_t(face)];
  impl_->find_solid(v);
  if (!impl_->solid[v]) return false;
  const auto& [lo, hi] = impl_->box[v];
  return point.x < lo.x || point.y < lo.y || point.z < lo.z || point.x > hi.x || point.y > hi.y || point.z > hi.z;
}

bool SceneMap::is_valid(std::vector<std::string>* problems) const {
  impl_->ready();
  impl_->build_all();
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
