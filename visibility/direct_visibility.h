// Direct visibility (thesis §4.2.1.1): the exact image
// map of what the eye sees, built front to back with beams.
//
// 1. Candidates: faces the `backfaces` rule keeps, cut by the near plane
//    and projected (exactly) onto the screen; what falls off the screen is
//    culled by the primary beam.
// 2. Faces in order of their nearest vertex.
// 3. The first face P1 gets its beam; every candidate whose projection may
//    overlap P1's is classified against it: those inside the beam and
//    behind P1 are hidden (removed); one in front of P1 is swapped with it.
//    A swap back to a face already in the chain is a cyclic overlap (or an
//    interpenetration): it is broken by painting, which splits along the
//    exact line of equal depth.
// 4. P1 is painted into the image map: its projection cuts the map and
//    corefines with it, each part keeping the nearer face.
// 5. Algorithm 4-1's effects (thesis §4.2.1.3): every mirror or glass
//    piece that shows gets a secondary view, the same steps with a virtual
//    camera beyond its plane, painted over its label only (to
//    render.max_depth); then the shadows of every light on every face some
//    path meets (visibility/shadows.h), painted over that face's labels.
//    Labels are paths (visibility/labels.h).
#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "gmap/image_map.h"
#include "gmap/map_data.h"
#include "gmap/scene.h"
#include "gmap/scene_map.h"
#include "visibility/kernel.h"
#include "visibility/labels.h"
#include "visibility/shadows.h"

namespace faisceau {

struct VisibilityStats {
  std::size_t faces = 0;              // scene faces
  std::size_t backfaces = 0;          // dropped by the backfaces rule or seen edge-on
  std::size_t culled_by_frustum = 0;  // nothing in front of the near plane and on screen
  std::size_t pieces = 0;             // convex pieces painted or culled
  std::size_t beams_built = 0;
  std::size_t faces_classified = 0;
  std::size_t culled_by_beams = 0;    // hidden: inside a beam, behind its face
  std::size_t culled_by_coverage = 0; // hidden: behind what the map already shows in every cell it meets
  std::size_t swaps = 0;
  std::size_t cycles = 0;             // swap chains closed on themselves
  std::size_t painted = 0;
  std::size_t views = 0;              // the eye's, and one per mirror or refracting piece followed
  double seconds_prepare = 0, seconds_order = 0, seconds_paint = 0, seconds_shadows = 0, seconds_output = 0;

  std::vector<std::pair<std::string, double>> as_list(const ImageMap::Counters& map) const;
};

struct DirectVisibility {
  DirectVisibility(ImageMap m, LabelTable l) : map(std::move(m)), labels(std::move(l)) {}
  ImageMap map;        // labels: LabelTable's, or ImageMap::kBackground
  LabelTable labels;   // label f < faces: face f seen by the eye
  VisibilityStats stats;
  ShadowStats shadow;
  std::set<int> followed;       // labels whose secondary view was computed
  std::set<int> untransmitted;  // labels that reflect and transmit: the transmitted branch is not followed
  Kernel kernel = Kernel::exact;  // the constructions' (visibility/kernel.h)
  bool shadows = true;            // computed: paths carry `lit`
  double crease_angle = kDefaultCreaseAngle;  // degrees, for the edges' kinds
};

// What to compute, and how.
struct VisibilityOptions {
  VisibilityOptions(Kernel k = Kernel::exact) : kernel(k) {}  // implicit: a kernel alone is options
  Kernel kernel;        // fast is outside the contract (visibility/kernel.h)
  bool quiet = true;    // else long runs show progress on stderr (gmap/progress.h): each view's pieces, then shadows
  bool shadows = true;  // false: no shadow is computed, and paths have no `lit` (docs/map-format.md)
  int threads = 1;      // the map does not depend on it
  double crease_angle = kDefaultCreaseAngle;  // degrees (visibility/visible_edges.h)
};

DirectVisibility compute_direct_visibility(const SceneMap& scene, int width, int height,
                                           const VisibilityOptions& options = {});

// The screen area (px²) where the eye sees each source face directly (by
// source index), from the exact map: a face seen only in slivers thinner
// than the written map's grid keeps its area (docs/cli.md, `visible`).
std::vector<double> direct_areas(const Scene& scene, const DirectVisibility& visibility);

// The map file's content: the exact map's regions merged by path, snap
// rounded to doubles (a grid of 2^-32 px, so that the written map is valid
// whatever slivers the exact one has), carried into the image 2-G-map, and
// read back from its 2-cells; visible edges with their kinds.
MapData direct_map_data(const SceneMap& scene, DirectVisibility& visibility, int width, int height);

}  // namespace faisceau
