#include "support/reference_ray_cast.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace faisceau::reference {

namespace {

inline bool certain(bool b) { return b; }
inline bool certain(CGAL::Uncertain<bool> b) { return b.make_certain(); }

template <class NT>
NT convert(const ET& v);
template <>
[[maybe_unused]] ET convert<ET>(const ET& v) {
  return v;
}
template <>
IA convert<IA>(const ET& v) {
  return IA(CGAL::to_interval(v));
}
template <class NT>
V3<NT> convert3(const EV3& v) {
  return {convert<NT>(v.x), convert<NT>(v.y), convert<NT>(v.z)};
}

// Closed point-in-polygon (even-odd crossing number along +x; a point on an
// edge is inside).
template <class NT>
bool inside(const std::vector<std::array<NT, 2>>& poly, const NT& px, const NT& py) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % n];
    const bool ay = certain(a[1] > py), by = certain(b[1] > py);
    if (ay != by) {
      const NT orient = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
      if (certain(orient == 0)) return true;
      if (certain(orient > 0) == certain(b[1] > a[1])) in = !in;
    } else if (certain(a[1] == py) || certain(b[1] == py)) {
      // The line y = py touches the edge's y-range at an end: on the edge?
      const NT orient = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
      if (certain(orient == 0)) {
        const NT& lo = certain(a[0] < b[0]) ? a[0] : b[0];
        const NT& hi = certain(a[0] < b[0]) ? b[0] : a[0];
        if (certain(px >= lo) && certain(px <= hi)) return true;
      }
    }
  }
  return in;
}

template <class NT>
std::vector<std::array<NT, 2>> convert_poly(const std::vector<std::array<ET, 2>>& poly) {
  std::vector<std::array<NT, 2>> out;
  for (const auto& p : poly) out.push_back({convert<NT>(p[0]), convert<NT>(p[1])});
  return out;
}

// Sutherland-Hodgman against value >= 0, value affine along edges; exact.
template <class P, class Value>
std::vector<P> clip(const std::vector<P>& poly, const Value& value) {
  std::vector<P> out;
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const P& a = poly[k];
    const P& b = poly[(k + 1) % n];
    const ET va = value(a), vb = value(b);
    if (va >= 0) out.push_back(a);
    if ((va > 0 && vb < 0) || (va < 0 && vb > 0)) {
      const ET s = va / (va - vb);
      out.push_back(a + (b - a) * s);
    }
  }
  return out;
}

struct P2 {
  ET x, y;
};
P2 operator+(const P2& a, const P2& b) { return {a.x + b.x, a.y + b.y}; }
P2 operator-(const P2& a, const P2& b) { return {a.x - b.x, a.y - b.y}; }
P2 operator*(const P2& a, const ET& s) { return {a.x * s, a.y * s}; }

}  // namespace

double to_double(const ET& v) { return CGAL::to_double(v); }
ET exact(double v) { return ET(v); }
EV3 exact3(const Vec3& p) { return {ET(p.x), ET(p.y), ET(p.z)}; }

ContractFrame contract_frame(const Camera& camera, int width, int height) {
  ContractFrame c;
  c.eye = camera.eye;
  c.f = glm::normalize(camera.look_at - camera.eye);
  c.r = glm::normalize(glm::cross(c.f, camera.up));
  c.u = glm::cross(c.r, c.f);
  c.t = camera.orthographic ? camera.view_height / 2 : std::tan(camera.fov_y_deg * M_PI / 360.0);
  c.width = width;
  c.height = height;
  c.orthographic = camera.orthographic;
  c.near = camera.near;
  return c;
}

ReferenceRayCast::ReferenceRayCast(const Scene& scene, int width, int height)
    : frame_(contract_frame(scene.camera, width, height)) {
  const ContractFrame& c = frame_;
  ef_.eye = exact3(c.eye);
  ef_.f = exact3(c.f);
  ef_.r = exact3(c.r);
  ef_.u = exact3(c.u);
  ef_.t = ET(c.t);
  ef_.ta = ef_.t * ET(width) / ET(height);
  ef_.two_over_w = ET(2) / ET(width);
  ef_.two_over_h = ET(2) / ET(height);
  ef_.near = ET(c.near);
  ef_.f_dot_f = dot(ef_.f, ef_.f);
  if_.eye = convert3<IA>(ef_.eye);
  if_.f = convert3<IA>(ef_.f);
  if_.r = convert3<IA>(ef_.r);
  if_.u = convert3<IA>(ef_.u);
  if_.t = convert<IA>(ef_.t);
  if_.ta = convert<IA>(ef_.ta);
  if_.two_over_w = convert<IA>(ef_.two_over_w);
  if_.two_over_h = convert<IA>(ef_.two_over_h);
  if_.near = convert<IA>(ef_.near);
  if_.f_dot_f = convert<IA>(ef_.f_dot_f);

  const int cells = 128;
  const double cell = double(std::max(width, height)) / cells;
  bins_x_ = std::max(1, int(std::ceil(width / cell)));
  bins_y_ = std::max(1, int(std::ceil(height / cell)));
  bin_w_ = double(width) / bins_x_;
  bin_h_ = double(height) / bins_y_;
  bins_.assign(std::size_t(bins_x_) * bins_y_, {});

  for (const Face& face : scene.faces) {
    const std::size_t n = face.corner_count;
    std::vector<Vec3> corners;
    for (std::uint32_t k = 0; k < n; ++k) corners.push_back(scene.corner(face, k));
    std::vector<EV3> ec;
    for (const Vec3& p : corners) ec.push_back(exact3(p));
    // The plane: corner 0 and the two corners spanning the largest triangle.
    std::size_t bi = 1, bj = 2;
    double best = -1;
    const std::size_t step = n > 64 ? n / 32 : 1;
    for (std::size_t i = 1; i < n; i += step)
      for (std::size_t j = i + 1; j < n; j += step) {
        const double a = glm::length(glm::cross(corners[i] - corners[0], corners[j] - corners[0]));
        if (a > best) best = a, bi = i, bj = j;
      }
    FaceData<ET> fd;
    fd.source = face.source;
    fd.culled = scene.objects[face.object].backfaces == Backfaces::culled;
    fd.n = cross(ec[bi] - ec[0], ec[bj] - ec[0]);
    fd.c = dot(fd.n, ec[0] - ef_.eye);
    fd.n_dot_f = dot(fd.n, ef_.f);
    for (std::size_t k = 1; k + 1 < n; ++k) fd.normal = fd.normal + cross(ec[k] - ec[0], ec[k + 1] - ec[0]);
    const double nx = std::abs(to_double(fd.normal.x)), ny = std::abs(to_double(fd.normal.y)),
                 nz = std::abs(to_double(fd.normal.z));
    fd.axis = nx >= ny && nx >= nz ? 0 : ny >= nz ? 1 : 2;
    const int i0 = fd.axis == 0 ? 1 : 0, i1 = fd.axis == 2 ? 1 : 2;
    for (const EV3& p : ec) fd.poly.push_back({p[i0], p[i1]});
    // Exact planarity of the data.
    bool planar = true;
    const ET nA = dot(fd.n, ec[0]);
    const double nlen = std::sqrt(to_double(dot(fd.n, fd.n)));
    for (const EV3& p : ec) {
      const ET off = dot(fd.n, p) - nA;
      if (off != 0) {
        planar = false;
        off_plane_ = std::max(off_plane_, std::abs(to_double(off)) / nlen);
      }
    }
    if (!planar) ++non_planar_;

    FaceData<IA> fi;
    fi.source = fd.source;
    fi.culled = fd.culled;
    fi.axis = fd.axis;
    fi.poly = convert_poly<IA>(fd.poly);
    fi.n = convert3<IA>(fd.n);
    fi.c = convert<IA>(fd.c);
    fi.normal = convert3<IA>(fd.normal);
    fi.n_dot_f = convert<IA>(fd.n_dot_f);
    const std::uint32_t index = std::uint32_t(efaces_.size());
    efaces_.push_back(std::move(fd));
    ifaces_.push_back(std::move(fi));

    // Conservative screen box of the face (doubles with wide margins).
    double zmin = 1e300, zmax = -1e300, qmax = 0;
    for (const Vec3& p : corners) {
      const Vec3 q = p - c.eye;
      const double z = glm::dot(q, c.f);
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
      qmax = std::max(qmax, glm::length(q));
    }
    const double slack = 1e-9 * (qmax + c.near);
    if (zmax < c.near - slack) continue;  // wholly behind the near plane
    if (!c.orthographic && !(zmin > 0.5 * c.near + slack)) {
      always_.push_back(index);
      continue;
    }
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    const double a = double(width) / height;
    for (const Vec3& p : corners) {
      const Vec3 q = p - c.eye;
      const double den = c.orthographic ? 1.0 : glm::dot(q, c.f);
      const double x = width / 2.0 * (1 + glm::dot(q, c.r) / (den * c.t * a));
      const double y = height / 2.0 * (1 - glm::dot(q, c.u) / (den * c.t));
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    const double ratio = c.orthographic ? qmax / c.t : qmax / (zmin * c.t);
    const double margin = 1e-6 + 1e-6 * std::max(x1 - x0, y1 - y0) + 1e-9 * ratio * std::max(width, height);
    x0 -= margin, y0 -= margin, x1 += margin, y1 += margin;
    if (x1 < 0 || y1 < 0 || x0 > width || y0 > height) continue;  // off screen
    const int i_lo = std::clamp(int(std::floor(x0 / bin_w_)), 0, bins_x_ - 1);
    const int i_hi = std::clamp(int(std::floor(x1 / bin_w_)), 0, bins_x_ - 1);
    const int j_lo = std::clamp(int(std::floor(y0 / bin_h_)), 0, bins_y_ - 1);
    const int j_hi = std::clamp(int(std::floor(y1 / bin_h_)), 0, bins_y_ - 1);
    for (int j = j_lo; j <= j_hi; ++j)
      for (int i = i_lo; i <= i_hi; ++i) bins_[std::size_t(j) * bins_x_ + i].push_back(index);
  }
}

void ReferenceRayCast::candidates(double x, double y, std::vector<std::uint32_t>& out) const {
  const int i = std::clamp(int(std::floor(x / bin_w_)), 0, bins_x_ - 1);
  const int j = std::clamp(int(std::floor(y / bin_h_)), 0, bins_y_ - 1);
  out = bins_[std::size_t(j) * bins_x_ + i];
  out.insert(out.end(), always_.begin(), always_.end());
}

template <class NT>
int ReferenceRayCast::cast_with(const std::vector<FaceData<NT>>& faces, const FrameData<NT>& fr,
                                const NT& x, const NT& y,
                                const std::vector<std::uint32_t>& cand) const {
  const NT cx = x * fr.two_over_w - NT(1), cy = NT(1) - y * fr.two_over_h;
  const V3<NT> side = fr.r * (cx * fr.ta) + fr.u * (cy * fr.t);
  const bool ortho = frame_.orthographic;
  const V3<NT> o = ortho ? fr.eye + side : fr.eye;
  const V3<NT> d = ortho ? fr.f : fr.f + side;
  const V3<NT> o_rel = o - fr.eye;
  const NT d_dot_f = dot(d, fr.f);
  const NT o_z = dot(o_rel, fr.f);
  int best = -1;
  NT best_z(0);
  for (const std::uint32_t index : cand) {
    const FaceData<NT>& face = faces[index];
    const NT denom = ortho ? face.n_dot_f : dot(face.n, d);
    if (certain(denom == 0)) continue;  // the sight line is parallel to the plane
    if (face.culled && !certain(dot(face.normal, d) < 0)) continue;
    const NT t = ortho ? NT((face.c - dot(face.n, o_rel)) / denom) : NT(face.c / denom);
    const NT z = ortho ? NT(o_z + t * fr.f_dot_f) : NT(t * d_dot_f);
    if (certain(z < fr.near)) continue;
    // The polygon test first: neighbours in one plane have equal depths,
    // which intervals cannot compare.
    const V3<NT> p = o + d * t;
    const int i0 = face.axis == 0 ? 1 : 0, i1 = face.axis == 2 ? 1 : 2;
    if (!inside(face.poly, p[i0], p[i1])) continue;
    if (best >= 0) {
      if (certain(z > best_z)) continue;
      if (certain(z == best_z) && face.source >= best) continue;
    }
    best = face.source;
    best_z = z;
  }
  return best;
}

std::vector<ReferenceRayCast::Hit> ReferenceRayCast::hits(const ExactPoint& s) const {
  std::vector<Hit> out;
  for (std::uint32_t k = 0; k < efaces_.size(); ++k) {
    const std::vector<std::uint32_t> one{k};
    // A cast against this face alone: its source if it is seen.
    if (cast_with(efaces_, ef_, s.x, s.y, one) < 0) continue;
    const FaceData<ET>& face = efaces_[k];
    const ET cx = s.x * ef_.two_over_w - 1, cy = 1 - s.y * ef_.two_over_h;
    const EV3 side = ef_.r * ET(cx * ef_.ta) + ef_.u * ET(cy * ef_.t);
    ET z;
    if (frame_.orthographic) {
      const ET t = (face.c - dot(face.n, side)) / face.n_dot_f;
      z = dot(side, ef_.f) + t * ef_.f_dot_f;
    } else {
      const EV3 d = ef_.f + side;
      z = face.c / dot(face.n, d) * dot(d, ef_.f);
    }
    out.push_back({face.source, int(k), to_double(z)});
  }
  std::stable_sort(out.begin(), out.end(), [](const Hit& a, const Hit& b) { return a.z < b.z; });
  return out;
}

int ReferenceRayCast::cast(const EPoint2& s) const {
  return cast(ExactPoint{CGAL::exact(s.x()), CGAL::exact(s.y())});
}

int ReferenceRayCast::cast(const ExactPoint& s) const {
  ++casts_;
  const auto ix = CGAL::to_interval(s.x), iy = CGAL::to_interval(s.y);
  std::vector<std::uint32_t> cand;
  candidates(ix.first, iy.first, cand);
  {
    std::vector<std::uint32_t> more;
    candidates(ix.second, iy.second, more);
    if (more != cand) {
      cand.insert(cand.end(), more.begin(), more.end());
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    }
  }
  try {
    CGAL::Protect_FPU_rounding<true> protect;
    return cast_with(ifaces_, if_, IA(ix), IA(iy), cand);
  } catch (const CGAL::Uncertain_conversion_exception&) {
  }
  ++fallbacks_;
  return cast_with(efaces_, ef_, s.x, s.y, cand);
}

ET ReferenceRayCast::depth(const EV3& p) const { return dot(p - ef_.eye, ef_.f); }

ExactPoint ReferenceRayCast::project(const EV3& p) const {
  const EV3 q = p - ef_.eye;
  const ET hw = ET(frame_.width) / 2, hh = ET(frame_.height) / 2;
  if (frame_.orthographic)
    return {hw * (1 + dot(q, ef_.r) / ef_.ta), hh * (1 - dot(q, ef_.u) / ef_.t)};
  const ET z = dot(q, ef_.f);
  return {hw * (1 + dot(q, ef_.r) / (z * ef_.ta)), hh * (1 - dot(q, ef_.u) / (z * ef_.t))};
}

ET ReferenceRayCast::projected_area(const std::vector<Vec3>& polygon) const {
  std::vector<EV3> e;
  for (const Vec3& p : polygon) e.push_back(exact3(p));
  return projected_area(e);
}

ET ReferenceRayCast::projected_area(const std::vector<EV3>& polygon) const {
  const std::vector<EV3> front = clip(polygon, [&](const EV3& p) -> ET { return depth(p) - ef_.near; });
  std::vector<P2> screen;
  for (const EV3& p : front) {
    const ExactPoint s = project(p);
    screen.push_back({s.x, s.y});
  }
  const ET W(frame_.width), H(frame_.height);
  screen = clip(screen, [](const P2& p) -> ET { return p.x; });
  screen = clip(screen, [&](const P2& p) -> ET { return W - p.x; });
  screen = clip(screen, [](const P2& p) -> ET { return p.y; });
  screen = clip(screen, [&](const P2& p) -> ET { return H - p.y; });
  ET twice(0);
  for (std::size_t k = 0; k < screen.size(); ++k) {
    const P2& a = screen[k];
    const P2& b = screen[(k + 1) % screen.size()];
    twice += a.x * b.y - a.y * b.x;
  }
  return CGAL::abs(twice) / 2;
}

}  // namespace faisceau::reference
