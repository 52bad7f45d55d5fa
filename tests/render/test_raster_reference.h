// An independent reference for the raster tests: the box-filtered flat
// picture of a map by clipping every ring to every pixel square
// (Sutherland–Hodgman, double precision), and small map builders.
#pragma once

#include <string>
#include <vector>

#include "gmap/map_data.h"
#include "render/image.h"
#include "render/raster.h"

namespace faisceau::test {

// Signed area of ring ∩ [x0, x1] x [y0, y1] (the ring's orientation kept).
double clipped_area(const Ring& ring, double x0, double y0, double x1, double y1);

// Σ area(region ∩ cell) / area(cell) · color for every output cell of `frame`.
Image reference_raster(const MapData& map, const RasterFrame& frame);

// A map of `w` x `h` with these regions, ids in order.
MapData map_of(int w, int h, std::vector<Region> regions);
Region region_of(std::vector<Ring> rings, glm::dvec3 color);
Ring rect(double x0, double y0, double x1, double y1);  // positive area, y down
Ring reversed(Ring r);

// A partition of [0, w] x [0, h] into triangles over a jittered grid of
// `cells` x `cells` quads (seeded), each triangle its own colour.
MapData jittered_partition(int w, int h, int cells, unsigned seed);

// The map `faisceau map` writes for a data scene at this size (made once
// per test program).
MapData data_scene_map(const std::string& scene, const std::string& size);

}  // namespace faisceau::test
