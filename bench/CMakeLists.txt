# Benchmarks (-DFAISCEAU_BENCH=ON). map_bench.sh drives the CLI; the
# programs here time library code.
add_executable(grid_bench grid_bench.cpp)
target_link_libraries(grid_bench PRIVATE faisceau_beams faisceau_gmap CGAL::CGAL)
target_compile_definitions(grid_bench PRIVATE FAISCEAU_DATA="${PROJECT_SOURCE_DIR}/data")
