#include "render/raytracer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "gmap/parallel.h"
#include "gmap/polygon.h"
#include "gmap/progress.h"
#include "render/csg_trace.h"
#include "render/light_fraction.h"

namespace faisceau {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The contract's tie tolerance for checkers in floating point (relative to
// the nearest hit's distance).
constexpr double kTie = 1e-12;
// The largest --spp and --light-samples: 1024 × 1024 strata.
constexpr int kMaxSpp = 1 << 20;

// k for k × k strata of n samples: ⌈√n⌉.
int strata(int n) {
  int k = 1;
  while (k * k < n) ++k;
  return k;
}

// The strata of --light-samples N; throws InputError outside 1 to kMaxSpp.
int light_strata(int light_samples) {
  if (light_samples < 1 || light_samples > kMaxSpp)
    throw InputError("--light-samples", "must be between 1 and " + std::to_string(kMaxSpp));
  return strata(light_samples);
}

// A candidate hit, judged in double: the parameter on the sight line, the
// scene face, or a CSG object's true surface.
struct Hit {
  double t = kInf;
  int face = -1;    // index into Scene::faces
  int csg = -1;     // or a CSG object (Scene::objects), with its unit outward normal
  glm::dvec3 normal{0};
};

// SplitMix64's output function (Steele, Lea and Flood 2014): fully
// specified, so the jitter is the same on every machine.
std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// One pixel's jitter: SplitMix64 seeded from the pixel index, the seed and
// the stream (0: sample positions, 1: light samples, so that positions do
// not depend on the lights).
struct Jitter {
  std::uint64_t state;
  Jitter(std::uint64_t seed, std::uint64_t pixel, std::uint64_t stream = 0)
      : state(mix(seed + mix(pixel + 1) + stream * 0x9e3779b97f4a7c15ULL)) {}
  double uniform() {  // in [0, 1)
    state += 0x9e3779b97f4a7c15ULL;
    return double(mix(state) >> 11) * 0x1p-53;
  }
};

// Snell's law at `at`, with the contract's orientation: entering against
// the face's normal (1 → ior), leaving along it (ior → 1). Total internal
// reflection follows the mirror direction.
SightLine snell_refracted(const SightLine& line, const ShadingFace& face, const glm::dvec3& at) {
  const glm::dvec3 d = glm::normalize(line.direction);
  glm::dvec3 n = face.normal;
  double cos_in = -glm::dot(d, n), eta = 1 / face.ior;
  if (cos_in < 0) {
    n = -n;
    cos_in = -cos_in;
    eta = face.ior;
  }
  const double k = 1 - eta * eta * (1 - cos_in * cos_in);
  if (k < 0) return reflected(line, face, at);
  return {at, eta * d + (eta * cos_in - std::sqrt(k)) * n};
}

const char* embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
    default: return "unknown error";
  }
}

}  // namespace

struct RayTracer::Impl {
  // A scene face as the tracer judges it.
  struct TraceFace {
    ShadingFace shading;
    bool culled = false;
  };

  // One ray query. Embree hands the context's address back to the filter,
  // which finds the rest of the query behind it.
  struct Query {
    RTCIntersectContext context;  // first member
    const Impl* tracer = nullptr;
    glm::dvec3 origin{0}, direction{0};
    double t_lo = 0, t_hi = kInf;  // the part of the line that counts, in double
    int skip = -1;                 // the face the line leaves: a line leaving a plane never meets it again
    bool sight = true;             // a sight line (backface rule) or a shadow ray (every face blocks)
    // Nearest-hit queries: every admitted candidate, and the least t so far.
    std::vector<Hit>* candidates = nullptr;
    double t_min = kInf;
    double start = 0, pad = 0;  // Embree's ray starts at origin + start·direction; `slack` in t
  };

  // What each thread keeps apart.
  // One per thread, each on cache lines of its own (it is written at every ray).
  struct alignas(64) Worker {
    std::vector<Hit> candidates;
    std::vector<double> lit;
    std::vector<bool> seen;
    RaytraceCounts rays;
    Jitter jitter{0, 0};        // the current pixel's sample positions
    Jitter light_jitter{0, 0};  // and its light samples, in order
    int light_strata = 1;  // k of the k × k light samples
    bool shadows = true;
    std::vector<PathVertex>* path = nullptr;  // if set, radiance() records what it meets
    bool ready = false;                       // set up by its thread (RayTracer::render)
  };

  ShadingMode mode = ShadingMode::lit;
  RTCDevice device = nullptr;
  RTCScene rtc = nullptr;
  std::vector<int> triangle_face;  // Embree primID -> scene face
  std::vector<TraceFace> faces;
  // CSG objects on their true surfaces (their tessellated faces are not in
  // Embree): a CSG hit ties as its object's first source face.
  CsgSceneTracer csg;
  std::vector<ShadingFace> csg_material;  // per scene object (CSG ones): material, first source face
  ShadingCamera camera;
  std::vector<ShadingLight> lights;
  std::vector<double> light_radius;  // per light: 0 for a point light
  double near = 0;
  int width = 0, height = 0, source_count = 0, max_depth = 0;
  glm::dvec3 background{0};
  glm::dvec3 center{0}, box_lo{0}, box_hi{0};  // the box widened by `slack`
  // How far Embree's float hit may lie from the double one along a ray:
  // coordinates relative to the box centre round within 2^-24 of the box's
  // diagonal; 2^-12 leaves 2^12 for Embree's arithmetic and grazing angles.
  double slack = 0;
  // How far from its start a secondary or shadow ray must meet a face:
  // the start point and the planes round within 2^-52 of the largest
  // coordinate; 2^-32 of it keeps faces through the point (coplanar
  // neighbours, faces sharing an edge) from casting acne on it.
  double clearance = 0;

  Impl(const Scene& scene, ShadingMode mode);
  ~Impl() {
    if (rtc) rtcReleaseScene(rtc);
    if (device) rtcReleaseDevice(device);
  }

  void check_device(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree: ") + what + ": " + embree_error_name(e));
  }

  Query query(const glm::dvec3& origin, const glm::dvec3& direction, double t_lo, double t_hi, int skip,
              bool sight) const {
    Query q;
    rtcInitIntersectContext(&q.context);
    q.context.filter = &Impl::filter;
    q.tracer = this;
    q.origin = origin, q.direction = direction;
    q.t_lo = t_lo, q.t_hi = t_hi;
    q.skip = skip, q.sight = sight;
    return q;
  }

  // The contract's rules on one candidate, in double; `t` its parameter.
  bool admits(const Query& q, int face, double& t) const {
    if (face == q.skip) return false;
    const ShadingFace& f = faces[std::size_t(face)].shading;
    const double along = glm::dot(f.normal, q.direction);
    if (along == 0 || (q.sight && along > 0 && faces[std::size_t(face)].culled)) return false;
    t = (f.offset - glm::dot(f.normal, q.origin)) / along;
    return t >= q.t_lo && t <= q.t_hi;
  }

  // Embree calls this for every candidate it finds, the ray's tfar set to
  // the candidate's float distance. A shadow ray stops at the first
  // admitted candidate. A nearest-hit query records every admitted
  // candidate and keeps Embree looking up to `slack` past the nearest one so
  // far in double: on a new nearest it accepts the hit and raises tfar to
  // there; otherwise it rejects it and Embree puts back the previous tfar.
  // (Embree 3.13's traversal reads tfar back after each call; its manual
  // promises only that lowering it works. The tie tests fail if raising
  // does not.)
  static void filter(const RTCFilterFunctionNArguments* args) {
    Query& q = *reinterpret_cast<Query*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
      if (args->valid[i] == 0) continue;
      const int face = q.tracer->triangle_face[RTCHitN_primID(args->hit, args->N, i)];
      double t = 0;
      if (!q.tracer->admits(q, face, t)) {
        args->valid[i] = 0;
      } else if (q.candidates) {
        q.candidates->push_back({t, face});
        if (t < q.t_min) {
          q.t_min = t;
          RTCRayN_tfar(args->ray, args->N, i) = float(t - q.start + q.pad);
        } else {
          args->valid[i] = 0;
        }
      }
    }
  }

  // The part [lo, hi] of the query's line inside the box, as an Embree
  // ray starting at the box (so its float origin is within the box's size
  // of the centre); false when the line misses the box.
  bool embree_ray(Query& q, double lo, double hi, RTCRay& ray) const {
    if (triangle_face.empty()) return false;
    for (int k = 0; k < 3; ++k) {
      const double o = q.origin[k], d = q.direction[k];
      if (d == 0) {
        if (o < box_lo[k] || o > box_hi[k]) return false;
        continue;
      }
      double a = (box_lo[k] - o) / d, b = (box_hi[k] - o) / d;
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
    if (!(lo <= hi)) return false;
    const double pad = slack / glm::length(q.direction);
    const double start = lo - pad;
    q.start = start, q.pad = pad;
    const glm::dvec3 o = q.origin + start * q.direction - center;
    ray.org_x = float(o.x), ray.org_y = float(o.y), ray.org_z = float(o.z);
    ray.dir_x = float(q.direction.x), ray.dir_y = float(q.direction.y), ray.dir_z = float(q.direction.z);
    ray.tnear = 0;
    ray.tfar = float(hi - start + pad);
    ray.time = 0;
    ray.mask = ~0u;
    ray.id = 0;
    ray.flags = 0;
    return true;
  }

  // The nearest admitted hit, with the tie rule among the candidates and
  // the CSG objects' nearest.
  Hit nearest(Query& q, std::vector<Hit>& candidates) const {
    Hit best = nearest_face(q, candidates);
    if (csg.empty()) return best;
    const CsgSceneTracer::Hit c = csg.nearest(q.origin, q.direction, q.t_lo, q.t_hi, q.sight);
    if (c.object < 0) return best;
    const int source = csg_material[std::size_t(c.object)].face;
    const bool tied = best.face >= 0 && std::fabs(c.t - best.t) <= kTie * std::fabs(std::min(c.t, best.t));
    if (best.face < 0 || (tied ? source < faces[std::size_t(best.face)].shading.face : c.t < best.t))
      return {c.t, -1, c.object, c.normal};
    return best;
  }

  Hit nearest_face(Query& q, std::vector<Hit>& candidates) const {
    RTCRayHit rh;
    if (!embree_ray(q, q.t_lo, q.t_hi, rh.ray)) return {};
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    candidates.clear();
    q.candidates = &candidates;
    rtcIntersect1(rtc, &q.context, &rh);
    q.candidates = nullptr;
    double t_min = kInf;
    for (const Hit& c : candidates) t_min = std::min(t_min, c.t);
    Hit best;
    int best_source = std::numeric_limits<int>::max();
    for (const Hit& c : candidates) {
      if (c.t - t_min > kTie * std::fabs(t_min)) continue;
      const int source = faces[std::size_t(c.face)].shading.face;
      if (source < best_source || (source == best_source && c.t < best.t)) best = c, best_source = source;
    }
    return best;
  }

  bool blocked(Query& q) const {
    if (!csg.empty() && csg.blocks(q.origin, q.direction, q.t_lo, q.t_hi)) return true;
    RTCRay ray;
    if (!embree_ray(q, q.t_lo, q.t_hi, ray)) return false;
    rtcOccluded1(rtc, &q.context, &ray);
    return ray.tfar == -kInf;  // Embree's mark of an occluded ray
  }

  // Whether the segment from `at` (on scene face `face`, -1 on a CSG
  // surface) to at + to is occluded.
  bool shadowed(Worker& w, const glm::dvec3& at, const glm::dvec3& to, int face) const {
    const double length = glm::length(to);
    if (length == 0) return true;
    ++w.rays.shadow;
    Query q = query(at, to, clearance / length, 1 - clearance / length, face, false);
    return blocked(q);
  }

  // render/light_fraction.h's lit fraction of light l at a point of
  // surface f (scene face `face`, -1 on a CSG surface) seen along `direction`.
  double lit_fraction(Worker& w, const glm::dvec3& at, const glm::dvec3& direction, const ShadingFace& f, int face,
                      std::size_t l) const {
    if (!w.shadows) return 1;
    const double eye_side = -glm::dot(f.normal, direction);
    const glm::dvec3& centre = lights[l].position;
    // The centre's distance from the face's plane, positive on the viewed side.
    const double ahead = (eye_side > 0 ? 1 : -1) * (glm::dot(f.normal, centre) - f.offset);
    if (light_radius[l] == 0) return ahead <= 0 || shadowed(w, at, centre - at, face) ? 0 : 1;
    if (ahead <= -light_radius[l]) return 0;  // the whole sphere behind the plane: no ray
    return sphere_lit_fraction(at, centre, light_radius[l], w.light_strata, [&] { return w.light_jitter.uniform(); },
                               [&](const glm::dvec3& dir, double t) {
                                 const double side = glm::dot(f.normal, dir);  // behind its plane: the face blocks
                                 return side == 0 || (side > 0) != (eye_side > 0) || shadowed(w, at, t * dir, face);
                               });
  }

  // The colour seen along `line` from t_lo on; `depth` secondary sight
  // lines followed so far.
  glm::dvec3 radiance(Worker& w, const SightLine& line, double t_lo, int skip, int depth) const {
    Query q = query(line.origin, line.direction, t_lo, kInf, skip, true);
    const Hit hit = nearest(q, w.candidates);
    if (hit.face < 0 && hit.csg < 0) {
      if (w.path) w.path->push_back({-1, depth});
      return background;
    }
    const glm::dvec3 at = line.origin + hit.t * line.direction;
    ShadingFace surface;  // a CSG hit's: its object's material, the plane tangent at the hit
    if (hit.csg >= 0) {
      surface = csg_material[std::size_t(hit.csg)];
      surface.normal = hit.normal;
      surface.offset = glm::dot(hit.normal, at);
    }
    const ShadingFace& face = hit.csg >= 0 ? surface : faces[std::size_t(hit.face)].shading;
    // (`seen` counts faces: a CSG object's tessellated faces are never hit.)
    if (depth == 0 && hit.face >= 0) w.seen[std::size_t(face.face)] = true;
    // (Paths are recorded for the beam tracer, which takes no CSG scene.)
    const int named = hit.face;
    if (mode == ShadingMode::flat) {
      if (w.path) w.path->push_back({named, depth, at});
      return face.color;
    }
    for (std::size_t l = 0; l < lights.size(); ++l) w.lit[l] = lit_fraction(w, at, line.direction, face, hit.face, l);
    if (w.path) record(w, named, depth, at);
    glm::dvec3 color = local_color(face, at, line.direction, &w.lit, lights);
    if (face.reflect > 0) color += face.reflect * secondary(w, reflected(line, face, at), hit.face, depth);
    if (face.transmit > 0)
      color += face.transmit * secondary(w, snell_refracted(line, face, at), hit.face, depth);
    return color;
  }

  // The path vertex of a lit hit: its lights as bits, those from 64 on
  // and the fractions of partly lit ones hashed.
  static void record(Worker& w, int face, int depth, const glm::dvec3& at) {
    PathVertex v{face, depth, at};
    for (std::size_t l = 0; l < w.lit.size(); ++l) {
      const double lit = w.lit[l];
      if (lit == 0) continue;
      if (l < 64) v.lit |= std::uint64_t(1) << l;
      if (l >= 64 || lit != 1) {
        std::uint64_t bits;
        std::memcpy(&bits, &lit, sizeof bits);
        v.lit_more = mix(v.lit_more + l + mix(bits));
      }
    }
    w.path->push_back(v);
  }

  glm::dvec3 secondary(Worker& w, const SightLine& line, int from, int depth) const {
    if (depth >= max_depth) return glm::dvec3(0);  // the depth limit: black
    ++w.rays.secondary;
    return radiance(w, line, clearance / glm::length(line.direction), from, depth + 1);
  }

  // Sight line through screen point s with the near plane: z >= near.
  glm::dvec3 primary(Worker& w, int W, int H, const glm::dvec2& s) const {
    const SightLine line = sight_line(camera, W, H, s);
    const glm::dvec3& f = camera.f;
    const double t_near = (near - glm::dot(line.origin - camera.eye, f)) / glm::dot(line.direction, f);
    ++w.rays.primary;
    return radiance(w, line, t_near, -1, 0);
  }

  void render_row(Worker& w, const RaytraceSettings& s, int k, int y, Image& image) const {
    for (int x = 0; x < image.width; ++x) {
      const std::uint64_t pixel = std::uint64_t(y) * std::uint64_t(image.width) + std::uint64_t(x);
      w.jitter = Jitter(s.seed, pixel);
      w.light_jitter = Jitter(s.seed, pixel, 1);
      glm::dvec3 sum(0);
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
          const double u = w.jitter.uniform(), v = w.jitter.uniform();
          sum += primary(w, image.width, image.height, {x + (b + u) / k, y + (a + v) / k});
        }
      image.at(x, y) = sum / double(k * k);
    }
  }
};

RayTracer::Impl::Impl(const Scene& scene, ShadingMode shading_mode) : mode(shading_mode), csg(scene) {
  camera = shading_camera(scene.camera);
  for (const auto& l : scene.lights) {
    lights.push_back({l.position, l.color, l.intensity});
    light_radius.push_back(l.radius);
  }
  near = scene.camera.near;
  width = scene.camera.width, height = scene.camera.height;
  source_count = scene.source_count;
  max_depth = scene.max_depth;
  background = scene.background;

  glm::dvec3 lo(kInf), hi(-kInf);
  std::vector<unsigned> triangles;
  std::vector<glm::dvec3> corners;
  // Flat shading needs only the planes and materials, not smooth normals.
  std::vector<ShadingFace> shading;
  if (mode == ShadingMode::lit) shading = shading_faces(scene);
  faces.reserve(scene.faces.size());
  for (std::size_t fi = 0; fi < scene.faces.size(); ++fi) {
    const Face& f = scene.faces[fi];
    faces.push_back({mode == ShadingMode::lit ? std::move(shading[fi]) : shading_face(scene, f),
                     scene.objects[std::size_t(f.object)].backfaces == Backfaces::culled});
    corners.clear();
    for (std::uint32_t c = 0; c < f.corner_count; ++c) {
      corners.push_back(scene.corner(f, c));
      lo = glm::min(lo, corners.back());
      hi = glm::max(hi, corners.back());
    }
    if (scene.objects[std::size_t(f.object)].csg >= 0) continue;  // traced on its true surface
    auto add = [&](const std::array<int, 3>& tri) {
      for (const int c : tri) triangles.push_back(scene.corners[f.first_corner + std::uint32_t(c)]);
      triangle_face.push_back(int(fi));
    };
    if (f.corner_count == 3) add({0, 1, 2});  // most mesh faces: no ear clipping
    else
      for (const auto& tri : triangulate_polygon(corners, f.normal)) add(tri);
  }

  device = rtcNewDevice(nullptr);
  if (!device) throw std::runtime_error(std::string("Embree: cannot create a device: ") +
                                        embree_error_name(rtcGetDeviceError(nullptr)));
  rtc = rtcNewScene(device);
  rtcSetSceneFlags(rtc, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  csg_material.resize(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].csg < 0) continue;
    Face first;  // its material and first source face; the plane is each hit's
    first.source = scene.objects[i].first_source;
    first.object = int(i);
    first.material = scene.objects[i].material;
    csg_material[i] = shading_face(scene, first);
  }
  if (!scene.faces.empty()) {  // every face: CSG objects' tessellations too, near their true surfaces
    center = (lo + hi) / 2.0;
    slack = 0x1p-12 * glm::length(hi - lo);
    const glm::dvec3 magnitude = glm::max(glm::abs(lo), glm::abs(hi));
    clearance = 0x1p-32 * std::max({magnitude.x, magnitude.y, magnitude.z});
    box_lo = lo - slack;
    box_hi = hi + slack;
  }
  if (!triangle_face.empty()) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                                 RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                                 scene.points.size()));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                                   RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                                   triangle_face.size()));
    check_device("geometry buffers");
    for (std::size_t i = 0; i < scene.points.size(); ++i) {
      const glm::dvec3 p = scene.points[i] - center;
      vertices[3 * i] = float(p.x), vertices[3 * i + 1] = float(p.y), vertices[3 * i + 2] = float(p.z);
    }
    std::copy(triangles.begin(), triangles.end(), indices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(rtc, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(rtc);
  check_device("building the BVH");
}

RayTracer::RayTracer(const Scene& scene, ShadingMode mode) : impl_(std::make_unique<Impl>(scene, mode)) {}
RayTracer::~RayTracer() = default;

bool RayTracer::segment_blocked(const glm::dvec3& from, int face, const glm::dvec3& to) const {
  Impl::Worker counts;  // the ray count is not reported here
  return impl_->shadowed(counts, from, to - from, face);
}

struct RayTracer::Caster::State {
  const Impl* tracer;
  Impl::Worker worker;
};

RayTracer::Caster::Caster(const RayTracer& tracer, bool shadows, int light_samples)
    : state_(std::make_unique<State>()) {
  state_->tracer = tracer.impl_.get();
  Impl::Worker& w = state_->worker;
  w.lit.assign(tracer.impl_->lights.size(), 0);
  w.seen.assign(std::size_t(tracer.impl_->source_count), false);
  w.shadows = shadows;
  w.light_strata = light_strata(light_samples);
}
RayTracer::Caster::~Caster() = default;

glm::dvec3 RayTracer::Caster::sample(int width, int height, const glm::dvec2& s, std::uint64_t key,
                                     std::vector<PathVertex>* path) {
  Impl::Worker& w = state_->worker;
  if (path) path->clear();
  w.path = path;
  w.light_jitter = Jitter(0, key, 1);
  const glm::dvec3 color = state_->tracer->primary(w, width, height, s);
  w.path = nullptr;
  return color;
}

const RaytraceCounts& RayTracer::Caster::rays() const { return state_->worker.rays; }
const std::vector<bool>& RayTracer::Caster::seen() const { return state_->worker.seen; }

RaytraceResult RayTracer::render(const RaytraceSettings& s) const {
  if (s.spp < 1 || s.spp > kMaxSpp)
    throw InputError("--spp", "must be between 1 and " + std::to_string(kMaxSpp));
  const int light_k = light_strata(s.light_samples);
  const int W = s.width > 0 ? s.width : impl_->width, H = s.height > 0 ? s.height : impl_->height;
  const int k = strata(s.spp);

  RaytraceResult result;
  result.image = Image(W, H);
  result.seen.assign(std::size_t(impl_->source_count), false);
  const int count = std::max(1, std::min(s.threads > 0 ? s.threads : available_threads(), H));
  std::vector<Impl::Worker> workers(static_cast<std::size_t>(count));
  parallel_for(std::size_t(H), count, [&](std::size_t y, std::size_t worker) {
    Impl::Worker& w = workers[worker];
    if (!w.ready) {  // at its first row: made by its own thread, its memory apart
      w.ready = true;
      w.lit.assign(impl_->lights.size(), 0);
      w.light_strata = light_k;
      w.shadows = s.shadows;
      w.seen.assign(result.seen.size(), false);
    }
    impl_->render_row(w, s, k, int(y), result.image);
    if (s.progress) s.progress->advance();
  });
  for (const auto& w : workers) {
    for (std::size_t i = 0; i < w.seen.size(); ++i)
      if (w.seen[i]) result.seen[i] = true;
    result.rays.primary += w.rays.primary;
    result.rays.shadow += w.rays.shadow;
    result.rays.secondary += w.rays.secondary;
  }
  return result;
}

}  // namespace faisceau
