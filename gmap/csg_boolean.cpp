// The exact boolean of a CSG tree (csg_boolean.h). Kernels: the booleans
// run in Epeck, because corefinement constructs the points where triangles
// cross and every later predicate must be decided on those points exactly
// (with rounded points the corefinement can fail or leave cracks); checks
// on double input (a polyhedron file, the rounded result) need only exact
// predicates, Epick's.
#include "gmap/csg_boolean.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <tuple>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include "gmap/polygon.h"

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
    if (node.op == CsgOp::intersect) result.clear();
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
                                     " crosses itself (a polyhedron, or a tessellation flattened by the transform)");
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
  std::array<std::uint32_t, 3> vertices;  // in the result mesh
};

// How many pairs of the rounded surface's triangles cross (or are
// degenerate): the same connectivity as the exact result, double points.
std::size_t crossings_after_rounding(const ExactMesh& exact, const std::vector<glm::dvec3>& rounded) {
  DoubleMesh mesh;
  for (const auto& p : rounded) mesh.add_vertex({p.x, p.y, p.z});
  for (const FaceIndex f : exact.faces()) {
    std::array<DoubleMesh::Vertex_index, 3> v;
    int k = 0;
    for (const auto u : CGAL::vertices_around_face(exact.halfedge(f), exact)) v[std::size_t(k++)] = u;
    mesh.add_face(v[0], v[1], v[2]);
  }
  std::vector<std::pair<DoubleMesh::Face_index, DoubleMesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  return pairs.size();
}

}  // namespace

MeshData csg_boundary(const CsgSolid& solid, const WarningSink& warn) {
  ExactMesh exact = evaluate(solid, 0);
  exact.collect_garbage();  // vertex and face indices 0..n-1
  std::vector<glm::dvec3> rounded;
  rounded.reserve(exact.number_of_vertices());
  for (const auto v : exact.vertices()) {
    const auto& p = exact.point(v);
    rounded.emplace_back(nearest_double(p.x()), nearest_double(p.y()), nearest_double(p.z()));
  }
  const auto origin = origins(exact);
  std::vector<RoundedFace> faces;
  faces.reserve(exact.number_of_faces());
  for (const FaceIndex f : exact.faces()) {
    RoundedFace face{origin[f], {}, {}};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(exact.halfedge(f), exact)) {
      face.vertices[std::size_t(k)] = std::uint32_t(v);
      face.corners[std::size_t(k++)] = rounded[std::size_t(v)];
    }
    const int least = less_point(face.corners[1], face.corners[0])
                          ? (less_point(face.corners[2], face.corners[1]) ? 2 : 1)
                          : (less_point(face.corners[2], face.corners[0]) ? 2 : 0);
    std::rotate(face.corners.begin(), face.corners.begin() + least, face.corners.end());
    std::rotate(face.vertices.begin(), face.vertices.begin() + least, face.vertices.end());
    faces.push_back(face);
  }
  std::sort(faces.begin(), faces.end(), [](const RoundedFace& a, const RoundedFace& b) {
    if (a.origin.leaf != b.origin.leaf) return a.origin.leaf < b.origin.leaf;
    if (a.origin.facet != b.origin.facet) return a.origin.facet < b.origin.facet;
    for (int k = 0; k < 3; ++k)
      if (a.corners[k] != b.corners[k]) return less_point(a.corners[k], b.corners[k]);
    return false;
  });
  // Vertices numbered in the order the sorted faces first use them.
  MeshData out;
  std::vector<std::uint32_t> number(rounded.size(), ~0u);
  std::vector<std::uint32_t> corners(3);
  for (const RoundedFace& face : faces) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& n = number[face.vertices[std::size_t(k)]];
      if (n == ~0u) {
        n = std::uint32_t(out.vertices.size());
        out.vertices.push_back(face.corners[std::size_t(k)]);
      }
      corners[std::size_t(k)] = n;
    }
    out.add_face(corners);
  }
  const std::size_t crossings = crossings_after_rounding(exact, rounded);
  if (crossings > 0 && warn)
    warn(solid.tree.nodes[0].where, std::to_string(crossings) +
                                        " pairs of triangles of the result cross or are degenerate once rounded to "
                                        "doubles (the exact map stays valid; the surface may cross itself by an ulp)");
  return out;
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
