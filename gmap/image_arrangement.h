// The CGAL arrangement behind ImageMap (internal to gmap/).
#pragma once

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include "gmap/exact.h"
#include "gmap/image_map.h"

namespace faisceau {

using SegmentTraits = CGAL::Arr_segment_traits_2<Exact>;
using Segment = SegmentTraits::Curve_2;
// Face data: the label (ImageMap::kBackground, a scene face, or kOutside
// for the unbounded face around the screen). Halfedge data: see EdgeData.
struct EdgeData {
  bool fixed = false;  // the screen border or the construction grid: painting never removes it
  // The inserted segment the edge lies on, by the identities of its two
  // endpoints (ordered), so that walking along a segment needs no exact
  // collinearity test; 0, 0 when unknown.
  std::ptrdiff_t s0 = 0, s1 = 0;
};
using Arrangement =
    CGAL::Arrangement_2<SegmentTraits, CGAL::Arr_extended_dcel<SegmentTraits, char, EdgeData, int>>;
using Vertex_handle = Arrangement::Vertex_handle;
using Vertex_const_handle = Arrangement::Vertex_const_handle;
using Halfedge_handle = Arrangement::Halfedge_handle;
using Halfedge_const_handle = Arrangement::Halfedge_const_handle;
using Face_const_handle = Arrangement::Face_const_handle;
using Face_handle = Arrangement::Face_handle;
using Ccb_halfedge_circulator = Arrangement::Ccb_halfedge_circulator;
using Ccb_halfedge_const_circulator = Arrangement::Ccb_halfedge_const_circulator;

constexpr int kOutside = ImageMap::kOutside;

}  // namespace faisceau
