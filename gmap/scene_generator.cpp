#include "gmap/scene_generator.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <unordered_map>

#include <glm/common.hpp>
#include <glm/vec2.hpp>

#include "gmap/atomic_file.h"
#include "gmap/diagnostics.h"

// Byte-identical output needs every rounding to be the same everywhere: no
// fused multiply-add (GCC in ISO mode never contracts; clang may). Random
// numbers are drawn in separate statements: the order in which function
// arguments are evaluated is unspecified.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

namespace faisceau {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxBoxes = 10'000'000;
constexpr int kMaxTriangles = 100'000'000;
constexpr double kPi = 3.141592653589793;

// ---------------------------------------------------------------------------
// Deterministic numbers

class Random {
 public:
  explicit Random(std::uint64_t seed) : bits_(seed) {}
  std::uint64_t bits() { return bits_(); }
  double uniform() { return double(bits_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::size_t below(std::size_t n) { return std::min(n - 1, std::size_t(uniform() * double(n))); }
  Vec3 direction() {  // uniform on the unit sphere, by rejection
    for (;;) {
      Vec3 v;
      for (int k = 0; k < 3; ++k) v[k] = uniform(-1, 1);
      const double n2 = v.x * v.x + v.y * v.y + v.z * v.z;
      if (n2 > 1e-4 && n2 <= 1) return v / std::sqrt(n2);
    }
  }

 private:
  std::mt19937_64 bits_;
};

constexpr double inverse_factorial(int k) {
  double f = 1;
  for (int i = 2; i <= k; ++i) f *= i;  // exact up to 18!
  return 1 / f;
}

// sin with + - * / only (libm's may differ in the last bit between
// machines): reduction to [-pi/4, pi/4], then Taylor series (error < 1e-16).
double det_sin(double x) {
  const double q = std::floor(x / (kPi / 2) + 0.5);
  const double y = x - q * (kPi / 2), y2 = y * y;
  double s = 0, c = 0;
  for (int k = 17; k >= 1; k -= 2) s = s * -y2 + inverse_factorial(k);
  for (int k = 18; k >= 0; k -= 2) c = c * -y2 + inverse_factorial(k);
  s *= y;
  switch (((long long)q % 4 + 4) % 4) {
    case 0: return s;
    case 1: return c;
    case 2: return -s;
    default: return -c;
  }
}
double det_cos(double x) { return det_sin(x + kPi / 2); }
double det_tan_deg(double deg) { return det_sin(deg * kPi / 180) / det_cos(deg * kPi / 180); }

Vec3 unit(const Vec3& v) { return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Multiples of 1/16: written as short exact decimals.
double sixteenths(double v) { return std::floor(v * 16) / 16; }

void check_count(int n, int max, const char* option) {
  if (n < 1 || n > max)
    throw InputError(option, "must be between 1 and " + std::to_string(max) + ", got " +
                                 std::to_string(n));
}

Camera camera(const Vec3& eye, const Vec3& look_at, const Vec3& up, double fov_y_deg) {
  Camera c;
  c.eye = eye;
  c.look_at = look_at;
  c.up = up;
  c.fov_y_deg = fov_y_deg;
  c.width = 1024;
  c.height = 768;
  return c;
}

PointLight light(const Vec3& position) {
  PointLight l;
  l.position = position;
  return l;
}

Material material(const std::string& name, const Vec3& color) {
  Material m;
  m.name = name;
  m.color = color;
  return m;
}

GeneratedObject polygons_object(const std::string& name, const std::string& material,
                                std::vector<std::vector<Vec3>> polygons) {
  GeneratedObject o;
  o.name = name;
  o.material = material;
  o.polygons = std::move(polygons);
  return o;
}

GeneratedObject mesh_object(const std::string& name, const std::string& material, MeshData mesh,
                            MeshFormat format, Backfaces backfaces) {
  GeneratedObject o;
  o.name = name;
  o.material = material;
  o.mesh = std::move(mesh);
  o.mesh_format = format;
  o.backfaces = backfaces;
  return o;
}

// A horizontal quad at y, normal +y.
std::vector<Vec3> floor_quad(double x0, double z0, double x1, double z1, double y = 0) {
  return {{x0, y, z0}, {x0, y, z1}, {x1, y, z1}, {x1, y, z0}};
}

// ---------------------------------------------------------------------------
// City

constexpr double kLot = 20, kStreet = 10;  // a block is 2 x 2 lots
constexpr double kEyeHeight = 1.7;

double lot_start(int i) { return i * kLot + (i / 2) * kStreet; }

// 8 corners (bit 0: x, bit 1: y, bit 2: z high) and 6 outward quads.
void add_box(MeshData& mesh, const Vec3& lo, const Vec3& hi) {
  const auto base = std::uint32_t(mesh.vertices.size());
  for (int c = 0; c < 8; ++c)
    mesh.vertices.emplace_back(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
  static const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                            {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) mesh.add_face({base + q[0], base + q[1], base + q[2], base + q[3]});
}

}  // namespace

GeneratedScene make_city(int boxes, CityView view, std::uint64_t seed) {
  check_count(boxes, kMaxBoxes, "--boxes");
  Random random(seed);
  int columns = int(std::sqrt(double(boxes)));
  while (columns * columns < boxes) ++columns;
  const int rows = (boxes + columns - 1) / columns;  // the last row (farthest) may be partial

  MeshData mesh;
  for (int n = 0; n < boxes; ++n) {
    const double w = sixteenths(random.uniform(10, 18)), d = sixteenths(random.uniform(10, 18));
    const double dx = sixteenths(random.uniform() * (18 - w));
    const double dz = sixteenths(random.uniform() * (18 - d));
    const double u = random.uniform();
    const Vec3 lo(lot_start(n % columns) + 1 + dx, 0, lot_start(n / columns) + 1 + dz);
    add_box(mesh, lo, lo + Vec3(w, sixteenths(5 + 55 * u * u), d));
  }
  const double x1 = lot_start(columns - 1) + kLot, z1 = lot_start(rows - 1) + kLot;
  const double size = std::max(x1, z1), margin = 2 * size + 100;

  GeneratedScene s;
  if (view == CityView::street) {
    // The street between the middle block columns (beside the city if there
    // is one column of blocks), looking along it over the whole city.
    const int block_columns = (columns + 1) / 2;
    const double x = lot_start(2 * std::max(1, block_columns / 2)) - kStreet / 2;
    s.camera = camera({x, kEyeHeight, kLot / 2}, {x, kEyeHeight, z1 + margin}, {0, 1, 0}, 60);
  } else {
    const Vec3 centre(x1 / 2, 0, z1 / 2);
    s.camera = camera(centre + Vec3(0, 1.3 * size + 60, 0), centre, {0, 0, 1}, 45);
  }
  s.background = {0.6, 0.75, 0.9};
  s.lights = {light({0.8 * x1, 2 * size + 500, 0.3 * z1})};
  s.materials = {material("ground", {0.35, 0.35, 0.33}), material("building", {0.85, 0.8, 0.7})};
  s.objects.push_back(
      polygons_object("ground", "ground", {floor_quad(-margin, -margin, x1 + margin, z1 + margin)}));
  s.objects.push_back(mesh_object("buildings", "building", std::move(mesh), MeshFormat::off,
                                  Backfaces::culled));
  return s;
}

// ---------------------------------------------------------------------------
// Sub-pixel triangles

namespace {

// The perspective camera of docs/scene-format.md.
struct View {
  Vec3 eye, f, r, u;
  double t, a, w, h;
  View(const Camera& c, double tan_half_fov)
      : eye(c.eye), f(unit(c.look_at - c.eye)), r(unit(cross(f, c.up))), u(cross(r, f)),
        t(tan_half_fov), a(double(c.width) / c.height), w(c.width), h(c.height) {}
  // The point at `depth` along the view direction seen at screen (x, y).
  Vec3 point(double x, double y, double depth) const {
    return eye + depth * (f + ((2 * x / w - 1) * t * a) * r + ((1 - 2 * y / h) * t) * u);
  }
  glm::dvec2 project(const Vec3& p) const {
    const Vec3 q = p - eye;
    const double z = dot(q, f);
    return {w / 2 * (1 + dot(q, r) / (z * t * a)), h / 2 * (1 - dot(q, u) / (z * t))};
  }
};

}  // namespace

GeneratedScene make_subpixel(int triangles, std::uint64_t seed) {
  const Camera cam = camera({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 40);
  const long long n = triangles, W = cam.width, H = cam.height;
  check_count(triangles, int(W * H), "--triangles");
  // A grid of about square cells, at least 1 px, over the whole image.
  long long columns = (long long)std::sqrt(double(n * W / H));
  while (columns * columns * H < n * W) ++columns;
  const long long rows = (n + columns - 1) / columns;
  if (columns > W || rows > H)
    throw InputError("--triangles", "too many to keep 1 px apart on a " + std::to_string(W) + "x" +
                                        std::to_string(H) + " image");
  const double cell_w = double(W) / columns, cell_h = double(H) / rows;
  const View view(cam, det_tan_deg(cam.fov_y_deg / 2));

  Random random(seed);
  std::vector<std::size_t> depth_rank(triangles);  // a seeded permutation: distinct depths
  for (std::size_t i = 0; i < depth_rank.size(); ++i) {
    const std::size_t j = random.below(i + 1);
    depth_rank[i] = depth_rank[j];
    depth_rank[j] = i;
  }
  std::vector<std::vector<Vec3>> specks;
  for (long long k = 0; k < n; ++k) {
    const long long cell = k * (columns * rows) / n;  // spread over all cells
    const double x0 = double(cell % columns) * cell_w, y0 = double(cell / columns) * cell_h;
    const double depth = 1 + 8 * (double(depth_rank[k]) + 0.5) / double(n);  // eye 0, wall 10
    for (int attempt = 0;; ++attempt) {
      if (attempt == 1000) throw std::logic_error("make_subpixel: cannot place a triangle");
      const double size = random.uniform(0.05, 0.18);
      const double cx = random.uniform(x0 + 0.25, x0 + cell_w - 0.25);
      const double cy = random.uniform(y0 + 0.25, y0 + cell_h - 0.25);
      std::vector<Vec3> tri(3);
      for (Vec3& p : tri) {
        const double x = cx + size * (random.uniform() - 0.5);
        const double y = cy + size * (random.uniform() - 0.5);
        p = view.point(x, y, depth * (1 + 1e-4 * (random.uniform() - 0.5)));  // a little tilted
      }
      // Check it against the contract's projection: extent, cell, shape.
      glm::dvec2 lo(1e300), hi(-1e300), q[3];
      for (int c = 0; c < 3; ++c) {
        q[c] = view.project(tri[c]);
        lo = glm::min(lo, q[c]);
        hi = glm::max(hi, q[c]);
      }
      const glm::dvec2 e1 = q[1] - q[0], e2 = q[2] - q[0];
      const double area = std::abs(e1.x * e2.y - e1.y * e2.x) / 2;
      if (hi.x - lo.x >= kSubpixelMaxSize || hi.y - lo.y >= kSubpixelMaxSize || lo.x <= x0 ||
          lo.y <= y0 || hi.x >= x0 + cell_w || hi.y >= y0 + cell_h || area < 0.1 * size * size)
        continue;
      if (dot(cross(tri[1] - tri[0], tri[2] - tri[0]), cam.eye - tri[0]) < 0)
        std::swap(tri[1], tri[2]);  // facing the eye
      specks.push_back(std::move(tri));
      break;
    }
  }

  GeneratedScene s;
  s.camera = cam;
  s.lights = {light({3, 4, 12})};
  s.materials = {material("wall", {0.9, 0.9, 0.9}), material("speck", {0.8, 0.1, 0.05})};
  s.objects.push_back(polygons_object("wall", "wall", {{{-6, -4.5, 0}, {6, -4.5, 0}, {6, 4.5, 0},
                                                        {-6, 4.5, 0}}}));
  s.objects.push_back(polygons_object("specks", "speck", std::move(specks)));
  return s;
}

// ---------------------------------------------------------------------------
// Displaced sphere

GeneratedScene make_sphere(int triangles, std::uint64_t seed) {
  check_count(triangles, kMaxTriangles, "--triangles");
  long long n = 1;  // frequency: each octahedron face becomes n^2 triangles
  while (8 * n * n < triangles) ++n;

  // Radius 1 + 0.1 * a weighted sum of 4 sinusoids of the direction.
  Random random(seed);
  struct Wave {
    Vec3 dir;
    double freq, phase, weight;
  } waves[4];
  double total = 0;
  for (Wave& w : waves) {
    w.dir = random.direction();
    w.freq = random.uniform(2, 6);
    w.phase = random.uniform(0, 2 * kPi);
    w.weight = random.uniform(0.5, 1);
    total += w.weight;
  }
  auto radius = [&](const Vec3& d) {
    double sum = 0;
    for (const Wave& w : waves) sum += w.weight / total * det_sin(w.freq * dot(d, w.dir) + w.phase);
    return 1 + 0.1 * sum;
  };

  // Lattice points (a, b, c), |a| + |b| + |c| = n, shared between faces.
  MeshData mesh;
  std::unordered_map<long long, std::uint32_t> index;
  const long long side = 2 * n + 1;
  auto vertex = [&](long long a, long long b, long long c) {
    const auto [it, fresh] =
        index.try_emplace(((a + n) * side + b + n) * side + c + n, std::uint32_t(mesh.vertices.size()));
    if (fresh) {
      const Vec3 d = unit(Vec3(double(a), double(b), double(c)));
      mesh.vertices.push_back(radius(d) * d);
    }
    return it->second;
  };
  for (int octant = 0; octant < 8; ++octant) {
    const long long sx = octant & 1 ? -1 : 1, sy = octant & 2 ? -1 : 1, sz = octant & 4 ? -1 : 1;
    const bool mirrored = sx * sy * sz < 0;
    // Corners in barycentric steps (i, j, k) toward +x, +y, +z; in the
    // positive octant that order is outward.
    auto triangle = [&](const long long (&p)[3][3]) {
      std::uint32_t v[3];
      for (int c = 0; c < 3; ++c) v[c] = vertex(sx * p[c][0], sy * p[c][1], sz * p[c][2]);
      if (mirrored) std::swap(v[1], v[2]);
      mesh.add_face({v[0], v[1], v[2]});
    };
    for (long long i = 0; i < n; ++i)
      for (long long j = 0; i + j < n; ++j) {
        const long long k = n - 1 - i - j;
        triangle({{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}});
        if (k > 0) triangle({{i + 1, j + 1, k - 1}, {i, j + 1, k}, {i + 1, j, k}});
      }
  }
  double min_y = 0;
  for (const Vec3& p : mesh.vertices) min_y = std::min(min_y, p.y);
  const double lift = 0.02 - min_y;  // just above the floor
  for (Vec3& p : mesh.vertices) p.y += lift;

  GeneratedScene s;
  s.camera = camera({0, lift + 1.4, 4.3}, {0, lift, 0}, {0, 1, 0}, 40);
  s.background = {0.05, 0.05, 0.08};
  s.lights = {light({2.5, lift + 4, 3})};
  s.materials = {material("floor", {0.7, 0.7, 0.7}), material("clay", {0.75, 0.55, 0.45})};
  s.objects.push_back(polygons_object("floor", "floor", {floor_quad(-5, -5, 5, 5)}));
  s.objects.push_back(
      mesh_object("sphere", "clay", std::move(mesh), MeshFormat::ply_binary, Backfaces::culled));
  return s;
}

// ---------------------------------------------------------------------------
// Terrain

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Value noise in [-1, 1]: hashed lattice values, quintic interpolation.
double value_noise(std::uint64_t seed, double x, double z) {
  const double fx = std::floor(x), fz = std::floor(z);
  const auto ix = std::uint64_t(std::int64_t(fx)), iz = std::uint64_t(std::int64_t(fz));
  auto at = [&](std::uint64_t dx, std::uint64_t dz) {
    const std::uint64_t h = splitmix64(seed ^ splitmix64((ix + dx) * 0x632be59bd9b4e019ULL ^ (iz + dz)));
    return double(h >> 11) * 0x1.0p-52 - 1;
  };
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const double u = fade(x - fx), v = fade(z - fz);
  const double a = at(0, 0) + (at(1, 0) - at(0, 0)) * u;
  const double b = at(0, 1) + (at(1, 1) - at(0, 1)) * u;
  return a + (b - a) * v;
}

}  // namespace

GeneratedScene make_terrain(int triangles, std::uint64_t seed) {
  check_count(triangles, kMaxTriangles, "--triangles");
  long long nx = (long long)std::sqrt(triangles / 2.0);
  while (2 * nx * nx < triangles) ++nx;
  const long long nz = (triangles + 2 * nx - 1) / (2 * nx);
  const double cell = 100.0 / double(nx), depth = cell * double(nz);

  Random random(seed);
  std::uint64_t octave_seeds[6];
  for (auto& o : octave_seeds) o = random.bits();
  MeshData mesh;
  double top = -1e300;
  for (long long k = 0; k <= nz; ++k)
    for (long long i = 0; i <= nx; ++i) {
      const double x = double(i) * cell, z = double(k) * cell;
      double h = 0, amplitude = 12, frequency = 1.0 / 25;
      for (std::uint64_t o : octave_seeds) {
        h += amplitude * value_noise(o, x * frequency, z * frequency);
        amplitude /= 2;
        frequency *= 2;
      }
      mesh.vertices.emplace_back(x, h, z);
      top = std::max(top, h);
    }
  auto at = [&](long long i, long long k) { return std::uint32_t(k * (nx + 1) + i); };
  for (long long k = 0; k < nz; ++k)
    for (long long i = 0; i < nx; ++i) {  // normals +y
      mesh.add_face({at(i, k), at(i, k + 1), at(i + 1, k + 1)});
      mesh.add_face({at(i, k), at(i + 1, k + 1), at(i + 1, k)});
    }

  GeneratedScene s;
  s.camera = camera({50, top + 2, -10}, {50, 0, 0.7 * depth}, {0, 1, 0}, 50);
  s.background = {0.6, 0.75, 0.9};
  s.lights = {light({150, 50, -20})};
  s.materials = {material("grass", {0.45, 0.6, 0.35})};
  s.objects.push_back(mesh_object("terrain", "grass", std::move(mesh), MeshFormat::ply_binary,
                                  Backfaces::visible));
  return s;
}

GeneratedScene make_scene(const GeneratorOptions& o) {
  auto triangles = [&](int fallback) { return o.triangles ? o.triangles : fallback; };
  switch (o.kind) {
    case SceneKind::city: return make_city(o.boxes, o.view, o.seed);
    case SceneKind::subpixel: return make_subpixel(triangles(kSubpixelTriangles), o.seed);
    case SceneKind::sphere: return make_sphere(triangles(kSphereTriangles), o.seed);
    case SceneKind::terrain: return make_terrain(triangles(kTerrainTriangles), o.seed);
  }
  throw std::invalid_argument("make_scene: unknown kind");
}

// ---------------------------------------------------------------------------
// Writing

namespace {

// The shortest text that reads back as exactly `v` (std::to_chars defines
// it fully: the same on every machine).
void put(std::string& out, double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

void put(std::string& out, int v) { out += std::to_string(v); }

void put(std::string& out, const Vec3& v) {
  out += '[';
  for (int k = 0; k < 3; ++k) {
    if (k) out += ", ";
    put(out, v[k]);
  }
  out += ']';
}

void put(std::string& out, const std::string& s) {  // a JSON string
  out += '"';
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      out += buf;
    } else {
      out += ch;
    }
  }
  out += '"';
}

// `"key": value` after `separator`.
template <class T>
void field(std::string& out, const char* separator, const char* key, const T& value) {
  out += separator;
  put(out, std::string(key));
  out += ": ";
  put(out, value);
}

const char* extension(MeshFormat f) {
  switch (f) {
    case MeshFormat::obj: return ".obj";
    case MeshFormat::off: return ".off";
    case MeshFormat::ply_ascii:
    case MeshFormat::ply_binary: return ".ply";
    case MeshFormat::stl_ascii:
    case MeshFormat::stl_binary: return ".stl";
  }
  return "";
}


}  // namespace

std::string scene_json(const GeneratedScene& s, const std::vector<std::string>& mesh_names) {
  const Camera& c = s.camera;
  std::string out = "{\n";
  field(out, "  \"camera\": {", "eye", c.eye);
  field(out, ", ", "look_at", c.look_at);
  field(out, ", ", "up", c.up);
  if (c.orthographic) {
    field(out, ", ", "projection", std::string("orthographic"));
    field(out, ", ", "view_height", c.view_height);
  } else {
    field(out, ", ", "fov_y_deg", c.fov_y_deg);
  }
  field(out, ",\n             ", "width", c.width);
  field(out, ", ", "height", c.height);
  field(out, ", ", "near", c.near);
  out += "},\n";
  field(out, "  ", "background", s.background);
  out += ",\n  \"lights\": [";
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    out += i ? ",\n    {" : "\n    {";
    field(out, "", "type", std::string("point"));
    field(out, ", ", "position", s.lights[i].position);
    field(out, ", ", "color", s.lights[i].color);
    field(out, ", ", "intensity", s.lights[i].intensity);
    out += '}';
  }
  out += "\n  ],\n  \"materials\": {";
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    const Material& m = s.materials[i];
    out += i ? ",\n    " : "\n    ";
    put(out, m.name);
    field(out, ": {", "color", m.color);
    if (m.reflect != 0) field(out, ", ", "reflect", m.reflect);
    if (m.transmit != 0) field(out, ", ", "transmit", m.transmit);
    if (m.ior != 1) field(out, ", ", "ior", m.ior);
    out += '}';
  }
  out += "\n  },\n  \"objects\": [";
  std::size_t meshes = 0;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const GeneratedObject& o = s.objects[i];
    field(out, i ? ",\n    {" : "\n    {", "name", o.name);
    field(out, ", ", "material", o.material);
    if (o.backfaces == Backfaces::culled) field(out, ", ", "backfaces", std::string("culled"));
    if (!o.polygons.empty()) {
      out += ", \"polygons\": [";
      for (std::size_t p = 0; p < o.polygons.size(); ++p) {
        out += p ? ",\n      [" : "\n      [";
        for (std::size_t k = 0; k < o.polygons[p].size(); ++k) {
          if (k) out += ", ";
          put(out, o.polygons[p][k]);
        }
        out += ']';
      }
      out += "\n    ]}";
    } else {
      if (meshes == mesh_names.size()) throw std::invalid_argument("scene_json: a mesh name is missing");
      field(out, ", ", "mesh", mesh_names[meshes++]);
      out += '}';
    }
  }
  out += "\n  ]\n}\n";
  return out;
}

namespace {

// The folder of the scene file, which must exist.
fs::path output_folder(const std::string& json_path) {
  const fs::path json(json_path);
  if (json.extension() != ".json") throw InputError(json_path, "the scene file name must end in .json");
  const fs::path dir = json.parent_path().empty() ? fs::path(".") : json.parent_path();
  if (!fs::is_directory(dir)) throw InputError(json_path, "no folder " + dir.string());
  return dir;
}

}  // namespace

std::vector<std::string> write_scene(const GeneratedScene& s, const std::string& json_path) {
  const fs::path json(json_path), dir = output_folder(json_path);
  const std::string stem = json.stem().string();

  std::size_t mesh_count = 0;
  for (const auto& o : s.objects) mesh_count += o.polygons.empty();
  std::vector<std::string> mesh_names;
  for (const auto& o : s.objects)
    if (o.polygons.empty())
      mesh_names.push_back(stem + (mesh_count > 1 ? "-" + o.name : "") + extension(o.mesh_format));

  // JSON last: once it is there, so are its meshes.
  std::vector<OutputFile> files;
  std::size_t m = 0;
  for (const auto& o : s.objects)
    if (o.polygons.empty()) {
      files.push_back({(dir / mesh_names[m++]).string(), [&o](std::ostream& out) {
                         const std::string data = mesh_bytes(o.mesh, o.mesh_format);
                         out.write(data.data(), std::streamsize(data.size()));
                       }});
    }
  files.push_back({json.string(), [&](std::ostream& out) { out << scene_json(s, mesh_names); }});
  write_files_atomically(files);
  std::vector<std::string> written{json.string()};
  for (std::size_t i = 0; i + 1 < files.size(); ++i) written.push_back(files[i].path);
  return written;
}

std::vector<std::string> generate_scene(const GeneratorOptions& options, const std::string& json_path) {
  output_folder(json_path);  // before the work
  return write_scene(make_scene(options), json_path);
}

}  // namespace faisceau
