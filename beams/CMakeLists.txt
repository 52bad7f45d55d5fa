faisceau_library(beams PUBLIC faisceau_gmap PRIVATE CGAL::CGAL)
