// The reference ray tracer (CONTRACT.md sections 2, 3 and 6): Whitted's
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
// CSG objects (CONTRACT.md section 3) are traced on their true surfaces
// (render/csg_trace.h), not on the tessellation the exact map uses: the
// nearest of Embree's hit and theirs wins, a CSG hit tying as its object's
// first source face; they block shadow rays, and shading uses the true
// normal. `seen` marks no CSG face (their tessellated faces are never hit).
//
// Shading is render/shading.h's model at every hit (flat: the first hit's
// material colour). Refraction follows Snell's law with the contract's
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

#include "gmap/scene.h"
#include "render/image.h"
#include "render/shading.h"

namespace faisceau {

class Progress;

struct RaytraceSettings {
  int width = 0, height = 0;  // the image size; 0: the camera's
  int spp = 1;                // k × k jittered strata per pixel, k = ⌈√spp⌉
  std::uint64_t seed = 0;     // the jitter: same seed, same image, any thread count
  int threads = 0;            // 0: every core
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

class RayTracer {
 public:
  // Triangulates the scene's faces and builds Embree's BVH; `mode` is what
  // render() draws (lit also prepares the smooth normals of mesh faces).
  // The scene's max_depth is the depth limit.
  RayTracer(const Scene& scene, ShadingMode mode);
  ~RayTracer();
  RayTracer(const RayTracer&) = delete;
  RayTracer& operator=(const RayTracer&) = delete;

  // Throws InputError ("--spp", "--size") on bad settings.
  RaytraceResult render(const RaytraceSettings& settings) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace faisceau
