// The camera of CONTRACT.md section 4 as numbers: its frame (f, r, u) and
// the constants of the projection, in doubles as the contract computes
// them, and the projection itself in exact arithmetic on those doubles, so
// that every step after the frame (projection, near-plane cut, depth
// comparison along a sight line) is exact.
#pragma once

#include "gmap/exact.h"
#include "gmap/scene.h"

namespace faisceau {

class CameraFrame {
 public:
  CameraFrame(const Camera& camera, int width, int height);

  const Camera& camera() const { return camera_; }
  int width() const { return width_; }
  int height() const { return height_; }
  bool orthographic() const { return camera_.orthographic; }
  const Vec3& f() const { return f_; }
  const Vec3& r() const { return r_; }
  const Vec3& u() const { return u_; }
  double t() const { return t_; }  // tan(fov/2), or view_height/2

  // z = (P - eye)·f, the depth the near plane is judged on.
  ExactFT depth(const ExactPoint3& p) const;
  // The screen point of P (z > 0 for perspective).
  ExactPoint2 project(const ExactPoint3& p) const;

  // A sight line through screen point s: origin + t·direction, both affine
  // in s = (x, y): value = base + x·dx + y·dy.
  struct AffineVector {
    ExactVector3 base, dx, dy;
  };
  // Perspective: direction varies, origin is the eye. Orthographic: the
  // origin varies, the direction is f.
  const AffineVector& sight() const { return sight_; }

  // Along the sight line through s, the hit with the plane {x : n·x = n·p}
  // is at t = A(s) / B(s) with A, B affine in s (one of them constant).
  struct Hit {
    ScreenAffine a, b;
  };
  Hit hit(const ExactVector3& normal, const ExactPoint3& on_plane) const;

  // Double-precision projection, for bounding boxes and binning (not for
  // decisions). Returns false when P is not in front of the eye.
  bool project_approx(const Vec3& p, double& x, double& y) const;

  ExactPoint3 eye_exact() const { return eye_; }

 private:
  Camera camera_;
  int width_, height_;
  Vec3 f_, r_, u_;
  double t_;   // tan(fov/2) or view_height/2
  ExactPoint3 eye_;
  ExactVector3 ef_, er_, eu_;
  ExactFT et_, ea_;  // t and a = W/H (exact quotient of the integers)
  AffineVector sight_;
};

ExactPoint3 exact(const Vec3& p);
ExactVector3 exact_vector(const Vec3& v);

}  // namespace faisceau
