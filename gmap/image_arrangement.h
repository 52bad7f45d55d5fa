// The CGAL arrangement behind ImageMap (internal to gmap/).
#pragma once

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include "gmap/exact.h"

namespace faisceau {

using SegmentTraits = CGAL::Arr_segment_traits_2<Exact>;
using Segment = SegmentTraits::Curve_2;
// Face data: the label (ImageMap::kBackground, a scene face, or kOutside
// for the unbounded face around the screen).
using Arrangement = CGAL::Arrangement_2<SegmentTraits, CGAL::Arr_face_extended_dcel<SegmentTraits, int>>;
using Vertex_handle = Arrangement::Vertex_handle;
using Vertex_const_handle = Arrangement::Vertex_const_handle;
using Halfedge_handle = Arrangement::Halfedge_handle;
using Face_handle = Arrangement::Face_handle;
using Ccb_halfedge_circulator = Arrangement::Ccb_halfedge_circulator;
using Ccb_halfedge_const_circulator = Arrangement::Ccb_halfedge_const_circulator;

constexpr int kOutside = -2;

}  // namespace faisceau
