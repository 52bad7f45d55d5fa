faisceau_library(render PUBLIC faisceau_gmap PRIVATE faisceau_beams PkgConfig::CAIRO embree Threads::Threads)
