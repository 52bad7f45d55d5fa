file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(faisceau ${sources})
target_compile_definitions(faisceau PRIVATE FAISCEAU_VERSION="${PROJECT_VERSION}")
target_link_libraries(faisceau PRIVATE faisceau_visibility faisceau_render
  faisceau_beams faisceau_gmap nlohmann_json::nlohmann_json)
# jemalloc as the executable's allocator: CGAL's arrangements and lazy
# exact numbers allocate small objects by the million, and glibc's malloc
# made a map 25-35 % slower (BENCHMARKS.md, "Real meshes").
pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
target_link_libraries(faisceau PRIVATE PkgConfig::JEMALLOC)
install(TARGETS faisceau RUNTIME DESTINATION bin)
