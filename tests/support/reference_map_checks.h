// Checks of a direct-visibility MapData against the reference ray cast
// (support/reference_ray_cast.h): validity, coverage, labels at interior
// points of every region, visible areas per source face, and comparison of
// two maps region by region.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gmap/map_data.h"
#include "gmap/scene.h"
#include "support/reference_ray_cast.h"
#include "visibility/kernel.h"

namespace faisceau::reference {

// The pipeline under test: the scene's direct-visibility map as written
// (on `threads` threads: the eye's view in tiles from 2 on).
MapData direct_map(const Scene& scene, int width, int height, double* seconds = nullptr,
                   Kernel kernel = Kernel::exact, int threads = 1);

// Loads a scene from JSON text (mesh paths relative to data/scenes); any
// warning is collected in `warnings` when given.
Scene scene_from_json(const std::string& json, std::vector<std::string>* warnings = nullptr);

struct Mismatch {
  int region = 0;
  double x = 0, y = 0;         // the sample point (rounded)
  int expected = -1;           // the region's path[0].face, -1 background
  int found = -1;              // the ray cast
  double boundary_distance = 0;  // px, to the region's own rings
  std::string hits;              // what the sight line meets (far mismatches)
};

struct LabelReport {
  // check_map
  bool valid = false;
  std::size_t problem_count = 0;
  std::vector<std::string> problems;  // the first few
  double covered_area = 0, screen_area = 0;
  // Our own shoelace sums (independent of check_map).
  double own_covered_area = 0;
  // Labels.
  std::size_t regions = 0, centroid_points = 0, random_points = 0;
  std::size_t regions_without_triangles = 0;
  std::vector<Mismatch> far;   // farther than `near_boundary` px inside: real label errors
  std::vector<Mismatch> near;  // within `near_boundary` px of the region's boundary
  std::size_t exact_fallbacks = 0;
  // Per source face (path[0].face): area (px^2), number of regions, total
  // ring length (px) and ring edges.
  std::map<int, double> face_area;
  std::map<int, int> face_regions;
  std::map<int, double> face_perimeter;
  std::map<int, std::size_t> face_edges;
  double background_area = 0;
  int background_regions = 0;

  std::string summary() const;
  std::string mismatch_text(std::size_t max = 10) const;
};

struct LabelOptions {
  std::uint64_t seed = 1;
  int random_per_region = 2;
  double near_boundary = 1e-9;  // px
  // When > 0, at most this many triangle centroids per region (the largest
  // triangles first); 0: every triangle.
  std::size_t max_centroids_per_region = 0;
};

LabelReport check_labels(const MapData& map, const ReferenceRayCast& ray, const LabelOptions& options = {});

// Paths and colours against the scene: one "eye" element naming an existing
// source face, its object and its material's colour (background colour for
// an empty path). Returns the number of bad regions; the first few in `out`.
std::size_t check_paths(const MapData& map, const Scene& scene, std::string* out = nullptr);

// The ray cast at the centres of cells of `cell` px: estimated area per
// source face (-1 background), and the bound the estimate must meet for a
// face with region boundary length L and E ring edges:
// 1.5 L cell + 3 E cell^2 (only cells crossed by that boundary can err).
std::map<int, double> sampled_areas(const ReferenceRayCast& ray, int width, int height, int cell);
double sampled_area_bound(double perimeter, std::size_t edges, int cell);

// Compares two maps of the same image: same regions (sorted by path and
// outer ring), same paths, ring vertices within `tolerance` px. Returns an
// empty string when they agree, else the first difference.
std::string compare_maps(const MapData& a, const MapData& b, double tolerance);

double shoelace(const Ring& ring);

// The written map is snap rounded to a grid of 2^-32 px: every boundary
// point moves by less than a grid pixel, so an area may move by up to its
// perimeter times the spacing. Areas are compared within 1e-9 relative or
// that bound, whichever is larger.
constexpr double kSnapGrid = 0x1p-32;
inline double area_tolerance(double area, double perimeter) {
  const double relative = 1e-9 * (area < 0 ? -area : area), snap = perimeter * kSnapGrid;
  return relative > snap ? relative : snap;
}  // signed, positive for outer rings (y down)

}  // namespace faisceau::reference
