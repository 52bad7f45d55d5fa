#include "beams/camera_frame.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace faisceau {

ExactPoint3 exact(const Vec3& p) { return ExactPoint3(p.x, p.y, p.z); }
ExactVector3 exact_vector(const Vec3& v) { return ExactVector3(v.x, v.y, v.z); }

CameraFrame::CameraFrame(const Camera& camera, int width, int height)
    : camera_(camera), width_(width), height_(height) {
  // The frame as the contract writes it, rounded to doubles once.
  f_ = glm::normalize(camera.look_at - camera.eye);
  r_ = glm::normalize(glm::cross(f_, camera.up));
  u_ = glm::cross(r_, f_);
  t_ = camera.orthographic ? camera.view_height / 2 : std::tan(camera.fov_y_deg * M_PI / 360.0);
  eye_ = exact(camera.eye);
  ef_ = exact_vector(f_);
  er_ = exact_vector(r_);
  eu_ = exact_vector(u_);
  et_ = ExactFT(t_);
  ea_ = ExactFT(width) / ExactFT(height);
  direction_ = ef_;
  init_sight();
}

Apex Apex::at(const Vec3& p) {
  Apex a;
  a.point = exact(p);
  a.has_double = true;
  a.point_double = p;
  return a;
}

Apex CameraFrame::apex() const {
  Apex a;
  a.orthographic = camera_.orthographic;
  a.point = eye_;
  a.direction = direction_;
  a.has_double = real_;
  a.point_double = camera_.eye;
  return a;
}

CameraFrame CameraFrame::through(const ExactVector3& n, const ExactPoint3& on_plane, const ExactFT& scale) const {
  CameraFrame v = *this;
  const ExactFT nn = n * n;
  // The map's linear part L = I + (scale - 1) n nᵀ / n·n is symmetric, so
  // (A(P) - eye)·r = (P - A⁻¹(eye))·(L r): the virtual frame is L r, L u,
  // L f and the virtual eye A⁻¹(eye) (scale 1/scale).
  // Sight lines are the parent's mapped by A⁻¹ (linear part L⁻¹).
  auto linear = [&](const ExactVector3& x) { return x + n * ((scale - 1) * (n * x) / nn); };
  auto inverse = [&](const ExactVector3& x) { return x + n * ((1 / scale - 1) * (n * x) / nn); };
  v.eye_ = eye_ + n * ((1 / scale - 1) * (n * (eye_ - on_plane)) / nn);
  v.ef_ = linear(ef_);
  v.er_ = linear(er_);
  v.eu_ = linear(eu_);
  v.direction_ = inverse(direction_);
  v.sight_.dx = inverse(sight_.dx);
  v.sight_.dy = inverse(sight_.dy);
  v.sight_.base = camera_.orthographic
                      ? sight_.base + n * ((1 / scale - 1) * (n * (CGAL::ORIGIN + sight_.base - on_plane)) / nn)
                      : inverse(sight_.base);
  auto rounded = [](const ExactVector3& x) {
    return Vec3(CGAL::to_double(x.x()), CGAL::to_double(x.y()), CGAL::to_double(x.z()));
  };
  v.camera_.eye = rounded(v.eye_ - CGAL::ORIGIN);
  v.f_ = rounded(v.ef_);
  v.r_ = rounded(v.er_);
  v.u_ = rounded(v.eu_);
  v.real_ = false;
  return v;
}

void CameraFrame::init_sight() {
  // x-part: (2x/W - 1)·t·a·r, y-part: (1 - 2y/H)·t·u.
  const ExactVector3 rx = er_ * (et_ * ea_), uy = eu_ * et_;
  const ExactFT two_over_w = ExactFT(2) / ExactFT(width_), two_over_h = ExactFT(2) / ExactFT(height_);
  if (camera_.orthographic)
    sight_.base = ExactVector3(CGAL::ORIGIN, eye_) - rx + uy;  // origin at (0, 0)
  else
    sight_.base = ef_ - rx + uy;  // direction at (0, 0)
  sight_.dx = rx * two_over_w;
  sight_.dy = -uy * two_over_h;
}

ExactFT CameraFrame::depth(const ExactPoint3& p) const { return (p - eye_) * ef_; }

ExactPoint2 CameraFrame::project(const ExactPoint3& p) const {
  const ExactVector3 q = p - eye_;
  const ExactFT half_w = ExactFT(width_) / 2, half_h = ExactFT(height_) / 2;
  if (camera_.orthographic)
    return ExactPoint2(half_w * (1 + (q * er_) / (et_ * ea_)), half_h * (1 - (q * eu_) / et_));
  const ExactFT z = q * ef_;
  return ExactPoint2(half_w * (1 + (q * er_) / (z * et_ * ea_)), half_h * (1 - (q * eu_) / (z * et_)));
}

ExactFT CameraFrame::depth(const ExactVector3& n, const ExactFT& d) const {
  return (n - (eye_ - CGAL::ORIGIN) * d) * ef_;
}

ExactPoint2 CameraFrame::project(const ExactVector3& n, const ExactFT& d) const {
  const ExactVector3 q = n - (eye_ - CGAL::ORIGIN) * d;
  const ExactFT half_w = ExactFT(width_) / 2, half_h = ExactFT(height_) / 2;
  const ExactFT z = camera_.orthographic ? d : q * ef_;
  return ExactPoint2(half_w * (1 + (q * er_) / (z * et_ * ea_)), half_h * (1 - (q * eu_) / (z * et_)));
}

CameraFrame::Hit CameraFrame::hit(const ExactVector3& n, const ExactPoint3& on_plane) const {
  Hit h;
  const ExactVector3 p(CGAL::ORIGIN, on_plane);
  if (camera_.orthographic) {
    // t = n·(p - o(s)) / n·f, o(s) = base + x·dx + y·dy.
    h.a = {-(n * sight_.dx), -(n * sight_.dy), n * (p - sight_.base)};
    h.b = {0, 0, n * direction_};
  } else {
    // t = n·(p - eye) / n·d(s), d(s) = base + x·dx + y·dy.
    h.a = {0, 0, n * (on_plane - eye_)};
    h.b = {n * sight_.dx, n * sight_.dy, n * sight_.base};
  }
  return h;
}

bool CameraFrame::project_approx(const Vec3& p, double& x, double& y) const {
  const Vec3 q = p - camera_.eye;
  const double a = double(width_) / height_;
  if (camera_.orthographic) {
    x = width_ / 2.0 * (1 + glm::dot(q, r_) / (t_ * a));
    y = height_ / 2.0 * (1 - glm::dot(q, u_) / t_);
    return true;
  }
  const double z = glm::dot(q, f_);
  if (!(z > 0)) return false;
  x = width_ / 2.0 * (1 + glm::dot(q, r_) / (z * t_ * a));
  y = height_ / 2.0 * (1 - glm::dot(q, u_) / (z * t_));
  return true;
}

}  // namespace faisceau
