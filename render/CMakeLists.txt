faisceau_library(render PUBLIC faisceau_gmap PRIVATE PkgConfig::CAIRO embree Threads::Threads)
