// The exact map's CSG: each primitive tessellated (tessellate_leaf), placed
// by the object's transform, and the tree's booleans computed exactly with
// CGAL's corefinement on Epeck coordinates, then rounded to doubles once
// (docs/scene-format.md, "CSG objects"). CGAL stays in csg_boolean.cpp.
#pragma once

#include <string>

#include "gmap/csg.h"
#include "gmap/diagnostics.h"
#include "gmap/mesh_io.h"

namespace faisceau {

// The solid's surface in scene coordinates (before Scene::scale_exponent):
// triangles turned outwards (a mirroring transform is undone), each
// vertex the nearest double of its exact value, vertices welded by those
// values. Rounding may collapse a triangle (two corners on one double: it
// vanishes, its neighbours meet) or leave a sliver thinner than the
// contract's degeneracy bound (left out, a crack that thin); the rest is
// checked with CGAL's self-intersection test, and a warning (the tree
// root's pointer) counts slivers, edges of more than two triangles and
// crossing pairs if there are any. Faces in the documented order: by leaf
// in depth-first order, then by the leaf's tessellation triangle they lie
// in, then by their rounded corners, each triangle starting at its
// lexicographically least corner. Empty when the solid is. Throws
// InputError naming the operation when its result is not a manifold
// surface (operands touching along an edge or at a point) or its operands
// cross themselves, and naming the tree when the booleans have not
// finished after `seconds` (0: 30 s + 1 ms per triangle of the leaves'
// tessellations; they run in a child process, gmap/time_limited.h).
MeshData csg_boundary(const CsgSolid& solid, const WarningSink& warn, double seconds = 0);

// A polyhedron leaf from a mesh file: faces triangulated, vertices welded
// by value, checked closed, manifold and not self-intersecting (exact
// predicates on the doubles), every component turned to bound a volume.
// Throws InputError(where) otherwise.
SolidMesh closed_polyhedron(const MeshData& mesh, const std::string& where);

}  // namespace faisceau
