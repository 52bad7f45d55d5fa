faisceau_library(visibility PUBLIC faisceau_beams faisceau_gmap PRIVATE CGAL::CGAL)
