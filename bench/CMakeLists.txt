# Benchmarks (-DFAISCEAU_BENCH=ON): programs that time the library against
# baselines; the scripts beside them run them (BENCHMARKS.md).
# The G-map clip prototype and the bunny's recorded paints: a library for
# gmap_clip_bench and tests/gmap (built for tests too).
add_library(faisceau_gmap_clip STATIC gmap_clip_map.cpp gmap_clip_replay.cpp)
target_include_directories(faisceau_gmap_clip PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(faisceau_gmap_clip PUBLIC faisceau_visibility faisceau_gmap CGAL::CGAL)
if(NOT FAISCEAU_BENCH)
  return()
endif()
add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE faisceau_render faisceau_gmap PkgConfig::CAIRO)
add_executable(grid_bench grid_bench.cpp)
target_link_libraries(grid_bench PRIVATE faisceau_beams faisceau_gmap CGAL::CGAL)
target_compile_definitions(grid_bench PRIVATE FAISCEAU_DATA="${PROJECT_SOURCE_DIR}/data")
add_executable(gmap_clip_bench gmap_clip_bench.cpp)
target_link_libraries(gmap_clip_bench PRIVATE faisceau_gmap_clip)
target_compile_definitions(gmap_clip_bench PRIVATE FAISCEAU_DATA="${PROJECT_SOURCE_DIR}/data")
