// The kinds of the map's visible edges (docs/map-format.md, `edges`).
#pragma once

#include <optional>
#include <vector>

#include "beams/camera_frame.h"
#include "gmap/map_data.h"
#include "gmap/scene_map.h"

namespace faisceau {

// One labelled edge of the rounded map: labels are scene faces,
// ImageMap::kBackground or ImageMap::kOutside.
struct LabelledEdge {
  glm::dvec2 a, b;
  int left, right;
};

// The kind of each edge, or none for a smooth edge:
// - screen: on the screen border;
// - crease: along a 3D edge the two faces share (2-sewn in the 3-G-map)
//   where their normals (oriented alike) differ by `crease_angle` degrees or
//   more; where they differ by less the edge is smooth: no kind;
// - boundary: along a 3D edge of the nearer face that no other face of its
//   object shares (an open mesh's border, a lone polygon's outline);
// - intersection: elsewhere between two faces (of different source
//   polygons) that meet along the edge, crossing or touching: the edge on
//   the projection of the line where their planes meet, within 1e-3 px;
// - silhouette: anywhere else a face's outline hides what is behind it.
// Which 3D edge an image edge lies on is decided in doubles (its midpoint
// within 1e-6 px of the edge's projection): edge kinds are labels for
// drawing, never used for visibility.
std::vector<std::optional<EdgeKind>> edge_kinds(const SceneMap& scene, const CameraFrame& camera,
                                                const std::vector<LabelledEdge>& edges,
                                                double crease_angle = kDefaultCreaseAngle);

}  // namespace faisceau
