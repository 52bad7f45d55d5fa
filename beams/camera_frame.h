// The camera of docs/scene-format.md as numbers: its frame (f, r, u) and
// the constants of the projection, in doubles as the contract computes
// them, and the projection itself in exact arithmetic on those doubles, so
// that every step after the frame (projection, near-plane cut, depth
// comparison along a sight line) is exact.
#pragma once

#include "gmap/exact.h"
#include "gmap/scene.h"

namespace faisceau {

// Where sight lines come from: a point (perspective) or, orthographic, a
// direction; exact, with the point's doubles when it is a scene point (the
// eye, a light), so that predicates on it can run in Epick.
struct Apex {
  bool orthographic = false;
  ExactPoint3 point;        // perspective
  ExactVector3 direction;   // orthographic: the sight lines' direction
  bool has_double = false;  // `point` is exactly `point_double`
  Vec3 point_double{0, 0, 0};
  static Apex at(const Vec3& p);
};

class CameraFrame {
 public:
  CameraFrame(const Camera& camera, int width, int height);

  // The view of this camera through a plane (a mirror, or a refracting
  // interface): the camera composed with the affine map that fixes the
  // plane {x : n·(x - on_plane) = 0} and multiplies distances from it by
  // `scale` (-1: a reflection; 1/k: Heckbert's virtual eye for a refraction
  // of index ratio k = n_to / n_from). Exact: the virtual eye and frame are
  // rationals; the doubles of the frame are their roundings (for bounding
  // boxes only).
  CameraFrame through(const ExactVector3& n, const ExactPoint3& on_plane, const ExactFT& scale) const;
  Apex apex() const;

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
  // The same for the point given homogeneously as n / d (d > 0): one
  // division per coordinate, however n and d were built.
  ExactPoint2 project(const ExactVector3& n, const ExactFT& d) const;
  // Its depth times d: ((n - d·eye)·f).
  ExactFT depth(const ExactVector3& n, const ExactFT& d) const;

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
  // The eye is the scene camera's own point (not a virtual one).
  bool real() const { return real_; }

 private:
  void init_sight();
  bool real_ = true;
  ExactVector3 direction_;  // orthographic sight direction (f, or its image)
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
