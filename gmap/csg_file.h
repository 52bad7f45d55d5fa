// Reading a scene object's CSG solid (docs/scene-format.md, "CSG
// objects"): its "csg" tree and "segments".
#pragma once

#include <string>

#include "gmap/csg.h"
#include "gmap/diagnostics.h"
#include "gmap/json_reader.h"

namespace faisceau {

// An object holds at most this many primitives: each one is a
// corefinement of the whole result so far.
constexpr int kCsgMaxLeaves = 256;

// The solid of `object` (a scene object with "csg"), placed by
// `transform`; polyhedron files relative to `base_dir`. Throws InputError
// with the JSON pointer of what is wrong: an empty "of", an unknown
// operation or primitive, a radius not positive, a box's min not below its
// max, a cylinder or cone with no length, an open or self-crossing
// polyhedron, operations nested deeper than kCsgMaxDepth, more than
// kCsgMaxLeaves primitives, "segments" outside [kCsgMinSegments,
// kCsgMaxSegments], a transform that flattens the solid (a zero scale).
CsgSolid read_csg_solid(const JsonNode& object, const Transform& transform, const std::string& base_dir,
                        const WarningSink& warn);

}  // namespace faisceau
