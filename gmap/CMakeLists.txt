faisceau_library(gmap PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL Threads::Threads)
# CGAL 5.5's self-intersection test trips GCC 12's -Wmaybe-uninitialized
# on its own functors, inside the corefinement (a false positive).
set_source_files_properties(csg_boolean.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
