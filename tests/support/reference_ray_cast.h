// An independent, exact reference for what the eye sees
// (docs/scene-format.md), written for the tests only: it shares no code with
// beams/ or visibility/.
//
// - The camera frame f, r, u and t are computed in double as the contract
//   writes them (glm::normalize / glm::cross, std::tan of fov/2 in radians);
//   a = W/H is the exact quotient of the two integers. From there on
//   everything is exact: the sight line through an exact screen point,
//   its hit with the exact plane through three corners of each scene face,
//   the point-in-polygon test in that plane (projected along the dominant
//   axis of the face's normal), the near-plane test z = (P - eye)·f >= near,
//   `backfaces: culled` (seen only when the sight direction is against the
//   exact sum of fan cross products) and the tie rule (exactly equal depth:
//   the lowest source index wins).
// - Speed: each cast first runs in interval arithmetic; when an interval
//   comparison cannot be decided the whole cast is redone with exact
//   rationals (so the answer is always the exact one). Faces are binned on
//   the screen by a conservative double bounding box of their projection;
//   faces reaching behind the near plane are tested for every point.
// - Polygons are tested exactly as given. A face that is planar only
//   within the contract's 1e-7 (not exactly) uses the plane through its
//   corner 0 and the two corners spanning the largest triangle with it;
//   `off_plane()` reports how far (scene units) its other corners are.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>

#include "gmap/scene.h"

namespace faisceau::reference {

using EPoint2 = CGAL::Epeck::Point_2;
using EFT = CGAL::Epeck::FT;
using ET = EFT::Exact_type;  // exact rationals
using IA = CGAL::Interval_nt<false>;

template <class NT>
struct V3 {
  using scalar = NT;
  NT x, y, z;
  V3() : x(0), y(0), z(0) {}
  V3(const NT& a, const NT& b, const NT& c) : x(a), y(b), z(c) {}
  const NT& operator[](int k) const { return k == 0 ? x : k == 1 ? y : z; }
};
template <class NT> V3<NT> operator+(const V3<NT>& a, const V3<NT>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class NT> V3<NT> operator-(const V3<NT>& a, const V3<NT>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class NT> V3<NT> operator*(const V3<NT>& a, const typename V3<NT>::scalar& s) { return {a.x * s, a.y * s, a.z * s}; }
template <class NT> NT dot(const V3<NT>& a, const V3<NT>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class NT> V3<NT> cross(const V3<NT>& a, const V3<NT>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

using EV3 = V3<ET>;
EV3 exact3(const Vec3& p);

struct ExactPoint {  // an exact screen point as rationals
  ET x, y;
};

// The contract's camera frame, in double.
struct ContractFrame {
  Vec3 eye, f, r, u;
  double t = 1;  // tan(fov_y/2) or view_height/2
  int width = 0, height = 0;
  bool orthographic = false;
  double near = 0;
};
ContractFrame contract_frame(const Camera& camera, int width, int height);

class ReferenceRayCast {
 public:
  // The scene's camera at size width x height.
  ReferenceRayCast(const Scene& scene, int width, int height);

  // The source face index seen through screen point s, or -1 (background).
  int cast(const EPoint2& s) const;
  int cast(const ExactPoint& s) const;

  const ContractFrame& frame() const { return frame_; }

  // Every face the sight line through s meets in front of the near plane
  // (exactly, no binning), nearest first: source index and depth z.
  struct Hit {
    int source;
    int face;  // index in Scene::faces
    double z;
  };
  std::vector<Hit> hits(const ExactPoint& s) const;

  // Exact projection (contract formulas on the double frame) and depth.
  ExactPoint project(const EV3& p) const;
  ET depth(const EV3& p) const;
  // The exact area, px^2, of the projection of the part of a planar
  // polygon with z >= near, clipped to the screen rectangle.
  ET projected_area(const std::vector<Vec3>& polygon) const;
  // Same, on exact 3D corners.
  ET projected_area(const std::vector<EV3>& polygon) const;

  // Counters: casts done and casts that needed the exact fallback.
  std::size_t casts() const { return casts_; }
  std::size_t exact_fallbacks() const { return fallbacks_; }
  // Faces whose corners are not all exactly on the plane used, and the
  // largest distance (scene units) of such a corner from it.
  std::size_t non_planar_faces() const { return non_planar_; }
  double off_plane() const { return off_plane_; }
  std::size_t always_tested_faces() const { return always_.size(); }

  template <class NT>
  struct FaceData {
    int source = 0;
    bool culled = false;
    int axis = 2;                          // dropped coordinate
    std::vector<std::array<NT, 2>> poly;   // corners without `axis`
    V3<NT> n;                              // plane normal (3 corners)
    NT c;                                  // n·(A - eye)
    V3<NT> normal;                         // fan sum, for culling
    NT n_dot_f;                            // n·f
  };
  template <class NT>
  struct FrameData {
    V3<NT> eye, f, r, u;
    NT t, ta, two_over_w, two_over_h, near, f_dot_f;
  };

 private:
  template <class NT>
  int cast_with(const std::vector<FaceData<NT>>& faces, const FrameData<NT>& frame, const NT& x,
                const NT& y, const std::vector<std::uint32_t>& candidates) const;
  void candidates(double x, double y, std::vector<std::uint32_t>& out) const;

  ContractFrame frame_;
  FrameData<ET> ef_;
  FrameData<IA> if_;
  std::vector<FaceData<ET>> efaces_;
  std::vector<FaceData<IA>> ifaces_;
  // Bins: a grid of cells over the screen, each listing faces.
  int bins_x_ = 1, bins_y_ = 1;
  double bin_w_ = 1, bin_h_ = 1;
  std::vector<std::vector<std::uint32_t>> bins_;
  std::vector<std::uint32_t> always_;
  std::size_t non_planar_ = 0;
  double off_plane_ = 0;
  mutable std::size_t casts_ = 0, fallbacks_ = 0;
};

// Helpers on exact numbers.
double to_double(const ET& v);
ET exact(double v);

}  // namespace faisceau::reference
