faisceau_library(gmap PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL Threads::Threads)
