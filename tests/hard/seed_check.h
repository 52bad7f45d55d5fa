// One seed of the stability suite: its generated scene through the direct
// map (with shadows where it has lights), then every check against the
// reference ray cast and the exact shadow tracer. Shared by the test
// program and the fuzz loop. No CGAL here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "hard/degenerate_scenes.h"
#include "visibility/kernel.h"

namespace faisceau::hard {

struct SeedResult {
  std::uint64_t seed = 0;
  std::string name;  // the configuration (DegenerateScene::name)
  std::string json;  // the scene file
  DegeneracyCount degeneracies;
  std::size_t polygons = 0, dropped = 0, regions = 0, label_points = 0;
  std::size_t boundary_mismatches = 0;  // label mismatches within 1e-9 px of a region's boundary (allowed)
  std::size_t lights = 0;
  std::size_t shadow_points = 0, shadowed = 0;  // the shadow check's points, and (point, light) pairs in shadow
  double map_seconds = 0, shadow_seconds = 0, seconds = 0;
  std::string failure;  // empty when every check passed, else one line per failed check
  // The map was built, check_map finds it valid and it partitions the
  // screen (whatever its labels).
  bool valid_partition = false;

  bool ok() const { return failure.empty(); }
};

// Checks, on the scene at its camera's size:
//  - the generator's own promise: every face exactly planar;
//  - the map is built without an exception and check_map finds it valid;
//  - partition: the covered area (check_map's, and our own shoelace sum)
//    is W*H within the snap tolerance;
//  - labels: the ray cast agrees at every interior point tested (triangle
//    centroids and random points of each region) farther than 1e-9 px
//    from the region's boundary and from a true one (where the ray cast
//    sees the region's face 1e-9 px away, the map may have snapped a
//    boundary or dropped a sliver thinner than its grid); paths and colours
//    name the right faces;
//  - visible areas: no face covers more than its exact projection (clipped
//    to the near plane and the screen);
//  - the ray cast at the centre of every 4 px cell sees the map's label
//    there (unless a boundary of either passes within 1e-9 px): faces the
//    map lost or mislabelled between the points check_labels samples;
//  - shadows, when the scene has lights: at interior points of every region
//    (support/exact_tracer.h's check_effects, 4 per region, 1e-6 px inside)
//    the exact tracer meets the region's face and finds every light's
//    `lit` as the map says, with no mismatch allowed. A map that fails to
//    build is then built again without the lights, to tell whether the
//    direct map or its shadows fail.
// Never throws: a failure is described in SeedResult::failure, one line
// per failed check, each naming its check. A crash (SIGSEGV, SIGABRT,
// SIGFPE, SIGBUS) while a scene is checked first writes its seed, name,
// the step running (the map, the visibility checks, the map without its
// lights, the shadow check) and JSON to stderr, then lets the previous
// handler run.
// `kernel`: the map's (the fast one is outside the contract: the suite
// must catch it, tests/hard/test_fast_kernel.cpp).
SeedResult check_scene_json(const std::string& json, const std::string& name = "", Kernel kernel = Kernel::exact);
// The seed's scene, named after its configuration.
SeedResult check_seed(std::uint64_t seed, Kernel kernel = Kernel::exact);

}  // namespace faisceau::hard
