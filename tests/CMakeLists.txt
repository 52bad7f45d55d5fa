find_package(GTest REQUIRED)
include(GoogleTest)

# Built once, shared by several programs: the exact reference the
# visibility and stability tests compare against (ray cast, map checks,
# shadow and mirror tracer), and the stability suite's generator and
# per-seed check (tests/hard/, also used by the fuzz loop). Both call
# test::data_path, which each program's support/test_support.cpp provides.
add_library(test_reference STATIC support/reference_ray_cast.cpp support/reference_map_checks.cpp
  support/exact_tracer.cpp)
target_include_directories(test_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_reference PUBLIC faisceau_visibility faisceau_gmap CGAL::CGAL)
set(hard_dir ${CMAKE_CURRENT_SOURCE_DIR}/hard)
set(hard_seed_sources ${hard_dir}/hard_scene.cpp ${hard_dir}/degenerate_scenes.cpp ${hard_dir}/seed_check.cpp)
set(fuzz_main ${hard_dir}/fuzz_loop.cpp)
add_library(test_hard_seeds STATIC ${hard_seed_sources})
target_link_libraries(test_hard_seeds PUBLIC test_reference)
set(test_libraries_visibility test_reference)
set(test_libraries_hard test_hard_seeds)
set(test_libraries_gmap faisceau_gmap_clip)  # bench/gmap_clip_map.h, the G-map clip prototype
set(test_sources_gmap ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_targets.cpp)  # the fuzz corpus replay

# One test program per library folder, plus the command-line tests, the
# numerical stability suite (hard) and the documents (docs).
# FAISCEAU_DATA, FAISCEAU_SOURCE and FAISCEAU_BIN let tests find data/, the
# source tree and the executable.
foreach(folder gmap beams visibility render cli hard docs)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  list(REMOVE_ITEM sources ${hard_seed_sources} ${fuzz_main})  # built above; a main() of its own
  if(sources)
    add_executable(test_${folder} ${sources} ${test_sources_${folder}} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
    target_include_directories(test_${folder} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${folder} PRIVATE ${test_libraries_${folder}} faisceau_visibility faisceau_render
      faisceau_beams faisceau_gmap CGAL::CGAL nlohmann_json::nlohmann_json PkgConfig::CAIRO GTest::gtest_main)
    target_compile_definitions(test_${folder} PRIVATE
      FAISCEAU_DATA="${PROJECT_SOURCE_DIR}/data"
      FAISCEAU_SOURCE="${PROJECT_SOURCE_DIR}"
      FAISCEAU_BIN="$<TARGET_FILE:faisceau>")
    add_dependencies(test_${folder} faisceau)
    # NO_PRETTY_VALUES: ctest names parameterized tests by their gtest names
    # (e.g. hard's seed<N>_<bug>_<configuration>), not by printed values.
    gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The long stability run, outside ctest: fuzz_hard FIRST COUNT.
add_executable(fuzz_hard ${fuzz_main} support/test_support.cpp)
target_include_directories(fuzz_hard PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fuzz_hard PRIVATE test_hard_seeds)
target_compile_definitions(fuzz_hard PRIVATE
  FAISCEAU_DATA="${PROJECT_SOURCE_DIR}/data"
  FAISCEAU_BIN="$<TARGET_FILE:faisceau>")

# Coverage-guided byte-level fuzzers of the readers (libFuzzer: Clang, and
# the whole tree built with -fsanitize=fuzzer-no-link; scripts/fuzz.sh).
option(FAISCEAU_FUZZ "build the libFuzzer targets fuzz_scene, fuzz_obj, ... (Clang)" OFF)
if(FAISCEAU_FUZZ)
  foreach(target scene obj off ply stl map)
    add_executable(fuzz_${target} fuzz/fuzz_main.cpp fuzz/fuzz_targets.cpp)
    target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(fuzz_${target} PRIVATE FAISCEAU_FUZZ_TARGET="${target}")
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE faisceau_gmap)
  endforeach()
endif()

# find_package(faisceau) from an installed tree works for a C++ user.
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)

# The inspector page in headless Chromium (tests/render/inspector_smoke.py;
# python3's standard library only). Fails, never skips, without Chromium.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE python3)  # the test then fails, naming it
endif()
add_test(NAME inspector_smoke
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/render/inspector_smoke.py $<TARGET_FILE:faisceau>)
set_tests_properties(inspector_smoke PROPERTIES TIMEOUT 60)
