// The reference ray tracer (docs/cli.md, docs/scene-format.md): Whitted's
// ray tracer [WHIT 80] with shadows, mirrors and true (Snell) refraction,
// on Embree, with every visibility decision re-checked in double precision.
//
// Embree finds candidate hits in single precision on the faces'
// triangulations. Each candidate is then judged in double against its
// scene face's plane: the near plane (primary sight lines only), the
// `backfaces: culled` rule (all sight lines), and the tie rule (hits within
// 1e-12 × the nearest hit's distance are tied; the lowest source face index
// wins). Embree's float coordinates are relative to the centre of the
// scene's bounding box and every ray starts at the box, so rounding is
// relative to the scene's size, not to its distance from the origin.
//
// Where it cannot be a reference: whether a sight line passes inside or
// outside a triangle is Embree's float decision, so near a face's edge (within
// about 1e-7 of the scene's size, more at grazing angles) the answer may be
// wrong; and faces closer than 2^-32 × the scene's largest coordinate to a
// shading point neither shadow it nor are met by the secondary sight lines
// leaving it (which also means a scene very far from the origin compared
// with its size loses contact shadows).
//
// CSG objects (docs/scene-format.md) are traced on their true surfaces
// (render/csg_trace.h), not on the tessellation the exact map uses: the
// nearest of Embree's hit and theirs wins, a CSG hit tying as its object's
// first source face; they block shadow rays, and shading uses the true
// normal. `seen` marks no CSG face (their tessellated faces are never hit).
//
// Shading is render/shading.h's model at every hit (flat: the first hit's
// material colour), with render/light_fraction.h's lit fraction: shadow
// rays to a point light, stratified over a spherical light's disc. Refraction follows Snell's law with the contract's
// orientation (entering against the face's normal: 1 → ior; leaving along
// it: ior → 1); under total internal reflection the transmitted share
// follows the mirror direction. Both count as one secondary sight line.
//
// A scene pays only for what it uses: shadow rays only toward lights on the
// viewed side of a face, secondary rays only from faces that reflect or
// transmit, none of either with flat shading.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "gmap/scene.h"
#include "render/image.h"
#include "render/shading.h"

namespace faisceau {

class Progress;

struct RaytraceSettings {
  int width = 0, height = 0;  // the image size; 0: the camera's
  int spp = 1;                // k × k jittered strata per pixel, k = ⌈√spp⌉
  std::uint64_t seed = 0;     // the jitter: same seed, same image, any thread count
  int threads = 0;            // 0: every core this process may use (available_threads)
  int light_samples = 16;     // per spherical light and shading point: k × k strata, k = ⌈√N⌉
  bool shadows = true;        // false: every light unoccluded (--no-shadows), no shadow rays
  Progress* progress = nullptr;  // if given, counts the finished rows (of `height`)
};

struct RaytraceCounts {
  std::uint64_t primary = 0, shadow = 0, secondary = 0;
};

struct RaytraceResult {
  Image image;
  std::vector<bool> seen;  // per source face index: the first hit of some primary sample
  RaytraceCounts rays;
};

// One step of what a sight line met, as RayTracer::Caster records it,
// from the eye outwards in the order the tracer follows them (a face that
// reflects and transmits: its reflected branch first): the scene face
// (index into Scene::faces; -1: the line left the scene), the secondary
// sight lines followed before it (0: from the eye), the point, and which
// lights reach it (lit shading).
struct PathVertex {
  int face = -1;
  int depth = 0;
  glm::dvec3 point{0};
  std::uint64_t lit = 0;       // bit l: light l < 64 reaches the point (some of it: a spherical light)
  std::uint64_t lit_more = 0;  // a hash of the lights from 64 on that reach it and of lit fractions (0: none)
};

class RayTracer {
 public:
  // Triangulates the scene's faces and builds Embree's BVH; `mode` is what
  // render() draws (lit also prepares the smooth normals of mesh faces).
  // The scene's max_depth is the depth limit.
  RayTracer(const Scene& scene, ShadingMode mode);
  ~RayTracer();
  RayTracer(const RayTracer&) = delete;
  RayTracer& operator=(const RayTracer&) = delete;

  // Throws InputError ("--spp", "--light-samples") on bad settings.
  RaytraceResult render(const RaytraceSettings& settings) const;

  // Whether a face meets the segment from `from`, a point of scene face
  // `face` (Scene::faces index), to `to` — every face blocks, as for shadow
  // rays, except those within the shadow rays' clearance of either end.
  // For radiosity's visibility rays; safe from several threads.
  bool segment_blocked(const glm::dvec3& from, int face, const glm::dvec3& to) const;

  // Sight lines one at a time, for one thread: what the beam tracer
  // (render/beam_tracer.h) casts its corner and centre rays with.
  // `shadows` and `light_samples` as in RaytraceSettings.
  class Caster {
   public:
    Caster(const RayTracer& tracer, bool shadows, int light_samples);
    ~Caster();
    // The colour seen through screen point s of a width × height image
    // (as render() samples it); `key`, unique to the point, seeds its
    // light samples (the same key, the same colour); `path`, if given,
    // gets what the line met.
    glm::dvec3 sample(int width, int height, const glm::dvec2& s, std::uint64_t key, std::vector<PathVertex>* path);
    const RaytraceCounts& rays() const;
    const std::vector<bool>& seen() const;  // per source face index: the first hit of some sample

   private:
    struct State;
    std::unique_ptr<State> state_;
  };

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace faisceau
