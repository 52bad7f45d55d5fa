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
// for the unbounded face around the screen). Halfedge data: true on the
// screen border and the construction grid (see ImageMap), which painting
// never removes.
using Arrangement =
    CGAL::Arrangement_2<SegmentTraits, CGAL::Arr_extended_dcel<SegmentTraits, char, bool, int>>;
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
