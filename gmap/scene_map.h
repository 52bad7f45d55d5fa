// The scene as a 3-dimensional generalized map (CGAL
// Linear_cell_complex_for_generalized_map<3,3>), behind a firewall: this
// header has no CGAL in it; gmap/scene_lcc.h has the map type itself.
//
// Built from a loaded Scene, which it then owns:
// - coincident vertices of an object (equal doubles) are welded;
// - every scene face is its own 2-cell whose attribute gives its scene face,
//   source index, supporting plane and material;
// - faces of one object sharing an edge (its two welded endpoints) are
//   2-sewn when exactly two faces use it; edges used by one face are
//   boundary edges, by three or more non-manifold edges: kept, counted,
//   left unsewn;
// - nothing is 3-sewn: one 3-cell per connected component of an object's
//   faces, its attribute naming the object.
// The topology is computed from construction on, by a worker thread that
// the first query (anything but scene()) waits for; the darts of a 3-cell
// are made when a query first needs them (neighbour() builds the face's
// 3-cell; stats(), volumes() and is_valid() build them all). Queries are
// const but may build: a SceneMap is not to be queried from two threads at
// once.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "gmap/scene.h"

namespace faisceau {

struct SceneMapStats {
  std::size_t darts = 0;
  std::size_t cells[4] = {0, 0, 0, 0};  // 0-cells .. 3-cells of the G-map
  std::size_t edges = 0;                // distinct welded edges of the scene
  std::size_t boundary_edges = 0;       // used by one face
  std::size_t non_manifold_edges = 0;   // used by three faces or more
  std::size_t boundary_loops = 0;       // cycles of boundary edges
};

// Counts for one 3-cell (connected component of an object's faces).
struct SceneVolume {
  int object = 0;
  std::size_t vertices = 0, edges = 0, faces = 0, boundary_edges = 0;
  long euler() const { return long(vertices) - long(edges) + long(faces); }
};

class SceneMap {
 public:
  explicit SceneMap(Scene scene);  // the map owns the scene
  ~SceneMap();
  SceneMap(SceneMap&&) noexcept;
  SceneMap& operator=(SceneMap&&) noexcept;

  const Scene& scene() const;
  SceneMapStats stats() const;
  std::vector<SceneVolume> volumes() const;

  // CGAL's is_valid() plus our invariants; each broken one is a line in
  // `problems` (if given).
  bool is_valid(std::vector<std::string>* problems = nullptr) const;

  // The time the topology took on its worker thread (beside the caller).
  double topology_seconds() const;

  // Volumes (3-cells) in all, and how many have their darts made so far.
  std::size_t volume_count() const;
  std::size_t volumes_built() const;

  // The welded vertex at corner k of scene face f.
  std::uint32_t vertex(int face, std::uint32_t k) const;
  // The scene face across edge k (corner k to k+1) of face f, or -1 on a
  // boundary or non-manifold edge.
  int neighbour(int face, std::uint32_t k) const;
  // Whether that face runs along the edge the other way (their corner
  // orders, so their right-hand normals, agree); false where there is none.
  bool orientations_agree(int face, std::uint32_t k) const;

  // Is face f's volume a closed solid -- every edge sewn to exactly one
  // other face, in the opposite direction, and the faces' normals
  // (right-hand rule) pointing out (its signed volume, bounded in doubles,
  // positive) -- and is `point` outside its bounding box? Then the
  // winding number is 0 at `point` and nowhere negative on a solid that
  // does not turn itself inside out, so a segment from `point` that
  // crosses a face seen from behind also crosses one seen from the front:
  // for light, the faces of such a solid that turn their back to it block
  // nothing the others do not already block.
  bool solid_around(int face, const Vec3& point) const;

 private:
  struct Impl;  // gmap/scene_lcc.h
  std::unique_ptr<Impl> impl_;
};

}  // namespace faisceau
