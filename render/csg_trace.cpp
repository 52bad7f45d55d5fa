#include "render/csg_trace.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace faisceau {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  glm::dvec3 lo{kInf}, hi{-kInf};
  void add(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
};

// Whether the line meets the box (slabs; a line parallel to a slab meets
// it where its origin is inside).
bool line_meets(const Box& box, const glm::dvec3& o, const glm::dvec3& d) {
  double lo = -kInf, hi = kInf;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < box.lo[k] || o[k] > box.hi[k]) return false;
      continue;
    }
    double a = (box.lo[k] - o[k]) / d[k], b = (box.hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    if (lo > hi) return false;
  }
  return true;
}

// The part of the line inside a convex set, as one span; `empty` when none.
struct ConvexSpan {
  CsgBound in{-kInf, {}, -1}, out{kInf, {}, -1};
  bool empty() const { return !(in.t < out.t); }
  // Intersected with another convex piece: the later entry, the earlier exit.
  void clip(const CsgBound& a, const CsgBound& b) {
    if (a.t > in.t) in = a;
    if (b.t < out.t) out = b;
  }
};

// The roots t0 <= t1 of a t^2 + 2 b t + c (a != 0), stably; false if none
// or a double one.
bool roots(double a, double b, double c, double& t0, double& t1) {
  const double disc = b * b - a * c;
  if (!(disc > 0)) return false;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  t0 = q / a;
  t1 = q != 0 ? c / q : -t0;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

// The slab 0 <= h0 + t·hd <= length between two planes with outward normals -w, +w.
bool clip_slab(ConvexSpan& s, double h0, double hd, double length, const glm::dvec3& w, int leaf) {
  if (hd == 0) return h0 >= 0 && h0 <= length;
  CsgBound a{-h0 / hd, -w, leaf}, b{(length - h0) / hd, w, leaf};
  if (a.t > b.t) std::swap(a, b);
  s.clip(a, b);
  return true;
}

// A 2-D edge function of the watertight test, E(P, Q) = Px Qy - Py Qx,
// with a zero decided by moving the line by (ε, ε²): E(Q, P) is exactly
// -E(P, Q) (no fused multiply-add on x86-64's baseline), so neighbouring
// triangles always disagree on which side of their shared edge the line is.
double edge_side(double px, double py, double qx, double qy) {
  const double e = px * qy - py * qx;
  if (e != 0) return e;
  if (py != qy) return py - qy;
  return qx - px;
}

// A polyhedron's triangles in a bounding-volume hierarchy.
struct Polyhedron {
  const SolidMesh* mesh = nullptr;
  struct Node {
    Box box;
    std::uint32_t first = 0, count = 0;  // a leaf's triangles in `order`; an inner node: count 0
    std::uint32_t left = 0, right = 0;
  };
  std::vector<Node> nodes;
  std::vector<std::uint32_t> order;

  explicit Polyhedron(const SolidMesh& m) : mesh(&m) {
    order.resize(m.triangles.size());
    std::iota(order.begin(), order.end(), 0u);
    Box all;
    for (const auto& v : m.vertices) all.add(v);
    pad = 0x1p-30 * glm::length(all.hi - all.lo);
    if (!order.empty()) build(0, std::uint32_t(order.size()));
  }

  glm::dvec3 centroid(std::uint32_t t) const {
    const auto& tri = mesh->triangles[t];
    return (mesh->vertices[tri[0]] + mesh->vertices[tri[1]] + mesh->vertices[tri[2]]) / 3.0;
  }

  std::uint32_t build(std::uint32_t first, std::uint32_t last) {
    const auto index = std::uint32_t(nodes.size());
    nodes.emplace_back();
    Box box, centres;
    for (std::uint32_t i = first; i < last; ++i) {
      for (const std::uint32_t v : mesh->triangles[order[i]]) box.add(mesh->vertices[v]);
      centres.add(centroid(order[i]));
    }
    box.lo -= pad;
    box.hi += pad;
    nodes[index].box = box;
    if (last - first <= 4) {
      nodes[index].first = first;
      nodes[index].count = last - first;
      return index;
    }
    const glm::dvec3 extent = centres.hi - centres.lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    const std::uint32_t middle = first + (last - first) / 2;
    std::nth_element(order.begin() + first, order.begin() + middle, order.begin() + last,
                     [&](std::uint32_t a, std::uint32_t b) { return centroid(a)[axis] < centroid(b)[axis]; });
    const std::uint32_t left = build(first, middle);
    const std::uint32_t right = build(middle, last);
    nodes[index].left = left;
    nodes[index].right = right;
    return index;
  }

  // Every crossing of the line with a triangle (Woop, Benthin and Wald's
  // watertight test), entering where the triangle faces the line.
  struct Crossing {
    double t;
    bool entering;
    std::uint32_t triangle;
  };
  void crossings(const glm::dvec3& o, const glm::dvec3& d, std::vector<Crossing>& out) const {
    if (nodes.empty()) return;
    int kz = std::fabs(d.x) >= std::fabs(d.y) && std::fabs(d.x) >= std::fabs(d.z) ? 0
             : std::fabs(d.y) >= std::fabs(d.z)                                  ? 1
                                                                                 : 2;
    int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
    if (d[kz] < 0) std::swap(kx, ky);
    const double sx = d[kx] / d[kz], sy = d[ky] / d[kz], sz = 1 / d[kz];
    std::vector<std::uint32_t> stack{0};
    while (!stack.empty()) {
      const Node& n = nodes[stack.back()];
      stack.pop_back();
      if (!line_meets(n.box, o, d)) continue;
      if (n.count == 0) {
        stack.push_back(n.left);
        stack.push_back(n.right);
        continue;
      }
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        const auto& tri = mesh->triangles[order[i]];
        std::array<double, 3> x, y, z;
        for (int k = 0; k < 3; ++k) {
          const glm::dvec3 p = mesh->vertices[tri[std::size_t(k)]] - o;
          x[std::size_t(k)] = p[kx] - sx * p[kz];
          y[std::size_t(k)] = p[ky] - sy * p[kz];
          z[std::size_t(k)] = sz * p[kz];
        }
        const double u = x[2] * y[1] - y[2] * x[1], v = x[0] * y[2] - y[0] * x[2], w = x[1] * y[0] - y[1] * x[0];
        const double su = edge_side(x[2], y[2], x[1], y[1]), sv = edge_side(x[0], y[0], x[2], y[2]),
                     sw = edge_side(x[1], y[1], x[0], y[0]);
        if ((su < 0 || sv < 0 || sw < 0) && (su > 0 || sv > 0 || sw > 0)) continue;
        const double det = u + v + w;
        if (det == 0) continue;
        out.push_back({(u * z[0] + v * z[1] + w * z[2]) / det, det > 0, order[i]});
      }
    }
  }

  double pad = 0;
};

}  // namespace

struct CsgLineTracer::Impl {
  CsgTree tree;            // a copy: the tracer outlives the scene it came from
  std::vector<Box> boxes;  // per node, in the tree's coordinates
  std::vector<Polyhedron> polyhedra;

  explicit Impl(const CsgTree& t) : tree(t), boxes(t.nodes.size()) {
    for (const auto& mesh : tree.polyhedra) polyhedra.emplace_back(mesh);
    if (!tree.nodes.empty()) bound(0);
  }

  // The node's bounding box (an intersection's may be empty).
  void bound(int index) {
    const CsgNode& n = tree.nodes[std::size_t(index)];
    Box& box = boxes[std::size_t(index)];
    if (n.is_leaf()) {
      switch (n.shape) {
        case CsgShape::sphere: box.add(n.a - n.radius), box.add(n.a + n.radius); break;
        case CsgShape::cylinder:
        case CsgShape::cone:
          for (const glm::dvec3& p : {n.a, n.b}) box.add(p - n.radius), box.add(p + n.radius);
          break;
        case CsgShape::box: box.add(n.a), box.add(n.b); break;
        case CsgShape::polyhedron:
          for (const auto& v : tree.polyhedra[std::size_t(n.polyhedron)].vertices) box.add(v);
          break;
      }
      return;
    }
    for (const int c : n.children) bound(c);
    box = boxes[std::size_t(n.children[0])];
    for (std::size_t k = 1; k < n.children.size(); ++k) {
      const Box& other = boxes[std::size_t(n.children[k])];
      if (n.op == CsgOp::unite) box.add(other);
      if (n.op == CsgOp::intersect) box.lo = glm::max(box.lo, other.lo), box.hi = glm::min(box.hi, other.hi);
    }
  }

  void leaf_spans(const CsgNode& n, const glm::dvec3& o, const glm::dvec3& d, std::vector<CsgSpan>& out) const {
    ConvexSpan s;
    switch (n.shape) {
      case CsgShape::sphere: {
        const glm::dvec3 q = o - n.a;
        double t0, t1;
        if (!roots(glm::dot(d, d), glm::dot(q, d), glm::dot(q, q) - n.radius * n.radius, t0, t1)) return;
        s.clip({t0, q + t0 * d, n.leaf}, {t1, q + t1 * d, n.leaf});
        break;
      }
      case CsgShape::box:
        for (int k = 0; k < 3; ++k) {
          glm::dvec3 w(0);
          w[k] = 1;
          if (!clip_slab(s, o[k] - n.a[k], d[k], n.b[k] - n.a[k], w, n.leaf)) return;
        }
        break;
      case CsgShape::cylinder:
      case CsgShape::cone: {
        const double length = glm::length(n.b - n.a);
        const glm::dvec3 w = (n.b - n.a) / length;
        const glm::dvec3 q = o - n.a;
        const double h0 = glm::dot(q, w), hd = glm::dot(d, w);
        const glm::dvec3 qr = q - h0 * w, dr = d - hd * w;  // radial parts
        if (!clip_slab(s, h0, hd, length, w, n.leaf)) return;
        // The side: rho^2 <= r^2 (cylinder) or rho^2 <= (k h)^2 with h >= 0 (cone, k = R / H).
        const double k = n.shape == CsgShape::cone ? n.radius / length : 0;
        const double a = glm::dot(dr, dr) - k * k * hd * hd;
        const double b = glm::dot(qr, dr) - k * k * h0 * hd;
        const double c = glm::dot(qr, qr) - (n.shape == CsgShape::cone ? k * k * h0 * h0 : n.radius * n.radius);
        const auto side = [&](double t) {
          const glm::dvec3 radial = qr + t * dr;
          const double rho = glm::length(radial);
          if (n.shape == CsgShape::cylinder) return radial;
          return rho > 0 ? radial / rho - k * w : -w;  // the cone's gradient; its apex: along the axis
        };
        double t0, t1;
        if (a == 0) {  // parallel to the side (a cylinder's axis, a cone's slant)
          if (b == 0) {
            if (c > 0) return;
          } else {
            const double t = -c / (2 * b);
            // c + 2 b t <= 0 on one side of t: before it if b > 0.
            if (b > 0) s.clip({-kInf, {}, n.leaf}, {t, side(t), n.leaf});
            else s.clip({t, side(t), n.leaf}, {kInf, {}, n.leaf});
          }
        } else if (!roots(a, b, c, t0, t1)) {
          if (a > 0 || c > 0) return;  // never inside the side
        } else if (a > 0) {
          s.clip({t0, side(t0), n.leaf}, {t1, side(t1), n.leaf});
        } else {
          // A cone crossed through both nappes: inside on (-inf, t0] and [t1, inf);
          // the slab keeps the piece on the apex's base side (h >= 0).
          if (hd < 0) s.clip({-kInf, {}, n.leaf}, {t0, side(t0), n.leaf});
          else s.clip({t1, side(t1), n.leaf}, {kInf, {}, n.leaf});
        }
        break;
      }
      case CsgShape::polyhedron: {
        const Polyhedron& p = polyhedra[std::size_t(n.polyhedron)];
        std::vector<Polyhedron::Crossing> crossings;
        p.crossings(o, d, crossings);
        std::sort(crossings.begin(), crossings.end(),
                  [](const auto& x, const auto& y) { return x.t < y.t || (x.t == y.t && x.entering > y.entering); });
        int winding = 0;
        CsgSpan span;
        for (const auto& c : crossings) {
          const auto& tri = p.mesh->triangles[c.triangle];
          const glm::dvec3& v0 = p.mesh->vertices[tri[0]];
          const CsgBound bound{c.t, glm::cross(p.mesh->vertices[tri[1]] - v0, p.mesh->vertices[tri[2]] - v0), n.leaf};
          const int before = winding;
          winding += c.entering ? 1 : -1;
          if (before <= 0 && winding > 0) span.in = bound;
          if (before > 0 && winding <= 0) {
            span.out = bound;
            if (span.out.t > span.in.t) out.push_back(span);
          }
        }
        return;
      }
    }
    if (!s.empty()) out.push_back({s.in, s.out});
  }

  // a = a (op) b.
  static void combine(std::vector<CsgSpan>& a, const std::vector<CsgSpan>& b, CsgOp op) {
    std::vector<CsgSpan> out;
    std::size_t i = 0, j = 0;  // endpoint counters: span k's in is 2k, its out 2k + 1
    bool in_a = false, in_b = false, inside = false;
    CsgSpan current;
    const auto endpoint = [](const std::vector<CsgSpan>& s, std::size_t e) -> const CsgBound& {
      return e % 2 == 0 ? s[e / 2].in : s[e / 2].out;
    };
    while (i < 2 * a.size() || j < 2 * b.size()) {
      // The next endpoint; at equal t a span's start before another's end,
      // so touching spans merge and no span of zero length appears.
      bool take_a;
      if (i == 2 * a.size()) take_a = false;
      else if (j == 2 * b.size()) take_a = true;
      else {
        const double ta = endpoint(a, i).t, tb = endpoint(b, j).t;
        take_a = ta < tb || (ta == tb && (i % 2 == 0 || j % 2 == 1));
      }
      CsgBound bound = take_a ? endpoint(a, i) : endpoint(b, j);
      if (take_a) in_a = i++ % 2 == 0;
      else {
        in_b = j++ % 2 == 0;
        if (op == CsgOp::subtract) bound.normal = -bound.normal;  // B's surface bounds A \ B from the other side
      }
      const bool now = op == CsgOp::unite ? in_a || in_b : op == CsgOp::intersect ? in_a && in_b : in_a && !in_b;
      if (now == inside) continue;
      inside = now;
      if (now) {
        current.in = bound;
      } else {
        current.out = bound;
        if (!out.empty() && out.back().out.t >= current.in.t) out.back().out = current.out;
        else if (current.out.t > current.in.t) out.push_back(current);
      }
    }
    a = std::move(out);
  }

  std::vector<CsgSpan> node_spans(int index, const glm::dvec3& o, const glm::dvec3& d) const {
    std::vector<CsgSpan> spans;
    const Box& box = boxes[std::size_t(index)];
    if (box.empty() || !line_meets(box, o, d)) return spans;
    const CsgNode& n = tree.nodes[std::size_t(index)];
    if (n.is_leaf()) {
      leaf_spans(n, o, d, spans);
      return spans;
    }
    spans = node_spans(n.children[0], o, d);
    for (std::size_t k = 1; k < n.children.size(); ++k) {
      if (spans.empty() && n.op != CsgOp::unite) break;  // nothing left to intersect or subtract from
      combine(spans, node_spans(n.children[k], o, d), n.op);
    }
    return spans;
  }
};

CsgLineTracer::CsgLineTracer(const CsgTree& tree) : impl_(std::make_unique<Impl>(tree)) {}
CsgLineTracer::~CsgLineTracer() = default;
CsgLineTracer::CsgLineTracer(CsgLineTracer&&) noexcept = default;
CsgLineTracer& CsgLineTracer::operator=(CsgLineTracer&&) noexcept = default;

std::vector<CsgSpan> CsgLineTracer::spans(const glm::dvec3& origin, const glm::dvec3& direction) const {
  if (impl_->tree.nodes.empty()) return {};
  return impl_->node_spans(0, origin, direction);
}

CsgSceneTracer::CsgSceneTracer(const Scene& scene) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& object = scene.objects[i];
    if (object.csg < 0) continue;
    const CsgSolid& solid = scene.csg_solids[std::size_t(object.csg)];
    // The placement p -> 2^scale_exponent · transform(p), as a matrix
    // (from the transform's own images of the unit vectors) and a translation.
    const double scale = std::ldexp(1.0, scene.scale_exponent);
    const glm::dvec3 origin = solid.transform(glm::dvec3(0));
    glm::dmat3 linear;
    for (int k = 0; k < 3; ++k) {
      glm::dvec3 e(0);
      e[k] = 1;
      linear[k] = scale * (solid.transform(e) - origin);
    }
    solids_.push_back({int(i), object.backfaces == Backfaces::culled, CsgLineTracer(solid.tree),
                       glm::inverse(linear), scale * origin});
  }
}

void CsgSceneTracer::to_tree(const Solid& s, const glm::dvec3& origin, const glm::dvec3& direction, glm::dvec3& o,
                             glm::dvec3& d) const {
  o = s.to_tree * (origin - s.translation);
  d = s.to_tree * direction;
}

CsgSceneTracer::Hit CsgSceneTracer::nearest(const glm::dvec3& origin, const glm::dvec3& direction, double t_lo,
                                            double t_hi, bool sight) const {
  Hit best;
  glm::dvec3 o, d;
  for (const Solid& s : solids_) {
    to_tree(s, origin, direction, o, d);
    for (const CsgSpan& span : s.tracer.spans(o, d)) {
      const CsgBound* b = span.in.t >= t_lo ? &span.in : &span.out;
      if (b == &span.out && (span.out.t < t_lo || (sight && s.culled))) continue;
      if (b->t <= t_hi && b->t < best.t) {
        // Normals go to the scene by the inverse transpose of the placement.
        best = {b->t, s.object, glm::normalize(glm::transpose(s.to_tree) * b->normal)};
      }
      break;  // later spans are farther
    }
  }
  return best;
}

bool CsgSceneTracer::blocks(const glm::dvec3& origin, const glm::dvec3& direction, double t_lo, double t_hi) const {
  glm::dvec3 o, d;
  for (const Solid& s : solids_) {
    to_tree(s, origin, direction, o, d);
    for (const CsgSpan& span : s.tracer.spans(o, d))
      if ((span.in.t >= t_lo && span.in.t <= t_hi) || (span.out.t >= t_lo && span.out.t <= t_hi)) return true;
  }
  return false;
}

}  // namespace faisceau
