#include "render/beam_tracer.h"

#include <algorithm>
#include <string>
#include <thread>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "beams/beam.h"
#include "beams/scene_grid.h"
#include "gmap/diagnostics.h"
#include "gmap/parallel.h"
#include "gmap/progress.h"
#include "render/ray_lattice.h"
#include "render/raytracer.h"

namespace faisceau {
namespace {

constexpr int kTile = 16;    // pixels per tile side
constexpr int kMaxSub = 16;  // the finest limit: 16 × 16 sub-pixels
constexpr int kLevels = 12;  // windows nest at most 5 + 4 deep (16 px to 1 px, then 1/16)
constexpr std::size_t kLitBits = 64;  // lights whose shadows beams judge (ChainHit::lit)
constexpr std::uint64_t kCentreKey = std::uint64_t(1) << 63;
constexpr int kUnknown = -2;  // no face proven seen over a window
// A shadow pyramid's candidates come from those of its whole face when
// they are at most this many (filtering them costs about what a sweep
// does at a few hundred), else from a sweep of its own.
constexpr std::size_t kFaceShadowList = 256;

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  std::uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A window: the lattice points [x0, x1] × [y0, y1] and the screen
// rectangle they span; corners in order around it.
struct Window {
  int x0, y0, x1, y1;
  std::array<std::array<int, 2>, 4> corners() const { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}; }
};

// What the tests need of a scene face.
struct FaceInfo {
  FacePlane plane;
  bool convex = true;
  bool unseen = false;   // culled, and the eye on or behind its plane: no primary sight line meets it
  bool reflects = false;  // a mirror (reflect > 0)
};

// Where sight lines come from at a hit of a mirror chain: the eye (a
// point, or orthographic a direction), then its images in the mirrors.
struct Viewer {
  bool parallel = false;
  Vec3 v{0, 0, 0};  // the point, or the direction the lines go
  Viewer mirrored(const Face& mirror) const {
    const double along = glm::dot(mirror.normal, v) - (parallel ? 0 : mirror.offset);
    return {parallel, v - 2 * along * mirror.normal};
  }
  int side(const FacePlane& plane) const { return parallel ? -plane.direction_side(v) : plane.side(v); }
};

}  // namespace

struct BeamTracer::Impl {
  const Scene& scene;
  ShadingMode mode;
  RayTracer tracer;
  SceneGrid grid;
  ShadingCamera camera;
  std::vector<FaceInfo> faces;
  std::vector<Vec3> corner_points;  // every face's corners, contiguous from Face::first_corner
  double sweep_reach = 1;           // tile sweeps: polygon corners at eye + reach·direction, beyond the grid

  Impl(const Scene& s, ShadingMode m);

  const Vec3* corners_of(std::uint32_t f) const { return &corner_points[scene.faces[f].first_corner]; }
  std::uint32_t count_of(std::uint32_t f) const { return scene.faces[f].corner_count; }

  // One render's shared state.
  struct Job {
    const BeamTraceSettings& settings;
    int width, height, sub;
    Image& image;
    RayLattice lattice;
  };

  // What each thread keeps apart.
  struct Worker {
    RayTracer::Caster caster;
    RayLattice::TileStore store;
    FaceMailbox mailbox;
    std::vector<PathVertex> path;
    // Per window level: the faces its side planes keep; per light, its
    // shadow pyramid's candidates, and whether they are for this window.
    std::array<std::vector<std::uint32_t>, kLevels> lists;
    std::array<std::vector<std::vector<std::uint32_t>>, kLevels> shadow;
    std::array<std::vector<char>, kLevels> shadow_ready;
    bool shadows;
    BeamTraceStats stats;
    std::vector<std::uint64_t> cast;
    RayLattice::Cast cast_corner;
    // Per face and light (face · lights + light): what may shadow some point
    // of the face, if at most kFaceShadowList faces (else marked `large`).
    struct FaceShadow {
      bool large = false;
      std::vector<std::uint32_t> faces;
    };
    std::unordered_map<std::uint64_t, FaceShadow> face_shadows;
    // The same for the part of the face the current tile sees (large faces);
    // `large` here: the tile's view of the face's plane is unbounded.
    std::unordered_map<std::uint64_t, FaceShadow> tile_shadows;
    Window tile{0, 0, 0, 0};
    std::vector<std::uint32_t> mirror_list, mirror_shadow;  // beyond the first hit: not inherited

    Worker(const Impl& impl, Job& job);
  };

  SightLine sight(const Job& job, int X, int Y) const {
    return sight_line(camera, job.width, job.height, {double(X) / job.sub, double(Y) / job.sub});
  }
  void cast(Job& job, Worker& w, int X, int Y, CornerRay& ray) const;
  const CornerRay& corner(Job& job, Worker& w, int X, int Y) const {
    return job.lattice.get(w.store, X, Y, w.cast_corner);
  }
  QuadBeam beam_of(const std::array<const CornerRay*, 4>& c) const;

  void tile(Job& job, Worker& w, int tx, int ty) const;
  // `parent`: the window this one is part of (the tile's: itself).
  void window(Job& job, Worker& w, const Window& win, const Window& parent, int level, int proven,
              bool inherit_shadows) const;
  bool sight_uniform(Worker& w, QuadBeam& beam, int face, const std::vector<std::uint32_t>& list) const;
  // Lit: the shadow pyramids at hit j of the corners' chains, then the
  // reflection beams and shadow pyramids along the rest of it.
  bool path_uniform(Job& job, Worker& w, const std::array<const CornerRay*, 4>& c, int level, bool inherit,
                    unsigned new_sides) const;
  bool lights_uniform(Job& job, Worker& w, const std::array<const CornerRay*, 4>& c, int j, const Viewer& viewer,
                      int level, bool inherit, unsigned new_sides) const;
  bool mirror_uniform(Worker& w, const std::array<const CornerRay*, 4>& c, int j, const Viewer& viewer) const;
  void sweep(Worker& w, const ConvexBeam& convex, const QuadBeam& beam, int skip, bool sight,
             std::vector<std::uint32_t>& out) const;
  void keep_inside(Worker& w, const std::vector<std::uint32_t>& in, const QuadBeam& beam, unsigned sides,
                   std::vector<std::uint32_t>& out) const;
  const Worker::FaceShadow& face_shadow(Worker& w, int face, std::size_t light) const;
  const Worker::FaceShadow& tile_shadow(Job& job, Worker& w, int face, std::size_t light) const;
  void paint(Job& job, Worker& w, const Window& win, const std::array<const CornerRay*, 4>& c) const;
  void add(Job& job, const Window& win, const glm::dvec3& color) const;
};

BeamTracer::Impl::Impl(const Scene& s, ShadingMode m) : scene(s), mode(m), tracer(s, m), grid(s) {
  // Beams are swept against planar faces; the corner rays would meet a CSG
  // object's true surface, not its tessellation.
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].csg >= 0)
      throw InputError(scene.path + "#/objects/" + std::to_string(i) + "/csg",
                       "CSG objects are not beam traced yet: use raytrace (true surfaces) or map (tessellated)");
  camera = shading_camera(scene.camera);
  corner_points.resize(scene.corners.size());
  for (std::size_t i = 0; i < scene.corners.size(); ++i) corner_points[i] = scene.points[scene.corners[i]];
  faces.resize(scene.faces.size());
  for (std::size_t i = 0; i < scene.faces.size(); ++i) {
    const Face& f = scene.faces[i];
    FaceInfo& info = faces[i];
    info.plane = FacePlane(scene, f);
    info.convex = convex_polygon(corners_of(std::uint32_t(i)), f.corner_count, f.normal);
    info.reflects = scene.materials[std::size_t(scene.objects[std::size_t(f.object)].material)].reflect > 0;
    if (scene.objects[std::size_t(f.object)].backfaces == Backfaces::culled) {
      const int front = camera.orthographic ? -info.plane.direction_side(camera.f) : info.plane.side(camera.eye);
      info.unseen = front * info.plane.normal_sign() <= 0;
    }
  }
  const GridBox box = grid.bounds();
  sweep_reach = 1 + glm::length(box.hi - box.lo) + glm::length(camera.eye - box.lo);
}

BeamTracer::Impl::Worker::Worker(const Impl& impl, Job& job)
    : caster(impl.tracer, job.settings.shadows, job.settings.light_samples), store(job.lattice.tile_store()),
      mailbox(impl.scene.faces.size()), shadows(job.settings.shadows) {
  for (int l = 0; l < kLevels; ++l) {
    shadow[l].resize(impl.scene.lights.size());
    shadow_ready[l].assign(impl.scene.lights.size(), 0);
  }
  cast_corner = [this, &impl, &job](int X, int Y, CornerRay& ray) { impl.cast(job, *this, X, Y, ray); };
}

void BeamTracer::Impl::cast(Job& job, Worker& w, int X, int Y, CornerRay& ray) const {
  const SightLine line = sight(job, X, Y);
  ray.sight = camera.orthographic ? line.origin : line.direction;
  const std::uint64_t key = std::uint64_t(Y) * std::uint64_t(job.width * job.sub + 1) + std::uint64_t(X);
  ray.color = w.caster.sample(job.width, job.height, {double(X) / job.sub, double(Y) / job.sub}, key, &w.path);
  const PathVertex& first = w.path.front();
  // The tracer records a reflected branch right after its mirror's hit.
  ray.chain_length = 0;
  for (std::size_t k = 0; k < w.path.size() && ray.chain_length < kMirrorChain; ++k) {
    const PathVertex& v = w.path[k];
    if (v.depth != ray.chain_length) break;
    ray.chain[std::size_t(ray.chain_length++)] = {v.point, v.face, v.lit};
    if (v.face < 0 || !faces[std::size_t(v.face)].reflects) break;
  }
  // The rest of the path, and the lights beyond the 64 the beams judge.
  std::uint64_t h = mix(0, first.lit_more);
  for (std::size_t k = 1; k < w.path.size(); ++k) {
    const PathVertex& v = w.path[k];
    h = mix(mix(mix(mix(h, std::uint64_t(std::int64_t(v.face))), std::uint64_t(v.depth)), v.lit), v.lit_more);
  }
  ray.signature = h;
  ++w.stats.corner_rays;
  if (job.settings.record_rays) w.cast.push_back(key);
}

QuadBeam BeamTracer::Impl::beam_of(const std::array<const CornerRay*, 4>& c) const {
  const std::array<Vec3, 4> v = {c[0]->sight, c[1]->sight, c[2]->sight, c[3]->sight};
  return camera.orthographic ? QuadBeam::parallel(v, camera.f) : QuadBeam::from_apex(camera.eye, v);
}

void BeamTracer::Impl::sweep(Worker& w, const ConvexBeam& convex, const QuadBeam& beam, int skip, bool sight,
                             std::vector<std::uint32_t>& out) const {
  ++w.stats.sweeps;
  w.mailbox.clear();
  grid.for_each_cell(convex, [&](std::uint32_t cell) {
    ++w.stats.voxels;
    grid.offer_faces(cell, w.mailbox, [&](std::uint32_t g) {
      if (int(g) == skip) return;
      if (sight && faces[g].unseen) {
        ++w.stats.culled;
        return;
      }
      if (beam.outside_sides(corners_of(g), count_of(g))) {
        ++w.stats.rejections[0];
        return;
      }
      out.push_back(g);
    });
  });
}

void BeamTracer::Impl::keep_inside(Worker& w, const std::vector<std::uint32_t>& in, const QuadBeam& beam,
                                   unsigned sides, std::vector<std::uint32_t>& out) const {
  out.clear();
  for (const std::uint32_t g : in) {
    if (beam.outside_sides(corners_of(g), count_of(g), sides)) ++w.stats.rejections[0];
    else out.push_back(g);
  }
}

const BeamTracer::Impl::Worker::FaceShadow& BeamTracer::Impl::face_shadow(Worker& w, int face,
                                                                           std::size_t light) const {
  const std::uint64_t key = std::uint64_t(face) * scene.lights.size() + light;
  const auto found = w.face_shadows.find(key);
  if (found != w.face_shadows.end()) return found->second;
  Worker::FaceShadow& out = w.face_shadows[key];
  const Vec3& apex = scene.lights[light].position;
  const std::vector<Vec3> polygon(corners_of(std::uint32_t(face)), corners_of(std::uint32_t(face)) + count_of(std::uint32_t(face)));
  // Exact, for a convex face: the faces between the light and it (beams/beam.h).
  const Beam beam(Apex::at(apex), polygon);
  const bool exact = faces[std::size_t(face)].convex && !beam.degenerate();
  ++w.stats.sweeps;
  w.mailbox.clear();
  grid.for_each_cell(ConvexBeam::from_apex(apex, polygon, BeamExtent::front), [&](std::uint32_t cell) {
    ++w.stats.voxels;
    return grid.offer_faces(cell, w.mailbox, [&](std::uint32_t g) {
      if (int(g) == face) return true;
      if (exact) {
        const BeamClass c = beam.classify(corners_of(g), count_of(g));
        if (c.beam == BeamSide::outside || c.depth == DepthSide::back || c.depth == DepthSide::on) return true;
      }
      out.faces.push_back(g);
      out.large = out.faces.size() > kFaceShadowList;
      return !out.large;
    });
  });
  if (out.large) out.faces = {};
  return out;
}

const BeamTracer::Impl::Worker::FaceShadow& BeamTracer::Impl::tile_shadow(Job& job, Worker& w, int face,
                                                                           std::size_t light) const {
  const std::uint64_t key = std::uint64_t(face) * scene.lights.size() + light;
  const auto found = w.tile_shadows.find(key);
  if (found != w.tile_shadows.end()) return found->second;
  Worker::FaceShadow& out = w.tile_shadows[key];
  // Where the tile's corner sight lines, widened by 2^-10 px (more than any
  // rounding of a window's hits), meet the face's plane, as the caster
  // finds hits; the pyramid from the light through there holds each
  // window's pyramid of the tile on that face.
  const Face& f = scene.faces[std::size_t(face)];
  const double margin = 0x1p-10 * job.sub;
  const Window& t = w.tile;
  const std::array<glm::dvec2, 4> corners = {glm::dvec2(t.x0 - margin, t.y0 - margin), glm::dvec2(t.x1 + margin, t.y0 - margin),
                                             glm::dvec2(t.x1 + margin, t.y1 + margin), glm::dvec2(t.x0 - margin, t.y1 + margin)};
  std::array<Vec3, 4> to;
  std::vector<Vec3> base;
  const Vec3& apex = scene.lights[light].position;
  for (int k = 0; k < 4; ++k) {
    const SightLine line = sight_line(camera, job.width, job.height, corners[k] / double(job.sub));
    const double along = glm::dot(f.normal, line.direction);
    const double hit = along == 0 ? -1 : (f.offset - glm::dot(f.normal, line.origin)) / along;
    if (!(hit > 0)) {  // the plane's horizon crosses the tile
      out.large = true;
      return out;
    }
    base.push_back(line.origin + hit * line.direction);
    to[k] = base.back() - apex;
  }
  sweep(w, ConvexBeam::from_apex(apex, base, BeamExtent::front), QuadBeam::from_apex(apex, to), face, false,
        out.faces);
  return out;
}

void BeamTracer::Impl::tile(Job& job, Worker& w, int tx, int ty) const {
  const int sub = job.sub;
  const Window win{tx * kTile * sub, ty * kTile * sub, std::min((tx + 1) * kTile, job.width) * sub,
                   std::min((ty + 1) * kTile, job.height) * sub};
  job.lattice.begin_tile(w.store, win.x0, win.y0);
  w.tile = win;
  w.tile_shadows.clear();
  // The tile's beam to the grid's far end: the sweep's superset of what
  // any of its windows may see.
  std::array<const CornerRay*, 4> c;
  const auto corners = win.corners();
  for (int k = 0; k < 4; ++k) c[k] = &corner(job, w, corners[k][0], corners[k][1]);
  const QuadBeam beam = beam_of(c);
  std::vector<Vec3> polygon;
  for (int k = 0; k < 4; ++k) polygon.push_back(camera.orthographic ? c[k]->sight : camera.eye + sweep_reach * c[k]->sight);
  const ConvexBeam convex = camera.orthographic ? ConvexBeam::along(camera.f, polygon, BeamExtent::whole)
                                                : ConvexBeam::from_apex(camera.eye, polygon, BeamExtent::whole);
  w.lists[0].clear();
  sweep(w, convex, beam, -1, true, w.lists[0]);
  window(job, w, win, win, 0, kUnknown, false);
}

bool BeamTracer::Impl::sight_uniform(Worker& w, QuadBeam& beam, int face, const std::vector<std::uint32_t>& list) const {
  ++w.stats.beam_tests;
  if (face >= 0) {
    const FaceInfo& f = faces[std::size_t(face)];
    if (!beam.close_at(f.plane)) return false;
    if (!f.convex) {  // its own edges must stay out of the beam
      const Vec3* c = corners_of(std::uint32_t(face));
      const std::uint32_t n = count_of(std::uint32_t(face));
      for (std::uint32_t k = 0; k < n; ++k) {
        const Vec3 edge[2] = {c[k], c[(k + 1) % n]};
        if (!beam.outside_sides(edge, 2) && beam.separate(edge, 2, nullptr, false) == Separation::none) return false;
      }
    }
  }
  for (const std::uint32_t g : list) {
    if (int(g) == face) continue;
    const Separation s = beam.separate(corners_of(g), count_of(g), &faces[g].plane, false);
    if (s == Separation::none) return false;
    ++w.stats.rejections[std::size_t(s) - 1];
  }
  return true;
}

bool BeamTracer::Impl::path_uniform(Job& job, Worker& w, const std::array<const CornerRay*, 4>& c, int level,
                                    bool inherit, unsigned new_sides) const {
  Viewer viewer{camera.orthographic, camera.orthographic ? camera.f : camera.eye};
  for (int j = 0; j < c[0]->chain_length; ++j) {
    for (int k = 1; k < 4; ++k)
      if (c[k]->chain_length != c[0]->chain_length || c[k]->chain[j].face != c[0]->chain[j].face) return false;
    const int face = c[0]->chain[j].face;
    if (j > 0) {
      if (!mirror_uniform(w, c, j, viewer)) return false;
      if (face < 0) return true;  // the reflections leave the scene
    }
    if (!lights_uniform(job, w, c, j, viewer, level, inherit && j == 0, new_sides)) return false;
    if (j + 1 < c[0]->chain_length) viewer = viewer.mirrored(scene.faces[std::size_t(face)]);
  }
  return true;
}

bool BeamTracer::Impl::mirror_uniform(Worker& w, const std::array<const CornerRay*, 4>& c, int j,
                                      const Viewer& viewer) const {
  // From the viewer's image through the corners' points on the mirror,
  // opened at the mirror's plane, to the next hits or the grid's end.
  const int mirror = c[0]->chain[j - 1].face, face = c[0]->chain[j].face;
  std::array<Vec3, 4> from, to;
  std::vector<Vec3> polygon(4);
  for (int k = 0; k < 4; ++k) {
    from[k] = c[k]->chain[j - 1].point;
    to[k] = from[k] - viewer.v;
    polygon[k] = face >= 0 ? c[k]->chain[j].point : from[k];
  }
  QuadBeam beam = viewer.parallel ? QuadBeam::parallel(from, viewer.v) : QuadBeam::from_apex(viewer.v, to);
  if (!beam.open_at(faces[std::size_t(mirror)].plane)) return false;
  const BeamExtent extent = face >= 0 ? BeamExtent::front : BeamExtent::whole;
  w.mirror_list.clear();
  sweep(w,
        viewer.parallel ? ConvexBeam::along(viewer.v, polygon, extent) : ConvexBeam::from_apex(viewer.v, polygon, extent),
        beam, -1, false, w.mirror_list);
  return sight_uniform(w, beam, face, w.mirror_list);
}

bool BeamTracer::Impl::lights_uniform(Job& job, Worker& w, const std::array<const CornerRay*, 4>& c, int j,
                                      const Viewer& viewer, int level, bool inherit, unsigned new_sides) const {
  const std::uint64_t lit_bits = c[0]->chain[j].lit;
  for (int k = 1; k < 4; ++k)
    if (c[k]->chain[j].lit != lit_bits) return false;
  if (!w.shadows) return true;
  if (scene.lights.size() > kLitBits) return false;  // beyond what ChainHit::lit holds: rays decide, at the limit
  const int face = c[0]->chain[j].face;
  const FacePlane& plane = faces[std::size_t(face)].plane;
  const int eye_side = viewer.side(plane);
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    const Vec3& light = scene.lights[l].position;
    const bool lit = (lit_bits >> l) & 1;
    if (const double radius = scene.lights[l].radius; radius > 0) {
      // The caster's rule, the same for every point of the face: a sphere
      // wholly behind its plane sends nothing; else a penumbra may fall here.
      const Face& f = scene.faces[std::size_t(face)];
      if (lit || eye_side * (glm::dot(f.normal, light) - f.offset) > -radius) return false;
      continue;
    }
    const int light_side = plane.side(light);
    if (light_side == 0 || light_side != eye_side) {  // behind the face: never lit
      if (lit) return false;
      continue;
    }
    ++w.stats.shadow_beams;
    std::array<Vec3, 4> to;
    std::vector<Vec3> base(4);
    for (int k = 0; k < 4; ++k) base[k] = c[k]->chain[j].point, to[k] = base[k] - light;
    QuadBeam pyramid = QuadBeam::from_apex(light, to);
    if (!pyramid.close_at(plane)) return false;
    // The first hit's candidates are kept for the windows inside this one;
    // a tile's view of a plane is the first hit's only.
    std::vector<std::uint32_t>& list = j == 0 ? w.shadow[level][l] : w.mirror_shadow;
    list.clear();
    if (inherit && w.shadow_ready[level - 1][l]) {
      keep_inside(w, w.shadow[level - 1][l], pyramid, new_sides, list);
    } else if (const Worker::FaceShadow& whole = face_shadow(w, face, l); !whole.large) {
      keep_inside(w, whole.faces, pyramid, 0xF, list);
    } else if (const Worker::FaceShadow* part = j == 0 ? &tile_shadow(job, w, face, l) : nullptr;
               part && !part->large) {
      keep_inside(w, part->faces, pyramid, 0xF, list);
    } else {
      sweep(w, ConvexBeam::from_apex(light, base, BeamExtent::front), pyramid, face, false, list);
    }
    if (j == 0) w.shadow_ready[level][l] = 1;
    if (lit) {  // nothing but the face in the pyramid
      for (const std::uint32_t g : list) {
        const Separation s = pyramid.separate(corners_of(g), count_of(g), &faces[g].plane, true);
        if (s == Separation::none) return false;
        ++w.stats.rejections[std::size_t(s) - 1];
      }
    } else {  // one convex face across all four lines to the light
      const bool hidden = std::any_of(list.begin(), list.end(), [&](std::uint32_t g) {
        if (!faces[g].convex) return false;
        for (int k = 0; k < 4; ++k)
          if (!segment_crosses(base[k], light, corners_of(g), count_of(g), faces[g].plane)) return false;
        return true;
      });
      if (!hidden) return false;
    }
  }
  return true;
}

void BeamTracer::Impl::add(Job& job, const Window& win, const glm::dvec3& color) const {
  const int sub = job.sub;
  if (win.x1 - win.x0 <= sub && win.y1 - win.y0 <= sub) {  // within one pixel: its share of it
    const double share = double((win.x1 - win.x0) * (win.y1 - win.y0)) / double(sub * sub);
    job.image.at(win.x0 / sub, win.y0 / sub) += share * color;
    return;
  }
  for (int y = win.y0 / sub; y < win.y1 / sub; ++y)
    for (int x = win.x0 / sub; x < win.x1 / sub; ++x) job.image.at(x, y) = color;
}

void BeamTracer::Impl::paint(Job& job, Worker& w, const Window& win, const std::array<const CornerRay*, 4>& c) const {
  const int sub = job.sub;
  const bool within_pixel = win.x1 - win.x0 <= sub && win.y1 - win.y0 <= sub;
  if (mode == ShadingMode::flat || within_pixel) {
    add(job, win, (c[0]->color + c[1]->color + c[2]->color + c[3]->color) / 4.0);
    return;
  }
  // Lit, several pixels: each from its own corner rays.
  for (int y = win.y0; y < win.y1; y += sub)
    for (int x = win.x0; x < win.x1; x += sub) {
      const glm::dvec3 sum = corner(job, w, x, y).color + corner(job, w, x + sub, y).color +
                             corner(job, w, x + sub, y + sub).color + corner(job, w, x, y + sub).color;
      job.image.at(x / sub, y / sub) = sum / 4.0;
    }
}

void BeamTracer::Impl::window(Job& job, Worker& w, const Window& win, const Window& parent, int level, int proven,
                              bool inherit_shadows) const {
  ++w.stats.windows;
  const int sub = job.sub;
  std::array<const CornerRay*, 4> c;
  const auto corners = win.corners();
  for (int k = 0; k < 4; ++k) c[k] = &corner(job, w, corners[k][0], corners[k][1]);
  QuadBeam beam = beam_of(c);
  // Side k (from corner k to k + 1: top, right, bottom, left) along the
  // parent's is the parent's plane but for rounding: only the new ones are
  // tried (the lists may keep more faces than they must, never fewer).
  const unsigned new_sides = unsigned(win.y0 != parent.y0) | unsigned(win.x1 != parent.x1) << 1 |
                             unsigned(win.y1 != parent.y1) << 2 | unsigned(win.x0 != parent.x0) << 3;
  if (proven == kUnknown && level > 0) keep_inside(w, w.lists[level - 1], beam, new_sides, w.lists[level]);
  std::fill(w.shadow_ready[level].begin(), w.shadow_ready[level].end(), 0);

  const int face = c[0]->chain[0].face;
  bool same_face = true, same_path = true;
  for (int k = 1; k < 4; ++k) {
    same_face &= c[k]->chain[0].face == face;
    same_path &= c[k]->signature == c[0]->signature;
  }
  // seen: every sight line of the window sees `face` first (proven by an
  // enclosing window, or by this one's beam).
  const bool seen = same_face && (proven == face || (proven == kUnknown && sight_uniform(w, beam, face, w.lists[level])));
  const bool uniform = seen && same_path &&
                       (mode == ShadingMode::flat || face < 0 ||
                        path_uniform(job, w, c, level, inherit_shadows, new_sides));
  if (uniform) {
    ++w.stats.uniform;
    paint(job, w, win, c);
    return;
  }
  if (win.x1 - win.x0 == 1 && win.y1 - win.y0 == 1) {  // the limit: four corners and the centre
    ++w.stats.limit;
    ++w.stats.centre_rays;
    const std::uint64_t key =
        kCentreKey + std::uint64_t(win.y0) * std::uint64_t(job.width * sub + 1) + std::uint64_t(win.x0);
    const glm::dvec3 centre =
        w.caster.sample(job.width, job.height, {(win.x0 + 0.5) / sub, (win.y0 + 0.5) / sub}, key, nullptr);
    if (job.settings.record_rays) w.cast.push_back(key);
    add(job, win, (c[0]->color + c[1]->color + c[2]->color + c[3]->color) / 8.0 + centre / 2.0);
    return;
  }
  // Split: whole pixels while the window is wider or taller than one, then quarters.
  const auto cut = [&](int lo, int hi) {
    const int length = hi - lo;
    if (win.x1 - win.x0 > sub || win.y1 - win.y0 > sub) return length > sub ? lo + length / sub / 2 * sub : -1;
    return lo + length / 2;
  };
  const int cx = cut(win.x0, win.x1), cy = cut(win.y0, win.y1);
  std::array<Window, 4> children;
  int n = 0;
  for (int j = 0; j < (cy < 0 ? 1 : 2); ++j)
    for (int i = 0; i < (cx < 0 ? 1 : 2); ++i)
      children[n++] = {cx < 0 ? win.x0 : i == 0 ? win.x0 : cx, cy < 0 ? win.y0 : j == 0 ? win.y0 : cy,
                       cx < 0 ? win.x1 : i == 0 ? cx : win.x1, cy < 0 ? win.y1 : j == 0 ? cy : win.y1};
  // A proof holds for every part of the window, whatever its corner rays say.
  const int child_proven = proven != kUnknown ? proven : seen ? face : kUnknown;
  for (int k = 0; k < n; ++k) window(job, w, children[k], win, level + 1, child_proven, child_proven != kUnknown);
}

BeamTracer::BeamTracer(const Scene& scene, ShadingMode mode) : impl_(std::make_unique<Impl>(scene, mode)) {}
BeamTracer::~BeamTracer() = default;

void check_max_sub(int max_sub) {
  if (max_sub < 1 || max_sub > kMaxSub || (max_sub & (max_sub - 1)) != 0)
    throw InputError("--max-sub", "must be a power of two from 1 to " + std::to_string(kMaxSub) + ", got " +
                                      std::to_string(max_sub));
}

int BeamTracer::tile_count(int width, int height) { return ((width + kTile - 1) / kTile) * ((height + kTile - 1) / kTile); }

BeamTraceResult BeamTracer::render(const BeamTraceSettings& s) const {
  check_max_sub(s.max_sub);
  const Impl& impl = *impl_;
  const int W = s.width > 0 ? s.width : impl.scene.camera.width;
  const int H = s.height > 0 ? s.height : impl.scene.camera.height;
  BeamTraceResult result;
  result.image = Image(W, H);
  Impl::Job job{s, W, H, s.max_sub, result.image, RayLattice(W, H, s.max_sub, kTile)};
  const int tiles_x = (W + kTile - 1) / kTile, tiles = tiles_x * ((H + kTile - 1) / kTile);
  const int hardware = int(std::max(1u, std::thread::hardware_concurrency()));
  const int count = std::max(1, std::min(s.threads > 0 ? s.threads : hardware, tiles));
  std::vector<std::unique_ptr<Impl::Worker>> workers;
  for (int i = 0; i < count; ++i) workers.push_back(std::make_unique<Impl::Worker>(impl, job));
  parallel_for(std::size_t(tiles), count, [&](std::size_t t, std::size_t worker) {
    impl.tile(job, *workers[worker], int(t) % tiles_x, int(t) / tiles_x);
    if (s.progress) s.progress->advance();
  });

  BeamTraceStats& total = result.stats;
  result.seen.assign(std::size_t(impl.scene.source_count), false);
  for (const auto& w : workers) {
    for (std::size_t f = 0; f < result.seen.size(); ++f)
      if (w->caster.seen()[f]) result.seen[f] = true;
    const BeamTraceStats& a = w->stats;
    total.corner_rays += a.corner_rays, total.centre_rays += a.centre_rays;
    total.windows += a.windows, total.uniform += a.uniform, total.limit += a.limit;
    total.beam_tests += a.beam_tests, total.shadow_beams += a.shadow_beams;
    total.sweeps += a.sweeps, total.voxels += a.voxels, total.culled += a.culled;
    for (int f = 0; f < kSeparationFamilies; ++f) total.rejections[f] += a.rejections[f];
    const RaytraceCounts& rays = w->caster.rays();
    total.shadow_rays += rays.shadow, total.secondary_rays += rays.secondary;
    total.rays_per_thread.push_back(rays.primary);
    result.cast.insert(result.cast.end(), w->cast.begin(), w->cast.end());
  }
  return result;
}

}  // namespace faisceau
