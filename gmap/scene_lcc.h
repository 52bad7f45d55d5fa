// The CGAL type behind SceneMap. Include only where the G-map itself is
// walked: it pulls CGAL's map templates into the translation unit.
#pragma once

#include <exception>
#include <thread>

#include <CGAL/Cell_attribute.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Linear_cell_complex_for_generalized_map.h>

#include "gmap/scene_map.h"

namespace faisceau {

// 2-cell attribute: which scene face this is, and its geometry.
struct SceneFaceInfo {
  int face = -1;      // index in Scene::faces
  int source = -1;    // source face index
  int material = -1;
  Vec3 normal{0, 0, 0};
  double offset = 0;
};

struct SceneVolumeInfo {
  int object = -1;
};

struct SceneLccItems {
  template <class Refs>
  struct Dart_wrapper {
    // The scene corner the dart starts at (index in Scene::corners).
    typedef std::uint32_t Dart_info;
    typedef CGAL::Cell_attribute_with_point<Refs> Vertex_attribute;
    typedef CGAL::Cell_attribute<Refs, SceneFaceInfo> Face_attribute;
    typedef CGAL::Cell_attribute<Refs, SceneVolumeInfo> Volume_attribute;
    typedef std::tuple<Vertex_attribute, void, Face_attribute, Volume_attribute> Attributes;
  };
};

// Points in Epick: the map stores the scene's doubles as they are; exact
// predicates are evaluated on them where needed.
using SceneLcc = CGAL::Linear_cell_complex_for_generalized_map<
    3, 3, CGAL::Linear_cell_complex_traits<3, CGAL::Epick>, SceneLccItems>;
using SceneDart = SceneLcc::Dart_handle;  // CGAL 5.5 name, hidden here

// The scene's topology (welded vertices, which edge sides are sewn, which
// faces form one volume) is found by a worker thread started with the map
// and joined by the first query; the darts of a volume are made when first
// needed, so that a view that names a few faces of a big scene pays for
// their volumes only.
struct SceneMap::Impl {
  ~Impl();
  Scene scene;  // read by both threads, written by neither
  std::vector<std::uint32_t> welded;        // per scene corner: welded vertex id
  std::vector<Vec3> welded_points;          // per welded vertex
  std::vector<std::uint32_t> mate;          // per corner c (edge c -> c+1): the sewn side's corner, or ~0
  std::vector<std::uint32_t> volume_of;     // per face: its volume (3-cell), numbered by first face
  std::vector<std::uint32_t> volume_start;  // volume v's faces: volume_faces[volume_start[v] ..
  std::vector<std::uint32_t> volume_faces;  //   volume_start[v + 1]), in face order
  std::size_t edges = 0, boundary_edges = 0, non_manifold_edges = 0;

  SceneLcc lcc;
  std::vector<char> built;                  // per volume: its darts are in lcc
  std::vector<SceneDart> face_dart;         // per scene face: the dart at corner 0, once built
  std::vector<SceneDart> corner_dart;       // per corner c: the dart at c on edge c -> c+1, once built

  // Per volume, once asked (solid_around): 1 a closed outward solid, 0 not;
  // its bounding box.
  std::vector<signed char> solid;
  std::vector<std::pair<Vec3, Vec3>> box;
  void find_solid(std::uint32_t volume);

  std::thread worker;            // running find_topology()
  std::exception_ptr failure;    // what it threw
  double topology_seconds = 0;   // its duration
  void find_topology();
  void ready();                  // joins the worker (rethrowing its failure)
  void build(std::uint32_t volume);
  void build_all();
};

}  // namespace faisceau
