// The pyramidal beam tracer (thesis ch. 2-3; docs/cli.md): beams
// from the eye find where a pixel's content may not be uniform, and rays
// are spent there only.
//
// The image is cut into tiles of 16 × 16 pixels, each tile into windows:
// halves down to pixels, then quarters of pixels down to 1/max_sub of a
// pixel (the limit). Each tile's beam sweeps the scene grid
// (beams/scene_grid.h) once, to the grid's far end, keeping the faces that
// Rule 1 does not show outside its side planes; each window tests what its
// parent kept (beams/quad_beam.h). A window is uniform when
//   - its four corner rays hit the same face F, or all leave the scene, and
//     (lit shading) met the same faces behind F through mirrors and glass
//     and the same lights reach their first hits;
//   - the beam through its corners, closed at F's plane (no hit: open to
//     the grid's far end), holds no other face: each is shown apart by the
//     cap, edge or face family of Rule 1, or is culled and seen from
//     behind; a concave F also has none of its own edges in the beam;
//   - (lit) for each light, the shadow pyramid from the light to the four
//     corner hits holds no face but F (lit), or the four corners are
//     shadowed and one convex face crosses all four lines from them to the
//     light (hidden). A window inside a uniform one inherits its proof and
//     its shadow candidates;
//   - (lit) if F is a mirror, the reflection beam from the eye's image in
//     F's plane through the four corner hits, starting at F's plane and
//     closed at the plane of the face the reflections hit, holds no other
//     face, and the shadow pyramids there are lit or hidden; and so on
//     along the mirrors met, up to three (beyond, and for glass, the corner
//     rays' paths alone decide).
// A uniform window is coloured from its corner rays: flat, F's colour on
// the whole window; lit, each pixel of it the mean of its own four corner
// rays (within a pixel: the window's). A window that is not uniform is
// split; at the limit its colour comes from its four corner rays and its
// centre ray, the centre weighing 1/2 and each corner 1/8 (the thesis
// took the plain mean of the five: for a straight edge across the window
// the coverage this estimates errs by 0.12 RMS, against 0.15 for the mean,
// over 3000 random edges). A pixel is the area-weighted mean of its
// windows (a box filter).
//
// Glass is judged by its corner rays only (their paths), not by the
// thesis's refraction pseudo-beams: a small object seen only through glass
// between four corner rays can be missed. Spherical lights are sampled by
// the caster as in raytrace, but their penumbra is not bounded by beams
// (the thesis's penumbra beams are not written): a window on a face such a
// light reaches is never proven uniform, and goes to rays at the limit.
//
// Rays go through the caster of render/raytracer.h (Embree, every hit
// checked in double); corner rays are shared between neighbouring windows
// at every level, tiles and threads (render/ray_lattice.h): no sight line
// is cast twice, and the image does not depend on the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "beams/quad_beam.h"
#include "gmap/scene.h"
#include "render/image.h"
#include "render/shading.h"

namespace faisceau {

class Progress;

struct BeamTraceSettings {
  int width = 0, height = 0;     // the image size; 0: the camera's
  int max_sub = 8;               // sub-pixels per pixel side at the limit: a power of two, 1 to 16
  int threads = 0;               // 0: every core
  bool shadows = true;           // lit shading: false counts lights as unoccluded
  int light_samples = 16;        // per spherical light and shading point, as RaytraceSettings's
  Progress* progress = nullptr;  // if given, counts the finished tiles
  bool record_rays = false;      // fill BeamTraceResult::cast (tests)
};

struct BeamTraceStats {
  std::uint64_t corner_rays = 0, centre_rays = 0;  // primary sight lines
  std::uint64_t shadow_rays = 0, secondary_rays = 0;
  std::uint64_t windows = 0;       // windows built (each a beam)
  std::uint64_t uniform = 0;       // found uniform
  std::uint64_t limit = 0;         // not uniform at the limit: five rays
  std::uint64_t beam_tests = 0;    // windows whose beam was tested against faces
  std::uint64_t shadow_beams = 0;  // shadow pyramids tested
  std::uint64_t sweeps = 0;        // grid sweeps: tile beams and shadow pyramids
  std::uint64_t voxels = 0;        // cells they visited
  std::uint64_t culled = 0;        // faces dropped as culled and seen from behind
  std::array<std::uint64_t, kSeparationFamilies> rejections{};  // Rule 1 per family: side, cap, edge, face
  std::vector<std::uint64_t> rays_per_thread;                   // primary sight lines each thread cast
};

struct BeamTraceResult {
  Image image;
  BeamTraceStats stats;
  std::vector<bool> seen;  // per source face index: the first hit of some corner or centre ray
  // With record_rays, a key per primary sight line cast, in no order: a
  // corner ray at lattice point (X, Y) (screen point (X, Y) / max_sub) has
  // Y·(W·max_sub + 1) + X; the centre ray of the limit window whose first
  // point is (X, Y) has 2^63 plus that.
  std::vector<std::uint64_t> cast;
};

// InputError ("--max-sub") unless a power of two from 1 to 16.
void check_max_sub(int max_sub);

class BeamTracer {
 public:
  // The tiles of a width x height image (what BeamTraceSettings::progress counts).
  static int tile_count(int width, int height);

  // Builds the ray tracer (its BVH), the scene grid and the faces' planes.
  // `mode` is what render() draws; the scene's max_depth is the depth limit.
  // Throws InputError at the JSON pointer of a CSG object's tree if the
  // scene has one.
  BeamTracer(const Scene& scene, ShadingMode mode);
  ~BeamTracer();
  BeamTracer(const BeamTracer&) = delete;
  BeamTracer& operator=(const BeamTracer&) = delete;

  // Throws InputError ("--max-sub") on a bad setting.
  BeamTraceResult render(const BeamTraceSettings& settings) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace faisceau
