#include "beams/beam.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <glm/geometric.hpp>

namespace faisceau {
namespace {

using Point3 = CGAL::Epick::Point_3;

Point3 point(const Vec3& p) { return Point3(p.x, p.y, p.z); }

int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return int(CGAL::orientation(point(a), point(b), point(c), point(d)));
}

// sign of det[b - a, dir, q - a] = orientation(a, b, q, a - dir): the side
// of q against the plane through a and b parallel to dir, exactly.
int orientation_along(const Vec3& a, const Vec3& b, const ExactVector3& dir, const Vec3& q) {
  const ExactVector3 ab = exact(b) - exact(a), aq = exact(q) - exact(a);
  return int(CGAL::sign(CGAL::determinant(ab, dir, aq)));
}

// orientation(a, b, q, apex); along a direction the apex is a - λ·dir.
int apex_orientation(const Apex& apex, const Vec3& a, const Vec3& b, const Vec3& q) {
  if (apex.orthographic) return orientation_along(a, b, apex.direction, q);
  if (apex.has_double) return orientation(a, b, q, apex.point_double);
  return int(CGAL::orientation(exact(a), exact(b), exact(q), apex.point));
}

}  // namespace

// The face plane: through corner 0 and the two corners spanning the
// largest triangle with it (doubles only choose; the predicates stay exact).
// Beyond kExhaustive corners, in linear time: b the corner farthest from
// corner 0, c the one spanning the largest triangle with both (at least
// half the largest area: as well conditioned, for a face planar within
// the contract's tolerance).
constexpr std::size_t kExhaustive = 16;
void spanning_corners(const std::vector<Vec3>& corners, std::size_t& b, std::size_t& c) {
  double best = -1;
  if (corners.size() > kExhaustive) {
    for (std::size_t i = 1; i < corners.size(); ++i) {
      const glm::dvec3 d = corners[i] - corners[0];
      if (glm::dot(d, d) > best) best = glm::dot(d, d), b = i;
    }
    best = -1;
    for (std::size_t j = 1; j < corners.size(); ++j) {
      const double area = glm::length(glm::cross(corners[b] - corners[0], corners[j] - corners[0]));
      if (j != b && area > best) best = area, c = j;
    }
    if (c < b) std::swap(b, c);
    return;
  }
  for (std::size_t i = 1; i + 1 < corners.size(); ++i)
    for (std::size_t j = i + 1; j < corners.size(); ++j) {
      const double area = glm::length(glm::cross(corners[i] - corners[0], corners[j] - corners[0]));
      if (area > best) {
        best = area;
        b = i;
        c = j;
      }
    }
}

int Beam::apex_orientation(const Vec3& a, const Vec3& b, const Vec3& q) const {
  return faisceau::apex_orientation(apex_, a, b, q);
}

int Beam::apex_side_of(const Apex& apex, const std::vector<Vec3>& corners) {
  std::size_t b = 1, c = 2;
  spanning_corners(corners, b, c);
  return faisceau::apex_orientation(apex, corners[0], corners[b], corners[c]);
}

Beam::Beam(const Apex& apex, const std::vector<Vec3>& corners) : apex_(apex), corners_(corners) {
  const std::size_t n = corners_.size();
  spanning_corners(corners_, b_, c_);
  a_ = 0;
  // The apex side of the face plane: orientation(a, b, c, apex).
  front_sign_ = apex_orientation(corners_[a_], corners_[b_], corners_[c_]);
  degenerate_ = front_sign_ == 0;
  if (degenerate_) return;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = corners_[k];
    const Vec3& q = corners_[(k + 1) % n];
    // Inner side: that of another corner off the edge's plane.
    int sign = 0;
    for (std::size_t j = 0; j < n && sign == 0; ++j)
      if (j != k && j != (k + 1) % n)
        sign = apex_orientation(p, q, corners_[j]);
    if (sign == 0) continue;  // apex on the edge's line: no plane to test
    planes_.push_back(k);
    inside_sign_.push_back(sign);
    // orientation(p, q, x, apex) = (x - p) · ((apex - p) × (q - p)).
    side_filters_.push_back(apex_.has_double && !apex_.orthographic ? FilteredPlane(p, apex_.point_double, q)
                                                                     : FilteredPlane());
  }
  // orientation(a, b, c, x) = (x - a) · ((b - a) × (c - a)).
  face_filter_ = FilteredPlane(corners_[a_], corners_[b_], corners_[c_]);
}

int Beam::side(std::size_t i, const Vec3& q) const {
  if (const int s = side_filters_[i].sign(q)) return s * inside_sign_[i];
  const std::size_t k = planes_[i], n = corners_.size();
  const Vec3& p = corners_[k];
  const Vec3& r = corners_[(k + 1) % n];
  return apex_orientation(p, r, q) * inside_sign_[i];
}

int Beam::depth_side(const Vec3& q) const {
  if (const int s = face_filter_.sign(q)) return s * front_sign_;
  return orientation(corners_[a_], corners_[b_], corners_[c_], q) * front_sign_;
}

BeamClass Beam::classify(const Vec3* corners, std::uint32_t count) const {
  BeamClass out{BeamSide::inside, DepthSide::on};
  // Rule 1 with the beam's side planes: one plane leaving the whole face
  // outside (or on it) separates it from the beam.
  for (std::size_t i = 0; i < planes_.size() && out.beam != BeamSide::outside; ++i) {
    bool all_out = true, all_in = true;
    for (std::uint32_t v = 0; v < count; ++v) {
      const int s = side(i, corners[v]);
      all_out &= s <= 0;
      all_in &= s >= 0;
    }
    if (all_out) out.beam = BeamSide::outside;
    else if (!all_in) out.beam = BeamSide::crossing;
  }
  for (std::uint32_t v = 0; v < count && out.beam == BeamSide::crossing && !out.vertex_inside; ++v) {
    bool inside = true;
    for (std::size_t i = 0; i < planes_.size() && inside; ++i) inside = side(i, corners[v]) > 0;
    out.vertex_inside = inside;
  }
  out.depth = depth_of(corners, count);
  return out;
}

DepthSide Beam::depth_of(const Vec3* corners, std::uint32_t count) const {
  bool front = false, back = false;
  for (std::uint32_t v = 0; v < count && !(front && back); ++v) {
    const int s = depth_side(corners[v]);
    front |= s > 0;
    back |= s < 0;
  }
  return front && back ? DepthSide::straddles
         : front       ? DepthSide::front
         : back        ? DepthSide::back
                       : DepthSide::on;
}

}  // namespace faisceau
