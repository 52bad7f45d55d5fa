// `faisceau check`: is a map file's content a valid image map
// (docs/map-format.md)? Geometry is judged exactly on the file's doubles; see
// map_check.cpp for the method.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gmap/map_data.h"

namespace faisceau {

struct MapCheckReport {
  bool valid = false;                  // no problems
  std::vector<std::string> problems;   // "<where>: <what>", where = /regions/i[/rings/k]...
  std::vector<std::string> warnings;   // do not make the map invalid
  std::size_t problem_count = 0;       // all problems found (problems keeps the first ones)
  double covered_area = 0;             // sum of the regions' signed ring areas, px^2
  double screen_area = 0;              // W * H
  std::size_t regions = 0, rings = 0, vertices = 0;
  // The exact arrangement of every ring edge and the screen border.
  std::size_t arrangement_vertices = 0, arrangement_edges = 0, arrangement_faces = 0;
  // Edges cross somewhere (the map is invalid): the arrangement needed
  // exact constructions; otherwise it holds the map's own points only.
  bool edges_cross = false;
};

// Checks, in this order:
//  - the header: W, H > 0, lights >= 0;
//  - each region: a unique non-negative id; a colour of 3 finite non-negative
//    numbers (the background colour for an empty path); a well-formed path
//    (first event "eye", later ones "reflect"/"refract", face >= 0, object
//    non-empty, `lit` of length `lights` with values in [0, 1], `truncated`
//    only on the last element of a path or transmitted branch, transmitted
//    branches recursively, without "eye");
//  - each ring: >= 3 vertices, no repeated consecutive vertex (last == first
//    included), every vertex in [0, W] x [0, H], nonzero area, positive for
//    the first ring of a region and negative for the others, simple (two of
//    its edges meet only at the vertex they share when consecutive; a ring
//    never touches itself, not even at a vertex);
//  - the rings of a region: holes inside the outer ring and pairwise
//    interior-disjoint, no two rings sharing a piece of edge (they may touch
//    at points);
//  - the partition: every point of the screen is covered by exactly one
//    region (winding number 1 of that region, 0 of the others) and nothing
//    outside the screen is covered;
//  - `edges`, when present: a != b, both in the screen, left/right ids of
//    existing regions.
// Warns (not a problem) when two regions sharing a piece of boundary of
// positive length have the same path.
// At most `max_problems` problems are kept (problem_count counts them all).
MapCheckReport check_map(const MapData& map, std::size_t max_problems = 200);

}  // namespace faisceau
