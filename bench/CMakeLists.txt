# Benchmarks (-DFAISCEAU_BENCH=ON): programs that time the library against
# baselines; the scripts beside them run them (BENCHMARKS.md).
add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE faisceau_render faisceau_gmap PkgConfig::CAIRO)
add_executable(grid_bench grid_bench.cpp)
target_link_libraries(grid_bench PRIVATE faisceau_beams faisceau_gmap CGAL::CGAL)
target_compile_definitions(grid_bench PRIVATE FAISCEAU_DATA="${PROJECT_SOURCE_DIR}/data")
