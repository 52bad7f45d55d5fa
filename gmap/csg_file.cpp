#include "gmap/csg_file.h"

#include <cmath>
#include <filesystem>

#include "gmap/csg_boolean.h"
#include "gmap/scene.h"

namespace faisceau {
namespace {

namespace fs = std::filesystem;

const char* const kShapes[] = {"sphere", "cylinder", "cone", "box", "polyhedron"};

glm::dvec3 point(const JsonNode& node) {
  const glm::dvec3 v = node.vec3();
  for (int k = 0; k < 3; ++k)
    if (!(std::fabs(v[k]) <= kMaxCoordinate)) node.at(std::size_t(k)).fail("beyond the coordinate limit of 1e150");
  return v;
}

double radius(const JsonNode& node) {
  const double r = node.number();
  if (!(r > 0)) node.fail("must be positive");
  if (!(r <= kMaxCoordinate)) node.fail("beyond the coordinate limit of 1e150");
  return r;
}

class TreeReader {
 public:
  TreeReader(CsgTree& tree, const std::string& base_dir, const WarningSink& warn)
      : tree_(tree), base_dir_(base_dir), warn_(warn) {}

  // Reads `node` and its operands into tree_.nodes; returns its index.
  int read(const JsonNode& node, int depth) {
    node.expect_object();
    const int index = int(tree_.nodes.size());
    tree_.nodes.emplace_back();
    tree_.nodes.back().where = node.where();
    if (node.has("op") || node.has("of")) {
      read_operation(node, index, depth + 1);
    } else {
      CsgNode leaf = read_leaf(node);
      leaf.where = node.where();
      tree_.nodes[std::size_t(index)] = std::move(leaf);
    }
    return index;
  }

 private:
  void read_operation(const JsonNode& node, int index, int depth) {
    node.warn_unknown({"op", "of"}, warn_);
    if (depth > kCsgMaxDepth)
      node.fail("CSG operations nested deeper than " + std::to_string(kCsgMaxDepth));
    const std::string op = node["op"].string();
    if (op != "union" && op != "intersection" && op != "difference")
      node["op"].fail("unknown operation \"" + printable(op) + "\": expected \"union\", \"intersection\" or \"difference\"");
    tree_.nodes[std::size_t(index)].op = op == "union" ? CsgOp::unite : op == "intersection" ? CsgOp::intersect
                                                                                           : CsgOp::subtract;
    const JsonNode of = node["of"];
    of.expect_array();
    if (of.size() == 0) of.fail("an operation needs at least one operand");
    for (std::size_t k = 0; k < of.size(); ++k) {
      const int child = read(of.at(k), depth);
      tree_.nodes[std::size_t(index)].children.push_back(child);
    }
  }

  CsgNode read_leaf(const JsonNode& node) {
    const char* shape = nullptr;
    for (const char* s : kShapes)
      if (node.has(s)) {
        if (shape) node.fail(std::string("a leaf holds one primitive, not both \"") + shape + "\" and \"" + s + "\"");
        shape = s;
      }
    if (!shape) {
      const std::string first = node.value().empty() ? "" : node.value().begin().key();
      node.fail((first.empty() ? std::string("empty node") : "unknown primitive \"" + printable(first) + "\"") +
                ": expected an operation {\"op\", \"of\"} or one of sphere, cylinder, cone, box, polyhedron");
    }
    node.warn_unknown({shape}, warn_);
    if (tree_.leaf_count >= kCsgMaxLeaves)
      node.fail("more than " + std::to_string(kCsgMaxLeaves) + " primitives in one CSG object");
    const JsonNode p = node[shape];
    p.expect_object();
    CsgNode n;
    n.leaf = tree_.leaf_count++;
    const std::string s = shape;
    if (s == "sphere") {
      n.shape = CsgShape::sphere;
      p.warn_unknown({"center", "radius"}, warn_);
      n.a = point(p["center"]);
      n.radius = radius(p["radius"]);
    } else if (s == "cylinder" || s == "cone") {
      const bool cone = s == "cone";
      n.shape = cone ? CsgShape::cone : CsgShape::cylinder;
      const char* a = cone ? "apex" : "a";
      const char* b = cone ? "base" : "b";
      p.warn_unknown({a, b, "radius"}, warn_);
      n.a = point(p[a]);
      n.b = point(p[b]);
      n.radius = radius(p["radius"]);
      if (n.a == n.b) p[b].fail(std::string("equals \"") + a + "\": the axis has no length");
    } else if (s == "box") {
      n.shape = CsgShape::box;
      p.warn_unknown({"min", "max"}, warn_);
      n.a = point(p["min"]);
      n.b = point(p["max"]);
      for (int k = 0; k < 3; ++k)
        if (!(n.a[k] < n.b[k]))
          p["max"].fail(std::string("must exceed \"min\" in every coordinate (not in ") + "xyz"[k] + ")");
    } else {
      n.shape = CsgShape::polyhedron;
      p.warn_unknown({"mesh"}, warn_);
      const JsonNode mesh = p["mesh"];
      const fs::path path = fs::path(base_dir_) / mesh.string();
      if (!fs::exists(path)) mesh.fail("mesh file not found: " + path.string());
      n.polyhedron = int(tree_.polyhedra.size());
      tree_.polyhedra.push_back(closed_polyhedron(read_mesh(path.string(), path.string()), mesh.where()));
    }
    return n;
  }

  CsgTree& tree_;
  const std::string& base_dir_;
  const WarningSink& warn_;
};

}  // namespace

CsgSolid read_csg_solid(const JsonNode& object, const Transform& transform, const std::string& base_dir,
                        const WarningSink& warn) {
  CsgSolid solid;
  solid.transform = transform;
  if (transform.scale.x == 0 || transform.scale.y == 0 || transform.scale.z == 0)
    object["transform"]["scale"].fail("a zero scale flattens the CSG solid");
  if (object.has("segments")) {
    const JsonNode segments = object["segments"];
    const long n = segments.integer();
    if (n < kCsgMinSegments || n > kCsgMaxSegments)
      segments.fail("must be from " + std::to_string(kCsgMinSegments) + " to " + std::to_string(kCsgMaxSegments));
    solid.segments = int(n);
  }
  TreeReader(solid.tree, base_dir, warn).read(object["csg"], 0);
  return solid;
}

}  // namespace faisceau
