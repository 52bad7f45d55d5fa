// Progressive refinement radiosity [Cohen, Chen, Wallace and Greenberg 1988;
// Wallace, Elmquist and Haines 1989] (thesis ch. 5),
// the `ray` variant of issue 17 item 3, for Lambertian (diffuse) faces.
//
// Each scene face is meshed into small convex patches, two-sided: one patch
// per side, the front (the face's normal, right-hand rule) and the back.
// Emitting materials emit from the front only. Reflectance is the material's
// `color` per channel; `reflect` and `transmit` are ignored (every face is
// diffuse and opaque).
//
// Shooting: the patch with the most unshot power ΔB·A (summed over the
// channels) gives it to every patch j in front of it whose centre sees its
// centre along one ray (visibility: a single centre-to-centre ray, all or
// nothing), with the form factor F_ij estimated by the exact point-to-polygon
// form factor from the shooter's centre to patch j (Lambert's contour
// integral on j clipped to the shooter's hemisphere). j reflects ρ_j·F_ij of
// the power and absorbs the rest; what reaches no patch escapes (to the
// background). The one-ray visibility counts partly hidden receivers whole,
// so the estimates of one shooting may add up to more than 1: they are then
// scaled to sum to 1, so that no power is created.
#pragma once

#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "gmap/scene.h"

namespace faisceau {

struct Patch {
  int face = 0;  // index into Scene::faces
  bool front = true;  // the side of the face's normal
  std::vector<glm::dvec3> corners;  // convex, counter-clockwise seen from the side's normal
  glm::dvec3 centre{0}, normal{0};  // normal: unit, the side's
  double area = 0;
  glm::dvec3 reflectance{0}, emit{0};
};

// Splits every scene face into convex patches of diameter at most `size`
// (scene units, > 0), both sides: a convex quadrilateral into a grid of
// quadrilaterals, any other polygon triangulated (gmap/polygon.h) and each
// triangle into k² similar triangles.
std::vector<Patch> mesh_patches(const Scene& scene, double size);

// The default patch size: 1/10 of the scene's bounding-box diagonal.
double default_patch_size(const Scene& scene);

// The form factor from a differential area at `point` with unit `normal` to
// a planar polygon, the part of it in front of the point's plane: Lambert's
// contour integral (1/2π) Σ γ_k n·(r_k × r_k+1)/|r_k × r_k+1|, exact.
double point_polygon_form_factor(const glm::dvec3& point, const glm::dvec3& normal,
                                 const std::vector<glm::dvec3>& polygon);

// Whether something blocks the segment from `from`, on scene face `face`,
// to `to` (e.g. RayTracer::segment_blocked); called from several threads.
using SegmentBlocked = std::function<bool(const glm::dvec3& from, int face, const glm::dvec3& to)>;

// Powers (radiosity × area, per channel) so far.
struct RadiosityEnergy {
  glm::dvec3 emitted{0};   // Σ E·A
  glm::dvec3 shot{0};      // given away by the shootings
  glm::dvec3 unshot{0};    // Σ ΔB·A, still to shoot
  glm::dvec3 absorbed{0};  // (1 − ρ) of what patches received
  glm::dvec3 escaped{0};   // shot toward no patch
};

class ProgressiveRadiosity {
 public:
  // `threads` as parallel_for's (0: available_threads()); the result does
  // not depend on it.
  ProgressiveRadiosity(std::vector<Patch> patches, SegmentBlocked blocked, int threads = 0);

  // One shooting from the patch with the most unshot power; false (and
  // nothing done) when no patch has any.
  bool shoot();

  const std::vector<Patch>& patches() const { return patches_; }
  const std::vector<glm::dvec3>& radiosity() const { return radiosity_; }  // B per patch
  const RadiosityEnergy& energy() const { return energy_; }
  int shootings() const { return shootings_; }
  long long rays() const { return rays_; }  // visibility rays cast
  // Shootings whose form factors added up to more than 1 and were scaled
  // down (the one-ray visibility's overlap, see above).
  int scaled_shootings() const { return scaled_shootings_; }

  // The form factor estimates from patch `from` to every patch (0 where
  // hidden, behind, or the patch itself), before any scaling; adds the
  // visibility rays cast to `rays` if given.
  std::vector<double> form_factors(std::size_t from, long long* rays = nullptr) const;

 private:
  std::vector<Patch> patches_;
  SegmentBlocked blocked_;
  int threads_ = 0;
  std::vector<glm::dvec3> radiosity_, unshot_;
  RadiosityEnergy energy_;
  int shootings_ = 0;
  long long rays_ = 0;
  int scaled_shootings_ = 0;
};

// Sum of a power's three channels.
inline double total(const glm::dvec3& power) { return power.x + power.y + power.z; }

}  // namespace faisceau
