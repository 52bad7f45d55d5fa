// The exact boolean of a CSG tree (csg_boolean.h). Kernels: the booleans
// run in Epeck, because corefinement constructs the points where triangles
// cross and every later predicate must be decided on those points exactly
// (with rounded points the corefinement can fail or leave cracks); checks
// on double input (a polyhedron file, the rounded result) need only exact
// predicates, Epick's.
#include "gmap/csg_boolean.h"

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <map>
#include <optional>
#include <tuple>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/copy_face_graph.h>

#include "gmap/polygon.h"
#include "gmap/time_limited.h"

namespace faisceau {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using ExactMesh = CGAL::Surface_mesh<CGAL::Epeck::Point_3>;
using DoubleMesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;
using FaceIndex = ExactMesh::Face_index;

// Where a face of a boolean's result lies: in triangle `facet` of leaf
// `leaf`'s tessellation. Carried through the corefinement by OriginVisitor.
struct Origin {
  int leaf = 0, facet = 0;
};
constexpr const char* kOriginMap = "f:faisceau_origin";

ExactMesh::Property_map<FaceIndex, Origin> origins(const ExactMesh& mesh) {
  return mesh.property_map<FaceIndex, Origin>(kOriginMap).first;
}

// Corefinement's visitor: a face split into subfaces, or copied into the
// output, hands its origin on.
struct OriginVisitor : PMP::Corefinement::Default_visitor<ExactMesh> {
  Origin splitting;
  void before_subface_creations(FaceIndex f, ExactMesh& mesh) { splitting = origins(mesh)[f]; }
  void after_subface_created(FaceIndex f, ExactMesh& mesh) { origins(mesh)[f] = splitting; }
  void after_face_copy(FaceIndex from, const ExactMesh& source, FaceIndex to, ExactMesh& target) {
    origins(target)[to] = origins(source)[from];
  }
};

// A leaf's tessellation placed by the object's transform, in exact
// coordinates (the placed doubles), turned outwards.
ExactMesh leaf_mesh(const CsgSolid& solid, const CsgNode& leaf) {
  const SolidMesh tessellation = tessellate_leaf(solid.tree, leaf, solid.segments);
  ExactMesh mesh;
  std::vector<ExactMesh::Vertex_index> vertex;
  vertex.reserve(tessellation.vertices.size());
  for (const auto& p : tessellation.vertices) {
    const glm::dvec3 q = solid.transform(p);
    vertex.push_back(mesh.add_vertex({q.x, q.y, q.z}));
  }
  auto origin = mesh.add_property_map<FaceIndex, Origin>(kOriginMap).first;
  const bool mirrored = solid.transform.mirrors();
  for (std::size_t i = 0; i < tessellation.triangles.size(); ++i) {
    const auto& t = tessellation.triangles[i];
    const FaceIndex f = mirrored ? mesh.add_face(vertex[t[0]], vertex[t[2]], vertex[t[1]])
                                 : mesh.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]);
    if (f == ExactMesh::null_face()) throw InputError(leaf.where, "its tessellation is not a manifold mesh");
    origin[f] = {leaf.leaf, int(i)};
  }
  return mesh;
}

const char* op_name(CsgOp op) {
  return op == CsgOp::unite ? "union" : op == CsgOp::intersect ? "intersection" : "difference";
}

// result = result (op) operand, in place.
void combine(ExactMesh& result, ExactMesh& operand, const CsgNode& node) {
  if (operand.number_of_faces() == 0) {  // X u 0 = X \ 0 = X, X n 0 = 0
    if (node.op == CsgOp::intersect) result.clear_without_removing_property_maps();
    return;
  }
  if (result.number_of_faces() == 0) {  // 0 n X = 0 \ X = 0
    if (node.op == CsgOp::unite) std::swap(result, operand);
    return;
  }
  OriginVisitor visitor;
  const auto np = CGAL::parameters::visitor(visitor).throw_on_self_intersection(true);
  bool manifold = false;
  try {
    switch (node.op) {
      case CsgOp::unite: manifold = PMP::corefine_and_compute_union(result, operand, result, np); break;
      case CsgOp::intersect: manifold = PMP::corefine_and_compute_intersection(result, operand, result, np); break;
      case CsgOp::subtract: manifold = PMP::corefine_and_compute_difference(result, operand, result, np); break;
    }
  } catch (const PMP::Corefinement::Self_intersection_exception&) {
    throw InputError(node.where, std::string("an operand of the ") + op_name(node.op) +
                                     " crosses or touches itself (a polyhedron, or an operation's result whose "
                                     "parts touch)");
  }
  if (!manifold)
    throw InputError(node.where, std::string("the ") + op_name(node.op) +
                                     " is not a manifold surface: its operands touch along an edge or at a point "
                                     "(move them apart or let them overlap)");
  result.collect_garbage();
}

ExactMesh evaluate(const CsgSolid& solid, int index) {
  const CsgNode& node = solid.tree.nodes[std::size_t(index)];
  if (node.is_leaf()) return leaf_mesh(solid, node);
  ExactMesh result = evaluate(solid, node.children[0]);
  for (std::size_t k = 1; k < node.children.size(); ++k) {
    ExactMesh operand = evaluate(solid, node.children[k]);
    combine(result, operand, node);
  }
  return result;
}

// The double nearest to x (ties to even).
double nearest_double(const CGAL::Epeck::FT& x) {
  std::pair<double, double> i = CGAL::to_interval(x);
  if (i.first == i.second) return i.first;
  CGAL::exact(x);  // its interval is now the two doubles around it, or one
  i = CGAL::to_interval(x);
  if (i.first == i.second) return i.first;
  const CGAL::Comparison_result c = CGAL::compare(2 * x, CGAL::Epeck::FT(i.first) + CGAL::Epeck::FT(i.second));
  if (c != CGAL::EQUAL) return c == CGAL::SMALLER ? i.first : i.second;
  std::uint64_t bits;
  std::memcpy(&bits, &i.first, sizeof bits);
  return bits & 1 ? i.second : i.first;
}

bool less_point(const glm::dvec3& a, const glm::dvec3& b) {
  return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
}

// A face of the result with its rounded corners, least corner first.
struct RoundedFace {
  Origin origin;
  std::array<glm::dvec3, 3> corners;
};

// What mend_rounding left: slivers thinner than the contract's degeneracy
// bound (left out: cracks that narrow), points where the surface touches
// itself (two of its vertices on one double point, welded into one: the
// exact solid touching itself there, or rounding), and pairs of triangles
// crossing or overlapping (CGAL's test, exact predicates on the doubles).
struct RoundingDamage {
  std::size_t slivers = 0, touches = 0, crossings = 0;
};

// A rounded triangle the contract would drop (docs/scene-format.md): a
// repeated corner, or an area below 1e-12 of its box diagonal squared.
bool degenerate(const std::array<glm::dvec3, 3>& c) {
  return c[0] == c[1] || c[1] == c[2] || c[2] == c[0] ||
         classify_polygon({c[0], c[1], c[2]}).kind == PolygonKind::degenerate;
}

using DoubleFace = DoubleMesh::Face_index;
using DoubleHalfedge = DoubleMesh::Halfedge_index;

std::array<glm::dvec3, 3> corners_of(const DoubleMesh& m, DoubleFace f) {
  std::array<glm::dvec3, 3> c;
  int k = 0;
  for (const auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
    const auto& p = m.point(v);
    c[std::size_t(k++)] = {p.x(), p.y(), p.z()};
  }
  return c;
}

// Mends what rounding did to the surface, keeping it closed and manifold
// (collapses only where the link condition holds, flips only where the new
// edge is new). First, edges at most 8 ulps long (of their ends' largest
// coordinate: rounding cannot tell their ends apart) are collapsed,
// shortest first, so clusters of nearly coincident vertices become one.
// Then a triangle still degenerate by the contract's rule is a needle (an
// edge at most 2^-32 of its longest), whose short edge is collapsed, or a
// cap (a corner on its longest edge, which it projects inside), whose
// longest edge is flipped (its neighbour across is then split at that
// corner). A bounded number of steps.
void mend_rounding(DoubleMesh& m, DoubleMesh::Property_map<DoubleFace, Origin> origin) {
  const auto length_of = [&](DoubleHalfedge h) {
    return std::sqrt(CGAL::to_double(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h)))));
  };
  std::vector<std::pair<double, DoubleMesh::Edge_index>> short_edges;
  for (const auto e : m.edges()) {
    double largest = 0;
    for (const auto& p : {m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1))})
      largest = std::max({largest, std::fabs(p.x()), std::fabs(p.y()), std::fabs(p.z())});
    const double length = length_of(m.halfedge(e));
    if (length <= 8 * 0x1p-52 * largest) short_edges.emplace_back(length, e);
  }
  std::sort(short_edges.begin(), short_edges.end());
  for (bool collapsed = true; collapsed;) {
    collapsed = false;
    for (const auto& [length, e] : short_edges)
      if (!m.is_removed(e) && CGAL::Euler::does_satisfy_link_condition(e, m)) {
        CGAL::Euler::collapse_edge(e, m);
        collapsed = true;
      }
  }
  std::vector<DoubleFace> queue(m.faces().begin(), m.faces().end());
  for (std::size_t steps = 8 * queue.size() + 16; !queue.empty() && steps > 0; --steps) {
    const DoubleFace f = queue.back();
    queue.pop_back();
    if (m.is_removed(f) || !degenerate(corners_of(m, f))) continue;
    std::array<DoubleHalfedge, 3> h{m.halfedge(f), m.next(m.halfedge(f)), m.prev(m.halfedge(f))};
    const std::array<double, 3> length{length_of(h[0]), length_of(h[1]), length_of(h[2])};
    const auto shortest = std::size_t(std::min_element(length.begin(), length.end()) - length.begin());
    const auto longest = std::size_t(std::max_element(length.begin(), length.end()) - length.begin());
    if (length[shortest] <= 0x1p-32 * length[longest]) {
      const auto e = m.edge(h[shortest]);
      if (!CGAL::Euler::does_satisfy_link_condition(e, m)) continue;
      const auto v = CGAL::Euler::collapse_edge(e, m);
      for (const DoubleFace g : CGAL::faces_around_target(m.halfedge(v), m))
        if (g != DoubleMesh::null_face()) queue.push_back(g);
    } else {
      const DoubleHalfedge across = m.opposite(h[longest]);
      const auto apex = m.target(m.next(h[longest])), far = m.target(m.next(across));
      if (m.is_border(across) || apex == far || CGAL::halfedge(apex, far, m).second) continue;
      const Origin kept = origin[m.face(across)];  // the two new triangles cover the neighbour
      CGAL::Euler::flip_edge(h[longest], m);
      origin[m.face(h[longest])] = origin[m.face(across)] = kept;
      queue.push_back(m.face(h[longest]));
      queue.push_back(m.face(across));
    }
  }
}


// The boundary (csg_boundary), computed where it runs: in the child process.
MeshData compute_boundary(const CsgSolid& solid, const WarningSink& warn) {
  ExactMesh exact = evaluate(solid, 0);
  exact.collect_garbage();  // vertex indices 0..n-1
  std::vector<glm::dvec3> rounded;
  rounded.reserve(exact.number_of_vertices());
  for (const auto v : exact.vertices()) {
    const auto& p = exact.point(v);
    rounded.emplace_back(nearest_double(p.x()), nearest_double(p.y()), nearest_double(p.z()));
  }
  // The same surface in doubles (its very halfedges: a vertex where the
  // exact surface touches itself stays two), mended where rounding broke it.
  DoubleMesh mesh;
  std::vector<std::pair<ExactMesh::Vertex_index, DoubleMesh::Vertex_index>> vertices;
  std::vector<std::pair<FaceIndex, DoubleFace>> faces_copied;
  CGAL::copy_face_graph(exact, mesh,
                        CGAL::parameters::vertex_to_vertex_output_iterator(std::back_inserter(vertices))
                            .face_to_face_output_iterator(std::back_inserter(faces_copied)));
  for (const auto& [u, v] : vertices) {
    const glm::dvec3& p = rounded[std::size_t(u)];
    mesh.point(v) = {p.x, p.y, p.z};
  }
  auto origin = mesh.add_property_map<DoubleFace, Origin>("f:origin").first;
  const auto exact_origin = origins(exact);
  for (const auto& [f, g] : faces_copied) origin[g] = exact_origin[f];
  mend_rounding(mesh, origin);
  RoundingDamage damage;
  std::vector<RoundedFace> faces;
  std::vector<DoubleFace> kept;
  faces.reserve(mesh.number_of_faces());
  for (const DoubleFace f : mesh.faces()) {
    RoundedFace face{origin[f], corners_of(mesh, f)};
    if (degenerate(face.corners)) {
      ++damage.slivers;
      continue;
    }
    kept.push_back(f);
    const auto& c = face.corners;
    const int least = less_point(c[1], c[0]) ? (less_point(c[2], c[1]) ? 2 : 1) : (less_point(c[2], c[0]) ? 2 : 0);
    std::rotate(face.corners.begin(), face.corners.begin() + least, face.corners.end());
    faces.push_back(face);
  }
  std::sort(faces.begin(), faces.end(), [](const RoundedFace& a, const RoundedFace& b) {
    if (a.origin.leaf != b.origin.leaf) return a.origin.leaf < b.origin.leaf;
    if (a.origin.facet != b.origin.facet) return a.origin.facet < b.origin.facet;
    for (int k = 0; k < 3; ++k)
      if (a.corners[k] != b.corners[k]) return less_point(a.corners[k], b.corners[k]);
    return false;
  });
  // Vertices welded by their rounded value (as the 3-G-map welds them),
  // numbered in the order the sorted faces first use them.
  MeshData out;
  std::map<std::tuple<double, double, double>, std::uint32_t> number;
  std::vector<std::uint32_t> corners(3);
  for (const RoundedFace& face : faces) {
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3& p = face.corners[std::size_t(k)];
      const auto [it, added] = number.emplace(std::make_tuple(p.x, p.y, p.z), std::uint32_t(out.vertices.size()));
      if (added) out.vertices.push_back(p);
      corners[std::size_t(k)] = it->second;
    }
    out.add_face(corners);
  }
  std::vector<bool> used(mesh.num_vertices(), false);  // indexed by vertex, removed ones included
  for (const DoubleFace f : kept)
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) used[std::size_t(v)] = true;
  damage.touches = std::size_t(std::count(used.begin(), used.end(), true)) - out.vertices.size();
  std::vector<std::pair<DoubleFace, DoubleFace>> pairs;
  PMP::self_intersections(kept, mesh, std::back_inserter(pairs));
  damage.crossings = pairs.size();
  if ((damage.slivers > 0 || damage.touches > 0 || damage.crossings > 0) && warn)
    warn(solid.tree.nodes[0].where,
         "the solid's surface, rounded to doubles, touches itself at " + std::to_string(damage.touches) +
             " points and has " + std::to_string(damage.crossings) +
             " pairs of triangles crossing or overlapping (parts of the solid in contact, or an ulp of "
             "rounding), and " + std::to_string(damage.slivers) +
             " slivers thinner than 1e-12 of their size left out; the exact map stays valid");
  return out;
}

// The triangles of the leaves' tessellations: what the booleans' time is
// bounded by.
std::size_t leaf_triangles(const CsgSolid& solid) {
  std::size_t n = 0;
  const std::size_t segments = std::size_t(solid.segments), bands = std::max<std::size_t>(2, segments / 2);
  for (const CsgNode& node : solid.tree.nodes) {
    if (!node.is_leaf()) continue;
    switch (node.shape) {
      case CsgShape::sphere: n += 2 * segments * (bands - 1); break;
      case CsgShape::cylinder: n += 4 * segments; break;
      case CsgShape::cone: n += 2 * segments; break;
      case CsgShape::box: n += 12; break;
      case CsgShape::polyhedron: n += solid.tree.polyhedra[std::size_t(node.polyhedron)].triangles.size(); break;
    }
  }
  return n;
}

// A mesh and warnings as bytes, from the child process to its parent.
template <class T>
void put(std::string& out, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
template <class T>
std::vector<T> take(const std::string& in, std::size_t& at) {
  std::uint64_t n = 0;
  std::memcpy(&n, in.data() + at, sizeof n);
  at += sizeof n;
  std::vector<T> v(static_cast<std::size_t>(n));
  std::memcpy(v.data(), in.data() + at, v.size() * sizeof(T));
  at += v.size() * sizeof(T);
  return v;
}

}  // namespace

MeshData csg_boundary(const CsgSolid& solid, const WarningSink& warn, double seconds) {
  if (!(seconds > 0)) seconds = 30 + 1e-3 * double(leaf_triangles(solid));
  const std::optional<std::string> bytes = run_time_limited(
      [&] {
        std::string out;
        std::vector<std::string> warnings;  // where, what, where, what...
        const MeshData mesh = compute_boundary(solid, [&](const std::string& where, const std::string& what) {
          warnings.push_back(where);
          warnings.push_back(what);
        });
        put(out, mesh.vertices);
        put(out, mesh.face_offsets);
        put(out, mesh.corners);
        for (const std::string& w : warnings) put(out, std::vector<char>(w.begin(), w.end()));
        return out;
      },
      seconds);
  if (!bytes) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.0f", seconds);
    throw InputError(solid.tree.nodes[0].where,
                     std::string("the booleans did not finish in ") + limit +
                         " s (CGAL's corefinement loops on operands touching exactly, say a hole tangent to a side: "
                         "move them apart or let them overlap)");
  }
  MeshData mesh;
  std::size_t at = 0;
  mesh.vertices = take<glm::dvec3>(*bytes, at);
  mesh.face_offsets = take<std::uint32_t>(*bytes, at);
  mesh.corners = take<std::uint32_t>(*bytes, at);
  while (at < bytes->size()) {
    const std::vector<char> where = take<char>(*bytes, at), what = take<char>(*bytes, at);
    if (warn) warn(std::string(where.begin(), where.end()), std::string(what.begin(), what.end()));
  }
  return mesh;
}

SolidMesh closed_polyhedron(const MeshData& mesh, const std::string& where) {
  // Faces triangulated in their Newell plane, vertices welded by value.
  std::vector<CGAL::Epick::Point_3> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  std::map<std::tuple<double, double, double>, std::size_t> welded;
  std::vector<glm::dvec3> corners;
  std::vector<std::size_t> ids;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    corners.clear();
    ids.clear();
    for (std::uint32_t k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k) {
      const glm::dvec3& p = mesh.vertices[mesh.corners[k]];
      const auto [it, added] = welded.emplace(std::make_tuple(p.x, p.y, p.z), points.size());
      if (added) points.emplace_back(p.x, p.y, p.z);
      corners.push_back(p);
      ids.push_back(it->second);
    }
    if (corners.size() < 3) continue;
    for (const auto& t : triangulate_polygon(corners, newell_vector(corners)))
      triangles.push_back({ids[std::size_t(t[0])], ids[std::size_t(t[1])], ids[std::size_t(t[2])]});
  }
  if (triangles.empty()) throw InputError(where, "the polyhedron's mesh has no faces of any area");
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles) && !PMP::orient_polygon_soup(points, triangles))
    throw InputError(where, "the polyhedron's mesh is not a manifold surface (an edge with more than two faces)");
  DoubleMesh solid;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, solid);
  std::size_t border = 0;
  for (const auto h : solid.halfedges())
    if (solid.is_border(h)) ++border;
  if (border > 0)
    throw InputError(where, "the polyhedron's mesh is not closed (" + std::to_string(border) +
                                " edges with one face): it must bound a volume");
  if (PMP::does_self_intersect(solid)) throw InputError(where, "the polyhedron's mesh crosses itself");
  PMP::orient_to_bound_a_volume(solid);
  SolidMesh out;
  for (const auto v : solid.vertices()) {
    const auto& p = solid.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (const auto f : solid.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(solid.halfedge(f), solid)) t[std::size_t(k++)] = std::uint32_t(v);
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace faisceau
