# Benchmarks (-DFAISCEAU_BENCH=ON): programs that time the library against
# baselines; the scripts beside them run them (BENCHMARKS.md).
add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE faisceau_render faisceau_gmap PkgConfig::CAIRO)
